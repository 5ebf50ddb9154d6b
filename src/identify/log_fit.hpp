#pragma once
// Output-error identification of the discrete increment model from a replay-style log with
// commanded inputs: the model IncrementModel::discretise(a, b, γ, T) is simulated from the
// commands, u_k = k (command_k + offset), and its increments fitted to the measured ones.
#include <optional>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "identify/fit_engine.hpp"

namespace jaia_aie::identify {

/// One channel of a log on the grid of config.step_s.
struct LogData {
  std::string source;
  Channel channel = Channel::kSurge;
  std::string quantity;  ///< "dS_meas_m" or "dtheta_meas_rad"
  std::string command;   ///< "throttle_pct" or "rudder_pct"
  double step_s = kDefaultStepS;
  std::vector<double> t;         ///< t_k [s]
  std::vector<double> measured;  ///< y_k, NaN without a measurement
  std::vector<double> commands;  ///< command in force at t_k (held; 0 before the first)
  int commands_missing = 0;      ///< grid steps before the first command (taken as 0)
};

/// Reads the log with io's read_log_grid. Throws InputError if the command column is missing,
/// there are no measurements or they do not vary.
LogData load_log_data(const std::string& path, const Config& config, Channel channel);

struct LogFitOptions {
  bool fit_offset = true;         ///< fit the input offset (else fixed at 0)
  bool fit_initial_rate = false;  ///< fit the velocity at t_0 (else 0: the log starts at rest)
};

/// Fits a, the input scale k (with b = config b and γ = config gain fixed: only γ b k is
/// identifiable), the offset and optionally the initial velocity.
FitReport fit_log(const LogData& data, const Config& config, const LogFitOptions& log_options,
                  const FitOptions& options);

/// Fit % on another log with a, k and the offset fixed (the initial velocity re-fitted if it
/// was fitted).
double validate_log(const FitReport& report, const LogData& other, const Config& config,
                    const LogFitOptions& log_options, const FitOptions& options);

}  // namespace jaia_aie::identify
