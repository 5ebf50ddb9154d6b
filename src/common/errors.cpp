#include "common/errors.hpp"

namespace jaia_aie {

std::string located_message(const std::string& file, std::int64_t line, std::int64_t column,
                            const std::string& what) {
  std::string message = file;
  if (line > 0) message += ":" + std::to_string(line);
  if (line > 0 && column > 0) message += ":" + std::to_string(column);
  message += ": " + what;
  return message;
}

void throw_input_error(const std::string& file, std::int64_t line, std::int64_t column,
                       const std::string& what) {
  throw InputError(located_message(file, line, column, what));
}

}  // namespace jaia_aie
