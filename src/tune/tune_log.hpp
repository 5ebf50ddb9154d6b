#pragma once
// A log read once onto the grid and held in memory for the tuner: every objective evaluation is
// then one filter pass over a vector. Only sensor columns are kept: the truth fields of every
// step are blanked on reading, so nothing downstream can use them, even by mistake.
#include <string>
#include <vector>

#include "config/config.hpp"
#include "log/grid_step.hpp"
#include "log/log_reader.hpp"
#include "log/log_sample.hpp"
#include "replay/forward_pass.hpp"
#include "tune/nav_objective.hpp"
#include "tune/objective.hpp"

namespace jaia_aie::tune {

/// The grid steps (their true_* fields NaN) and the raw sensor samples (no truth), in time order.
using TuneLog = RecordedLog;

/// Reads `path` through the forward pass of `config` (its step, columns and surge measurement;
/// the increment filters alone), with `options`' warnings and progress.
TuneLog load_tune_log(const std::string& path, const Config& config, const LogReadOptions& options);

/// The navigation filter's view of `log`; with a driven input source, the forward pass of
/// `config`'s increment filters over the recorded log for the inputs held after each grid step.
NavigationSeries navigation_series(const TuneLog& log, const Config& config);

/// The measured increments of `channel` (surge: `surge_measurement`; heading: Δθ).
ChannelSeries channel_series(const TuneLog& log, Channel channel,
                             SurgeMeasurement surge_measurement);

}  // namespace jaia_aie::tune
