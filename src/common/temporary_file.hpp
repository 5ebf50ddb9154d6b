#pragma once
// Anonymous scratch files (the resampler's step spill, the replay's track spools and spilled
// arrays): created in $TMPDIR (else /tmp) and unlinked at once, so they vanish with the process
// whatever happens.
#include <cstdio>
#include <string>

namespace jaia_aie {

/// A new, already unlinked file open for reading and writing; throws InputError naming
/// `purpose` and the directory if it cannot be created.
std::FILE* anonymous_temporary_file(const std::string& purpose);

/// The same as a file descriptor (for pread/pwrite); the caller closes it.
int anonymous_temporary_descriptor(const std::string& purpose);

}  // namespace jaia_aie
