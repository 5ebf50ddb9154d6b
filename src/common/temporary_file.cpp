#include "common/temporary_file.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "common/errors.hpp"

namespace jaia_aie {

std::string temporary_directory() {
  const char* from_environment = std::getenv("TMPDIR");
  return from_environment != nullptr && *from_environment != '\0' ? from_environment : "/tmp";
}

std::string describe_write_error(int error, const std::string& directory) {
  const std::string system = std::strerror(error);
  if (error == ENOSPC || error == EDQUOT)
    return "the file system of " + directory + " is full (" + system + ")";
  if (error == EFBIG)
    return "the process's file size limit (ulimit -f) was reached in " + directory + " (" + system +
           ")";
  return system + " (in " + directory + ")";
}

std::string temporary_write_error(const std::string& purpose, int error) {
  const std::string directory = temporary_directory();
  const char* advice = error == ENOSPC || error == EDQUOT ? "; set TMPDIR to a directory with room"
                       : error == EFBIG                   ? "; raise the limit (ulimit -f)"
                                                          : "";
  return "cannot write " + purpose + " in " + directory + ": " +
         describe_write_error(error, directory) + advice;
}

int anonymous_temporary_descriptor(const std::string& purpose) {
  const std::string directory = temporary_directory();
  const std::string pattern = directory + "/jaia-aie-XXXXXX";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    const int error = errno;
    throw InputError("cannot create a temporary file for " + purpose + " in " + directory +
                     " (set TMPDIR to a writable directory): " +
                     (error == ENOSPC || error == EDQUOT ? describe_write_error(error, directory)
                                                         : std::strerror(error)));
  }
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
