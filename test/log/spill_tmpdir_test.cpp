// The resampler's step spill (a compass silent for longer than the 4096 steps kept in memory)
// goes to an unlinked file in $TMPDIR, not in /tmp whatever TMPDIR says (issue 11).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "common/errors.hpp"
#include "log/resampler.hpp"
#include "log_testing.hpp"

namespace jaia_aie::test {
namespace {

/// Sets TMPDIR for the test's lifetime.
class TmpdirOverride {
 public:
  explicit TmpdirOverride(const std::string& value) {
    if (const char* old = std::getenv("TMPDIR")) old_ = old;
    ::setenv("TMPDIR", value.c_str(), 1);
  }
  ~TmpdirOverride() {
    if (old_)
      ::setenv("TMPDIR", old_->c_str(), 1);
    else
      ::unsetenv("TMPDIR");
  }

 private:
  std::optional<std::string> old_;
};

/// Open files of this process whose (deleted) name lies in `directory`.
int open_files_in(const std::filesystem::path& directory) {
  int count = 0;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
    std::error_code error;
    const std::string target = std::filesystem::read_symlink(fd.path(), error).string();
    if (!error && target.rfind(directory.string() + "/jaia-aie-", 0) == 0) ++count;
  }
  return count;
}

/// 2500 s of fixes every 0.25 s with a heading only at the start and the end: the 5000 grid
/// steps in between wait for the end of the compass silence, more than kMaxStepsInMemory.
std::int64_t resample_long_silence() {
  std::int64_t steps = 0;
  log::Resampler resampler(0.5, 2.0, [&](const log::ResampledStep&, std::int64_t) { ++steps; });
  resampler.set_origin(42.0, -71.0);
  const int rows = 10000;
  for (int i = 0; i <= rows; ++i) {
    const double t = 0.25 * i;
    resampler.begin_row(t);
    resampler.add(log::kPositionSignal, t, 42.0 + 1e-6 * i, -71.0);
    if (i == 0 || i == rows) resampler.add(log::kHeadingSignal, t, 90.0);
    resampler.end_row(t);
    if (i == rows - 1) {
      EXPECT_EQ(open_files_in(std::getenv("TMPDIR")), 1) << "the spill file is in TMPDIR";
    }
  }
  resampler.finish();
  return steps;
}

TEST(ResamplerSpill, GoesToTmpdir) {
  ScratchDir dir;
  TmpdirOverride tmpdir(dir.path().string());
  EXPECT_EQ(resample_long_silence(), 5001);            // every step from 0 to 2500 s
  EXPECT_EQ(open_files_in(dir.path()), 0);             // closed with the resampler
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // and never visible: unlinked at once
}

TEST(ResamplerSpill, NamesAnUnusableTmpdir) {
  ScratchDir dir;
  const std::string missing = dir.file("missing");
  TmpdirOverride tmpdir(missing);
  try {
    resample_long_silence();
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("in " + missing + " (set TMPDIR"), std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace jaia_aie::test
