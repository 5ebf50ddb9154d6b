#include "common/errors.hpp"

#include <iostream>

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

void print_warning(const std::string& message) {
  std::cerr << "jaia-aie: warning: " << message << '\n';
}

void print_warnings(const std::vector<std::string>& messages) {
  for (const std::string& message : messages) print_warning(message);
}

}  // namespace jaia_aie
