#pragma once
// Set-up shared by the replay tests that run the whole replay on a synthetic log.
#include <cstdint>

#include "log_testing.hpp"
#include "replay/replay.hpp"
#include "synthetic_log.hpp"

namespace jaia_aie::test {

/// Replay options for a synthetic log of `rows` rows written to dir/sim.csv, outputs in dir/out,
/// no warnings on stderr.
inline ReplayOptions synthetic_replay_options(const ScratchDir& dir, std::int64_t rows = 300) {
  SyntheticLogOptions log;
  log.rows = rows;
  ReplayOptions options;
  options.log_path = write_synthetic_log_file(dir.file("sim.csv"), log);
  options.output_dir = dir.file("out");
  options.warnings = false;
  return options;
}

}  // namespace jaia_aie::test
