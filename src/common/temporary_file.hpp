#pragma once
// Anonymous scratch files (the resampler's step spill, the replay's track spools and spilled
// arrays): created in $TMPDIR (else /tmp) and unlinked at once, so they vanish with the process
// whatever happens.
#include <cstdio>
#include <string>

namespace jaia_aie {

/// The directory scratch files go to: $TMPDIR, else /tmp.
std::string temporary_directory();

/// Why a write into `directory` failed with `error` (an errno), for a message: a full file system
/// (ENOSPC, EDQUOT) or a file size limit (EFBIG) named as such, with the directory; otherwise
/// strerror's text.
std::string describe_write_error(int error, const std::string& directory);

/// "cannot write PURPOSE in DIRECTORY: why" for a failed write of a scratch file (errno).
std::string temporary_write_error(const std::string& purpose, int error);

/// A new, already unlinked file open for reading and writing; throws InputError naming
/// `purpose` and the directory if it cannot be created.
std::FILE* anonymous_temporary_file(const std::string& purpose);

/// The same as a file descriptor (for pread/pwrite); the caller closes it.
int anonymous_temporary_descriptor(const std::string& purpose);

}  // namespace jaia_aie
