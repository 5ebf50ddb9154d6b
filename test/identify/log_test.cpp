// `identify log`: the output-error fit recovers a and the input scale from synthetic logs
// written by simulating the discrete increment model with noise, read back through io's
// read_log_grid.
#include "identify/log_fit.hpp"

#include <gtest/gtest.h>
#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "common/errors.hpp"
#include "common/random.hpp"
#include "config/config.hpp"
#include "jaia_aie/angles.hpp"
#include "scratch_dir.hpp"

namespace jaia_aie::identify {
namespace {

/// Simulates x_{k+1} = A x_k + B k (command_k + offset) on the grid of `config`, writes rows at
/// the grid times with the increments accumulated into a track (surge: north along a straight
/// line; heading: the heading), plus Gaussian noise on the positions or headings.
void write_log(const std::string& path, const Config& config, Channel channel, double a,
               double scale, double offset, double noise, unsigned seed, int steps) {
  const ChannelConfig& c = config.channel(channel);
  const auto model = IncrementModel<double>::discretise(a, c.model.b, c.model.gain, config.step_s);
  RandomStream random(seed, 0);
  auto gaussian = [&] { return noise * random.normal(); };
  auto level = [&] { return static_cast<int>(random.uniform(0.0, 5.0)); };  // 0 … 4
  GeographicLib::LocalCartesian plane(41.0, -71.0, 0.0);
  std::ofstream out(path);
  out.precision(12);
  out << "time_s,lat_deg,lon_deg,heading_deg,throttle_pct,rudder_pct\n";
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  double track = 0.0;  // path length [m] or heading [rad]
  double command = 0.0;
  for (int k = 0; k < steps; ++k) {
    if (k > 0) {
      const double increment = model.C() * x;
      track += increment;
    }
    // A new command level every 15 steps (about 8 s) keeps the transient in the data.
    if (k % 15 == 0) {
      command = channel == Channel::kSurge ? 20.0 + 15.0 * level() : -30.0 + 15.0 * level();
    }
    const double north = channel == Channel::kSurge ? track + gaussian() : 0.0;
    const double east = channel == Channel::kSurge ? gaussian() : 0.0;
    double lat = 0.0;
    double lon = 0.0;
    double height = 0.0;
    plane.Reverse(east, north, 0.0, lat, lon, height);
    const double heading_deg =
        channel == Channel::kHeading
            ? std::fmod((track + gaussian()) * 180.0 / kPi<double> + 3600.0, 360.0)
            : 0.0;
    out << k * config.step_s << "," << lat << "," << lon << "," << heading_deg << ","
        << (channel == Channel::kSurge ? command : 40.0) << ","
        << (channel == Channel::kHeading ? command : 0.0) << "\n";
    x = model.A() * x + model.B() * (scale * (command + offset));
  }
}

TEST(LogFit, RecoversSurgeDecayAndInputScale) {
  const Config config = default_config();
  const test::ScratchDir scratch;
  const std::string log_path = scratch.file("surge_log.csv");
  const double a = 0.8;
  const double scale = 0.02;
  const double offset = -5.0;
  write_log(log_path, config, Channel::kSurge, a, scale, offset, 0.02, 5, 1200);
  const LogData data = load_log_data(log_path, config, Channel::kSurge);
  EXPECT_EQ(data.quantity, "dS_meas_m");
  const FitReport report = fit_log(data, config, {}, {});
  EXPECT_EQ(report.mode, "log");
  EXPECT_EQ(report.p, 3);  // a, k, offset
  ASSERT_FALSE(report.rank_deficient);
  EXPECT_NEAR(report.a.value, a, 0.05 * a);
  EXPECT_NEAR(report.find("k")->value, scale, 0.05 * scale);
  EXPECT_NEAR(report.find("offset")->value, offset, 1.0);
  EXPECT_GT(report.fit_percent, 80.0);
  EXPECT_TRUE(report.warnings.empty());  // b > 0: the throttle drives the boat forward
  // The data determine γ b k: written with γ = 1, b = γ_config b_config k.
  EXPECT_DOUBLE_EQ(report.b.value,
                   config.surge.model.gain * config.surge.model.b * report.find("k")->value);
  const Config fragment = parse_config(model_fragment(report), "model.json");
  EXPECT_DOUBLE_EQ(fragment.surge.model.a, report.a.value);
  EXPECT_DOUBLE_EQ(fragment.surge.model.gain, 1.0);

  // Issue 12: the written model, driven by command + offset in %, reproduces the fitted
  // increments (the model a replay would run), and its nominal input is the mean of that input.
  const IncrementModel<double> written = fragment.surge.make_model(config.step_s);
  const double fitted_offset = report.find("offset")->value;
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  double input_sum = 0.0;
  std::size_t residual = 0;
  for (std::size_t k = 0; k < data.t.size(); ++k) {
    if (k > 0) x = written.A() * x + written.B() * (data.commands[k - 1] + fitted_offset);
    input_sum += data.commands[k] + fitted_offset;
    if (std::isnan(data.measured[k])) continue;
    // Same model up to the rounding of γ b k (one product): 1e-12 of the increment's scale.
    ASSERT_NEAR(written.C() * x, report.predicted[residual], 1e-12 * (1.0 + std::fabs(x(0))))
        << "step " << k;
    ++residual;
  }
  EXPECT_EQ(residual, report.predicted.size());
  EXPECT_NEAR(fragment.surge.kf.nominal_input, input_sum / static_cast<double>(data.t.size()),
              1e-12 * std::fabs(input_sum));
}

TEST(LogFit, RecoversHeadingDecayAndInputScaleWithIntervals) {
  const Config config = default_config();
  const test::ScratchDir scratch;
  const std::string log_path = scratch.file("heading_log.csv");
  const double a = 1.8;
  const double scale = 0.05;
  const double offset = 2.0;
  write_log(log_path, config, Channel::kHeading, a, scale, offset, 0.002, 6, 1200);
  const LogData data = load_log_data(log_path, config, Channel::kHeading);
  const FitReport report = fit_log(data, config, {}, {});
  ASSERT_FALSE(report.rank_deficient);
  EXPECT_NEAR(report.a.value, a, 0.05 * a);
  EXPECT_NEAR(report.find("k")->value, scale, 0.05 * scale);
  EXPECT_NEAR(report.find("offset")->value, offset, 0.5);
  // Heading differences of independent noise are MA(1): the test reports them as not white.
  EXPECT_TRUE(report.whiteness.available);

  // Validation on another log from the same vehicle.
  const std::string other_path = scratch.file("heading_log_2.csv");
  write_log(other_path, config, Channel::kHeading, a, scale, offset, 0.002, 7, 600);
  const double fit =
      validate_log(report, load_log_data(other_path, config, Channel::kHeading), config, {}, {});
  EXPECT_GT(fit, report.fit_percent - 10.0);
}

// A gain against the documented sign of the command (a positive rudder turns clockwise, a
// positive throttle drives forward) is fitted as it is, written, and warned of: on a real spin
// the mean of two thrusters' commands ran against the motion (docs/identification.md).
TEST(LogFit, ANegativeGainIsWarnedOf) {
  const Config config = default_config();
  const test::ScratchDir scratch;
  for (const Channel channel : {Channel::kHeading, Channel::kSurge}) {
    const bool surge = channel == Channel::kSurge;
    const std::string log_path = scratch.file(surge ? "backwards_surge.csv" : "backwards.csv");
    // The tests above, with the scale's sign turned: the boat turns (or backs) against its
    // command.
    write_log(log_path, config, channel, surge ? 0.8 : 1.8, surge ? -0.02 : -0.05,
              surge ? -5.0 : 2.0, surge ? 0.02 : 0.002, surge ? 5 : 6, 1200);
    const FitReport report = fit_log(load_log_data(log_path, config, channel), config, {}, {});
    ASSERT_FALSE(report.rank_deficient);
    EXPECT_LT(report.b.value, 0.0);
    ASSERT_EQ(report.warnings.size(), 1u) << channel_name(channel);
    const std::string& warning = report.warnings[0];
    EXPECT_EQ(warning.rfind("b = -", 0), 0u) << warning;
    EXPECT_NE(warning.find(surge ? "more throttle_pct goes with less surge"
                                 : "a positive rudder_pct turns the heading down"),
              std::string::npos)
        << warning;
    // A clear sign: its interval excludes 0, and the warning does not call it undetermined.
    ASSERT_TRUE(report.b.ci95.has_value());
    EXPECT_LT(report.b.ci95->second, 0.0);
    EXPECT_EQ(warning.find("contains 0"), std::string::npos) << warning;
    EXPECT_EQ(to_json(report)["warnings"][0].get<std::string>(), warning);
  }
}

TEST(LogFit, RobustLossAndGivenSigma) {
  const Config config = default_config();
  const test::ScratchDir scratch;
  const std::string log_path = scratch.file("robust_log.csv");
  write_log(log_path, config, Channel::kHeading, 1.5, 0.04, 0.0, 0.002, 8, 800);
  const LogData data = load_log_data(log_path, config, Channel::kHeading);
  FitOptions options;
  options.loss = LossKind::kHuber;
  options.sigma = 0.003;
  const FitReport report = fit_log(data, config, {}, options);
  EXPECT_EQ(report.interval_method, "normal");
  EXPECT_NEAR(report.a.value, 1.5, 0.1);
}

TEST(LogFit, MissingCommandsAreAnError) {
  const Config config = default_config();
  const test::ScratchDir scratch;
  const std::string log_path = scratch.file("no_commands.csv");
  {
    std::ofstream out(log_path);
    out << "time_s,lat_deg,lon_deg,heading_deg\n";
    for (int k = 0; k < 20; ++k) out << k * 0.546 << ",41,-71," << k << "\n";
  }
  try {
    load_log_data(log_path, config, Channel::kHeading);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("missing column 'rudder_pct'"), std::string::npos)
        << error.what();
  }
}

// Issue 11: a throttle of 1e300 gave "fit -inf %, MSE inf"; commands outside −100..100 % are
// an error naming the cell.
TEST(LogFit, CommandsOutsideTheirRangeAreAnError) {
  const Config config = default_config();
  const test::ScratchDir scratch;
  const std::string log_path = scratch.file("command_range.csv");
  {
    std::ofstream out(log_path);
    out << "time_s,lat_deg,lon_deg,heading_deg,rudder_pct\n";
    for (int k = 0; k < 20; ++k)
      out << k * 0.546 << ",41,-71," << 3 * k << "," << (k == 7 ? "-100.5" : "10") << "\n";
  }
  try {
    load_log_data(log_path, config, Channel::kHeading);
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string expected = log_path + ":9:";
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("column 'rudder_pct': -100.5 is outside"),
              std::string::npos)
        << error.what();
  }
  // ±100 % itself is in range.
  {
    std::ofstream out(log_path);
    out << "time_s,lat_deg,lon_deg,heading_deg,rudder_pct\n";
    for (int k = 0; k < 20; ++k) out << k * 0.546 << ",41,-71," << 3 * k + k % 2 << ",-100\n";
  }
  EXPECT_EQ(load_log_data(log_path, config, Channel::kHeading).commands.back(), -100.0);
}

}  // namespace
}  // namespace jaia_aie::identify
