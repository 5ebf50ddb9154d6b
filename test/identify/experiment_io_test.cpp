// What a fit hands on: the model.json fragment, the JSON report, the robust-loss transform, and
// bad input with FILE:LINE:COL messages.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "common/errors.hpp"
#include "config/config.hpp"
#include "experiment_fixtures.hpp"
#include "identify/experiment.hpp"

namespace jaia_aie::identify {
namespace {

using testing::contains;
using testing::fit_speed;
using testing::kHeadingA;
using testing::kHeadingB;
using testing::kSurgeA;
using testing::kSurgeB;
using testing::kSurgeInput;
using testing::parse_text;
using testing::sample;
using testing::surge_speed;
using testing::to_table;

TEST(ModelFragment, ParsesWithParseConfigAndReproducesTheFit) {
  FitOptions options;
  options.gain = 1.4162;
  const FitReport report = fit_speed(surge_speed(91, 40), {}, options);
  const std::string text = model_fragment(report).dump(2);
  const Config config = parse_config(nlohmann::json::parse(text), "model.json");
  EXPECT_DOUBLE_EQ(config.surge.model.a, report.a.value);
  EXPECT_DOUBLE_EQ(config.surge.model.b, report.b.value);
  EXPECT_DOUBLE_EQ(config.surge.model.gain, 1.4162);
  EXPECT_DOUBLE_EQ(config.heading.model.a, default_config().heading.model.a);  // untouched

  // Physically (input in newtons): m = 1/b, d = a/b, written as such and mapped back by the
  // configuration to the same a, b.
  options.physical = true;
  options.gain = 1.0;  // m and d describe the model in metres (the CLI excludes --gain)
  const FitReport physical = fit_speed(surge_speed(91, 40), {}, options);
  ASSERT_TRUE(physical.physical);
  EXPECT_NEAR(physical.physical->inertia.value, 1.0 / physical.b.value, 1e-12);
  EXPECT_NEAR(physical.physical->drag.value, physical.a.value / physical.b.value, 1e-12);
  EXPECT_NEAR(physical.physical->inertia.value, 0.469, 4.0 * *physical.physical->inertia.stddev);
  EXPECT_NEAR(physical.physical->drag.value, 0.311, 4.0 * *physical.physical->drag.stddev);
  const Config physical_config =
      parse_config(nlohmann::json::parse(model_fragment(physical).dump()), "model.json");
  ASSERT_TRUE(physical_config.surge.model.inertia);
  EXPECT_NEAR(physical_config.surge.model.a, physical.a.value, 1e-12);
  EXPECT_NEAR(physical_config.surge.model.b, physical.b.value, 1e-12);

  // Heading fragments go under "heading".
  testing::Samples s = sample(
      [](double t) {
        return testing::ramp_heading(t, kHeadingA, kHeadingB, 1.0, 1.0, 0.0) * 180 / kPi<double>;
      },
      0.0, 0.1, 100, 0.3, 92);
  FitOptions heading_options;
  heading_options.gain = 0.200474;
  const FitReport heading =
      fit_experiment(load_ramp_data(to_table(s, "heading_deg"), 1.0), {}, heading_options);
  const Config heading_config =
      parse_config(nlohmann::json::parse(model_fragment(heading).dump()), "model.json");
  EXPECT_DOUBLE_EQ(heading_config.heading.model.a, heading.a.value);
  EXPECT_DOUBLE_EQ(heading_config.heading.model.gain, 0.200474);
}

// Issue 12: a step fit measures speed in m/s, so its b belongs to γ = 1; writing it with the
// paper's γ = 1.4162 made the replayed increments 1.4162 times too large. Whatever gain is
// written, γ·b must be the fitted b, and the known-input filter gets the test's input level
// (surge) or no turn (heading).
TEST(ModelFragment, WrittenGainTimesBIsTheFittedGain) {
  const testing::Samples s = surge_speed(93, 40);
  for (double gain : {1.0, 1.4162, -0.5}) {
    FitOptions options;
    options.gain = gain;
    const FitReport report = fit_speed(s, {}, options);
    const Config config = parse_config(model_fragment(report), "model.json");
    const double fitted_b = report.find("b")->value;
    EXPECT_NEAR(config.surge.model.gain * config.surge.model.b, fitted_b, 1e-15 * fitted_b) << gain;
    EXPECT_DOUBLE_EQ(config.surge.kf.nominal_input, kSurgeInput);
    // The steady increment per step at the test's input, γ b T u0 / a, is the fitted one.
    const double step_s = 0.546;
    EXPECT_NEAR(config.surge.make_model(step_s).dc_gain() * kSurgeInput,
                fitted_b * step_s * kSurgeInput / report.a.value, 1e-12);
  }
  EXPECT_DOUBLE_EQ(fit_speed(s).gain, 1.0);  // the default

  const testing::Samples ramp = sample(
      [](double t) {
        return testing::ramp_heading(t, kHeadingA, kHeadingB, 1.0, 1.0, 0.0) * 180 / kPi<double>;
      },
      0.0, 0.1, 100, 0.3, 94);
  const FitReport heading =
      fit_experiment(load_ramp_data(to_table(ramp, "heading_deg"), 1.0), {}, {});
  const Config heading_config = parse_config(model_fragment(heading), "model.json");
  EXPECT_DOUBLE_EQ(heading_config.heading.model.gain, 1.0);
  EXPECT_DOUBLE_EQ(heading_config.heading.model.b, heading.find("b")->value);
  EXPECT_DOUBLE_EQ(heading_config.heading.kf.nominal_input, 0.0);
}

TEST(Report, JsonHasTheDocumentedShape) {
  const FitReport report = fit_speed(surge_speed(95, 40));
  const nlohmann::json json = to_json(report);
  for (const char* key : {"model", "stddev", "ci95", "fit_percent", "mse", "aic", "bic", "n", "p",
                          "parameters", "whiteness", "rank_deficient", "condition_number",
                          "interval", "sigma", "covariance", "solver"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(json["model"]["a"].get<double>(), report.a.value);
  EXPECT_DOUBLE_EQ(json["stddev"]["b"].get<double>(), *report.b.stddev);
  EXPECT_EQ(json["ci95"]["a"].size(), 2u);
  EXPECT_TRUE(json["parameters"]["t0"]["fitted"].get<bool>());
  EXPECT_FALSE(json["parameters"]["v0"]["fitted"].get<bool>());
  EXPECT_TRUE(json["sigma"]["estimated"].get<bool>());
  EXPECT_EQ(json["whiteness"]["lags"].get<int>(), 20);
  EXPECT_EQ(json["interval"]["method"].get<std::string>(), "student-t");
}

TEST(RobustLoss, PerResidualTransformSquaresToRho) {
  for (LossKind kind : {LossKind::kHuber, LossKind::kCauchy}) {
    const RobustLoss robust{kind, 0.5};
    const auto loss = kind == LossKind::kHuber
                          ? std::unique_ptr<ceres::LossFunction>(new ceres::HuberLoss(0.5))
                          : std::unique_ptr<ceres::LossFunction>(new ceres::CauchyLoss(0.5));
    for (double r : {-3.0, -0.4, -1e-5, 0.0, 1e-5, 0.3, 0.7, 10.0}) {
      double rho[3];
      loss->Evaluate(r * r, rho);
      const double transformed = robust.apply(r);
      EXPECT_NEAR(transformed * transformed, rho[0], 1e-12 * (1.0 + rho[0])) << r;
      EXPECT_GE(transformed * r, 0.0);  // keeps the sign
    }
  }
  const RobustLoss none{LossKind::kNone, 1.0};
  EXPECT_DOUBLE_EQ(none.apply(-2.5), -2.5);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(BadInput, TooFewPoints) {
  const std::string message = error_of([] {
    fit_experiment(load_step_data(parse_text("time_s,speed_mps\n0,0\n1,0.5\n2,0.8\n"), 1.0), {},
                   {});
  });
  EXPECT_NE(message.find("synthetic.csv:4:"), std::string::npos) << message;
  EXPECT_NE(message.find("too few points: 3 samples"), std::string::npos) << message;
  EXPECT_NE(message.find("need at least 4"), std::string::npos) << message;
}

TEST(BadInput, NonMonotonicTime) {
  const std::string message = error_of(
      [] { load_step_data(parse_text("speed_mps,time_s\n0,0\n0.5,1\n0.7,0.5\n0.9,3\n"), 1.0); });
  EXPECT_NE(message.find("synthetic.csv:4:5: time must increase strictly"), std::string::npos)
      << message;
}

TEST(BadInput, FlatResponse) {
  const std::string message = error_of([] {
    load_step_data(parse_text("time_s,speed_mps\n0,0.2\n1,0.2\n2,0.2\n3,0.2\n4,0.2\n"), 1.0);
  });
  EXPECT_NE(message.find("flat response"), std::string::npos) << message;
  EXPECT_NE(message.find("synthetic.csv:6:"), std::string::npos) << message;
}

TEST(BadInput, MissingColumnsAndUnparsableNumbers) {
  EXPECT_NE(error_of([] {
              load_step_data(parse_text("time_s,heading_deg\n0,1\n"), 1.0);
            }).find("needs a column 'speed_mps' or 'distance_m'"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              load_ramp_data(parse_text("t,heading_deg\n0,1\n"), 1.0);
            }).find("missing column 'time_s'"),
            std::string::npos);
  const std::string message = error_of([] { parse_text("time_s,speed_mps\n0,0\n1, 0.4x\n"); });
  EXPECT_NE(message.find("synthetic.csv:3:3: column 'speed_mps': expected a finite number"),
            std::string::npos)
      << message;
  EXPECT_NE(error_of([] { parse_text("time_s,speed_mps\n0,0,1\n"); }).find("synthetic.csv:2:"),
            std::string::npos);
}

TEST(Csv, MissingCellsAreSkippedAndColumnsMayComeInAnyOrder) {
  const CsvTable table = parse_text(
      "# a comment\r\nspeed_mps,input,time_s\r\n0,0,0\r\nnull,0.5,0.5\r\n\r\n0.3,0.5,1\r\n"
      "0.5,0.5,\r\n0.6,NaN,2\r\n0.7,,3\r\n");
  const ExperimentData data = load_step_data(table, std::nullopt);
  EXPECT_EQ(data.t, (std::vector<double>{0.0, 1.0, 2.0, 3.0}));
  EXPECT_EQ(data.lines, (std::vector<std::int64_t>{3, 6, 8, 9}));
  EXPECT_DOUBLE_EQ(data.input, 0.5);
  EXPECT_EQ(data.input_origin, "input column");
  EXPECT_DOUBLE_EQ(load_step_data(table, 2.0).input, 2.0);
  EXPECT_NE(error_of([] {
              load_step_data(parse_text("time_s,speed_mps,input\n0,0,1\n1,1,2\n"), std::nullopt);
            }).find("synthetic.csv:3:"),
            std::string::npos);
}

}  // namespace
}  // namespace jaia_aie::identify
