// The navigation filter's behaviour at the edges: angle wrap in every path (filter and smoother),
// time handling (duplicates, backwards, gaps, non-finite inputs), settings validation and the
// status bit names. The dense-reference comparisons are in navigation_filter_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "dense_navigation_reference.hpp"
#include "jaia_aie/navigation_filter.hpp"
#include "jaia_aie/rts_smoother.hpp"
#include "matrix_testing.hpp"

namespace {

using namespace jaia_aie;
using jaia_aie::reference::DenseNavigationFilter;
using jaia_aie::testing::MatricesNear;
using jaia_aie::testing::MatricesNearNormwise;

// ---- Angle wrap in every path ----

NavigationFilter<double> filter_at(double heading_rad, double speed, double yaw_rate) {
  NavigationSettings<double> s = default_navigation_settings<double>(InputSource::kNone);
  s.x0(kNavHeading) = heading_rad;
  s.x0(kNavSpeed) = speed;
  s.x0(kNavYawRate) = yaw_rate;
  s.x0(kNavCurrentNorth) = s.x0(kNavCurrentEast) = 0.0;
  s.P0_diagonal(kNavHeading) = 0.01;
  s.P0_diagonal(kNavSpeed) = 0.01;
  s.P0_diagonal(kNavCurrentNorth) = s.P0_diagonal(kNavCurrentEast) = 1e-4;
  NavigationFilter<double> f(s);
  f.predict_to(0.0);
  return f;
}

TEST(NavigationAngles, HeadingInnovationWrapsAcrossPi) {
  NavigationFilter<double> f = filter_at(kPi<double> - 0.01, 0.0, 0.0);
  // Initialise the heading channel first (the first reading re-initialises ψ), then a reading
  // 0.02 rad clockwise across the seam: innovation +0.02, not −2π + 0.02.
  ASSERT_TRUE(f.fuse_heading(kPi<double> - 0.01, 1e-4).ok());
  const Status s = f.fuse_heading(-kPi<double> + 0.01, 1e-4);
  EXPECT_TRUE(s.ok()) << s.bits;
  EXPECT_NEAR(f.innovation(kSensorHeading)(0), 0.02, 1e-12);
  // Two equal-weight readings: the estimate is half-way, i.e. exactly on the seam (±π).
  EXPECT_NEAR(std::fabs(f.state()(kNavHeading)), kPi<double>, 1e-4);
  EXPECT_LE(f.state()(kNavHeading), kPi<double>);
  EXPECT_GT(f.state()(kNavHeading), -kPi<double>);
}

TEST(NavigationAngles, CourseInnovationWrapsAcrossNorth) {
  // Heading 359°, moving at 2 m/s; a course of 1° is 2° clockwise.
  NavigationFilter<double> f = filter_at(-kRadiansPerDegree, 2.0, 0.0);
  const Status s = f.fuse_course_over_ground(kRadiansPerDegree, 1e-4);
  EXPECT_TRUE(s.ok()) << s.bits;
  EXPECT_NEAR(f.innovation(kSensorCog)(0), 2.0 * kRadiansPerDegree, 1e-12);
  EXPECT_GT(f.state()(kNavHeading), -kRadiansPerDegree);  // moved clockwise, towards 0
  // And given as 361° (outside [0, 2π)): the same innovation.
  NavigationFilter<double> g = filter_at(-kRadiansPerDegree, 2.0, 0.0);
  g.fuse_course_over_ground(361.0 * kRadiansPerDegree, 1e-4);
  EXPECT_NEAR(g.innovation(kSensorCog)(0), 2.0 * kRadiansPerDegree, 1e-12);
}

TEST(NavigationAngles, PredictionWrapsAcrossPi) {
  NavigationFilter<double> f = filter_at(kPi<double> - 0.01, 1.0, 0.1);
  ASSERT_TRUE(f.predict_to(0.5).ok());
  // ψ' = r = 0.1 (no drag for the kinematic model): π − 0.01 + 0.05 wraps to −π + 0.04.
  EXPECT_NEAR(f.state()(kNavHeading), -kPi<double> + 0.04, 1e-12);
  // Heading south-ish: north decreases.
  EXPECT_LT(f.state()(kNavNorth), -0.49);
}

TEST(NavigationAngles, SmootherWrapsAcrossPi) {
  // A steady turn across the seam: the smoothed heading must step by ~r dt between records,
  // never by ~2π (the unwrapped difference would pull the estimate to the far side).
  NavigationFilter<double> f = filter_at(kPi<double> - 0.05, 1.0, 0.1);
  std::vector<NavigationFilter<double>::Record> records;
  for (int k = 0; k <= 20; ++k) {
    const double t = 0.1 * k;
    f.predict_to(t);
    f.fuse_heading(wrap_pi(kPi<double> - 0.05 + 0.1 * t), 1e-4);
    records.push_back(f.record());
  }
  std::vector<SmoothedEstimate<double, kNavMaxStates>> smoothed(records.size());
  ASSERT_TRUE(rts_smooth(records.data(), records.size(), smoothed.data()).ok());
  for (std::size_t k = 0; k < smoothed.size(); ++k) {
    const double expected = wrap_pi(kPi<double> - 0.05 + 0.01 * static_cast<double>(k));
    EXPECT_NEAR(wrap_pi(smoothed[k].state(kNavHeading) - expected), 0.0, 2e-3) << k;
    EXPECT_LE(std::fabs(smoothed[k].state(kNavHeading)), kPi<double>);
  }
}

// ---- Time ----

TEST(NavigationTime, DuplicatedBackwardsAndLongGaps) {
  NavigationFilter<double> f = filter_at(0.3, 1.0, 0.02);
  ASSERT_TRUE(f.predict_to(1.0).ok());
  const Eigen::VectorXd x = f.state();
  const Eigen::MatrixXd P = f.covariance();
  // Duplicated timestamp: no prediction at all (bit-identical).
  EXPECT_EQ(f.predict_to(1.0).bits, 0u);
  EXPECT_TRUE(MatricesNear(f.state(), x, 0.0));
  // Backwards and non-finite: reported, nothing changes.
  EXPECT_TRUE(f.predict_to(0.5).has(kTimeWentBackwards));
  EXPECT_TRUE(f.predict_to(std::numeric_limits<double>::quiet_NaN()).has(kTimeWentBackwards));
  EXPECT_TRUE(MatricesNear(f.state(), x, 0.0));
  EXPECT_TRUE(MatricesNear(f.covariance(), P, 0.0));
  EXPECT_EQ(f.time(), 1.0);
  // A 10⁶ s gap is max_substeps sub-steps (bounded work), and matches the dense filter's.
  DenseNavigationFilter dense(f.settings());
  dense.x = f.state()(dense.states());
  dense.P = f.covariance()(dense.states(), dense.states());
  dense.predict_to(1.0);
  ASSERT_TRUE(f.predict_to(1e6 + 1.0).ok());
  dense.predict_to(1e6 + 1.0);
  EXPECT_TRUE(MatricesNearNormwise(comparable(f.state(), dense.x, dense.states()), dense.x, 1e-12));
  EXPECT_TRUE(MatricesNearNormwise(Eigen::MatrixXd(f.covariance()(dense.states(), dense.states())),
                                   dense.P, 1e-12));
}

TEST(NavigationTime, NonFiniteAndInvalidMeasurementsAreNotFused) {
  NavigationFilter<double> f = filter_at(0.3, 1.0, 0.0);
  const Eigen::VectorXd x = f.state();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(f.fuse_gps(nan, 1.0, 1.0, 1.0).has(kNoMeasurement));
  EXPECT_TRUE(f.fuse_heading(nan, 1e-4).has(kNoMeasurement));
  EXPECT_TRUE(f.fuse_gps(1.0, 1.0, 0.0, 1.0).has(kInvalidMeasurementVariance));
  EXPECT_TRUE(f.fuse_heading(0.3, -1.0).has(kInvalidMeasurementVariance));
  EXPECT_TRUE(f.set_inputs(nan, 0.0).has(kNonFiniteInput));
  EXPECT_TRUE(MatricesNear(f.state(), x, 0.0));
  EXPECT_EQ(f.counts(kSensorGps).skipped, 1);
  EXPECT_EQ(f.counts(kSensorGps).fused, 0);
}

// ---- Settings ----

TEST(NavigationValidation, CreateReportsAndConstructorThrows) {
  const NavigationSettings<double> good = default_navigation_settings<double>();
  Validation v;
  EXPECT_TRUE(NavigationFilter<double>::create(good, &v).has_value());
  EXPECT_TRUE(v.ok());
  auto expect_invalid = [](const NavigationSettings<double>& s, const char* key) {
    Validation out;
    EXPECT_FALSE(NavigationFilter<double>::create(s, &out).has_value()) << key;
    ASSERT_FALSE(out.ok()) << key;
    EXPECT_NE(std::strstr(out.error, key), nullptr) << out.error;
    EXPECT_THROW(NavigationFilter<double>{s}, std::invalid_argument) << key;
  };
  NavigationSettings<double> s = good;
  s.speed.a = -1.0;
  expect_invalid(s, "speed.a");
  s = good;
  s.yaw.process_noise = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(s, "yaw.process_noise");
  s = good;
  s.P0_diagonal(kNavCurrentEast) = 0.0;
  expect_invalid(s, "P0_diagonal");
  s = good;
  s.gps.threshold = 0.0;
  expect_invalid(s, "threshold");
  s = good;
  s.max_substeps = 0;
  expect_invalid(s, "max_substeps");
  s = good;
  s.min_course_speed = -0.1;
  expect_invalid(s, "min_course_speed");
  // A kinematic channel ignores a and b.
  s = good;
  s.speed.source = InputSource::kNone;
  s.speed.a = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(NavigationFilter<double>::create(s).has_value());
}

TEST(NavigationStatus, BitNamesAreUniqueAndSnakeCase) {
  std::set<std::uint32_t> bits;
  std::set<std::string> names;
  for (const auto& [bit, name] : kStatusBitNames) {
    EXPECT_TRUE(bits.insert(bit).second) << name;
    EXPECT_TRUE(names.insert(name).second) << name;
    for (const char* c = name; *c != '\0'; ++c) EXPECT_TRUE(*c == '_' || std::islower(*c)) << name;
  }
}
}  // namespace
