#pragma once
// Errors raised by configuration and I/O code (never by the real-time filters).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace jaia_aie {

/// Bad input from a user: a log, a config, a scenario, a command-line value. The message is
/// complete and meant to be shown as is; the CLI prints it and exits with status 1.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "FILE:LINE:COLUMN: WHAT" (line and column 1-based; a zero column is left out), the form
/// compilers use, so editors can jump to the spot.
std::string located_message(const std::string& file, std::int64_t line, std::int64_t column,
                            const std::string& what);

/// Throws InputError with located_message(...).
[[noreturn]] void throw_input_error(const std::string& file, std::int64_t line, std::int64_t column,
                                    const std::string& what);

/// "jaia-aie: warning: MESSAGE" on standard error: every command's warnings look alike.
void print_warning(const std::string& message);
void print_warnings(const std::vector<std::string>& messages);

}  // namespace jaia_aie
