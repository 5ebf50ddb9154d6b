#include "common/temporary_file.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "common/errors.hpp"

namespace jaia_aie {

int anonymous_temporary_descriptor(const std::string& purpose) {
  const char* from_environment = std::getenv("TMPDIR");
  const std::string directory =
      from_environment != nullptr && *from_environment != '\0' ? from_environment : "/tmp";
  const std::string pattern = directory + "/jaia-aie-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw InputError("cannot create a temporary file for " + purpose + " in " + directory +
                     " (set TMPDIR to a writable directory): " + std::strerror(errno));
  ::unlink(name.data());
  return fd;
}

std::FILE* anonymous_temporary_file(const std::string& purpose) {
  const int fd = anonymous_temporary_descriptor(purpose);
  std::FILE* file = ::fdopen(fd, "w+b");
  if (file == nullptr) {
    ::close(fd);
    throw InputError("cannot open a temporary file for " + purpose + ": " + std::strerror(errno));
  }
  return file;
}

}  // namespace jaia_aie
