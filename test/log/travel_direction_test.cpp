// The sign of ΔS (jaia_aie/step_grid.hpp, TravelDirection): astern is found within its
// documented lag, and the cases that must not flicker (a 70° crab, drift, noisy fixes at
// speed, a spin on the spot) keep the direction they had.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "jaia_aie/step_grid.hpp"

namespace jaia_aie::test {
namespace {

constexpr double kStep = 0.546;

/// The signs TravelDirection gives a track of grid steps: velocity (north, east) [m/s] and
/// heading [rad] per step, fix noise of sd_m per axis, and the SOG's path when with_sog.
struct Track {
  std::vector<double> vn, ve, heading;
};

std::vector<double> signs(const Track& track, double sd_m, bool with_sog, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  grid::TravelDirection direction;
  std::vector<double> out;
  double north = 0.0, east = 0.0, sog_integral = 0.0;
  for (std::size_t k = 0; k < track.heading.size(); ++k) {
    if (k > 0) {
      north += kStep * track.vn[k];
      east += kStep * track.ve[k];
      sog_integral += kStep * std::hypot(track.vn[k], track.ve[k]);
    }
    out.push_back(direction.update(static_cast<std::int64_t>(k), north + sd_m * noise(rng),
                                   east + sd_m * noise(rng), track.heading[k],
                                   with_sog ? sog_integral : grid::kNaN));
  }
  return out;
}

/// Constant speed [m/s] at `offset_rad` from a heading turning at `rate` [rad/step].
Track steady(int steps, double speed, double offset_rad, double heading0 = 0.3, double rate = 0.0) {
  Track t;
  for (int k = 0; k < steps; ++k) {
    const double h = heading0 + rate * k;
    t.heading.push_back(h);
    t.vn.push_back(speed * std::cos(h + offset_rad));
    t.ve.push_back(speed * std::sin(h + offset_rad));
  }
  return t;
}

int flips(const std::vector<double>& s) {
  int n = 0;
  for (std::size_t i = 1; i < s.size(); ++i) n += s[i] != s[i - 1];
  return n;
}

TEST(TravelDirection, AsternIsFoundWithinItsLagAndAheadAgain) {
  Track t = steady(60, 1.0, 0.0);
  const Track astern = steady(60, 1.0, kPi<double>);
  const Track ahead = steady(60, 1.0, 0.0);
  for (const Track* part : {&astern, &ahead}) {
    t.vn.insert(t.vn.end(), part->vn.begin(), part->vn.end());
    t.ve.insert(t.ve.end(), part->ve.begin(), part->ve.end());
    t.heading.insert(t.heading.end(), part->heading.begin(), part->heading.end());
  }
  for (bool with_sog : {false, true}) {
    const std::vector<double> s = signs(t, 0.02, with_sog);
    EXPECT_EQ(flips(s), 2);
    // A/L passes cos 105° once ~63 % of the window is astern (4 of 5 steps with L's noise),
    // then kConfirmations steps: at most kWindow + kConfirmations steps late.
    const int lag = grid::TravelDirection::kWindow + grid::TravelDirection::kConfirmations;
    EXPECT_EQ(s[59], 1.0);
    EXPECT_EQ(s[60 + lag], -1.0);
    EXPECT_EQ(s[119], -1.0);
    EXPECT_EQ(s[120 + lag], 1.0);
  }
}

TEST(TravelDirection, CrabDriftNoiseAndSpinsDoNotFlicker) {
  // Crabbing 70° to either side at 1 m/s, exact or with 0.3 m of fix noise.
  for (double crab : {70.0, -70.0})
    for (double sd : {0.0, 0.3})
      EXPECT_EQ(flips(signs(steady(500, 1.0, crab * kPi<double> / 180.0), sd, false)), 0)
          << crab << " " << sd;
  // Drifting at 0.05 m/s sideways and backwards: the path is below kMinPath_m.
  EXPECT_EQ(flips(signs(steady(500, 0.05, 2.5), 0.01, false)), 0);
  // A consumer GPS (1.5 m white per axis) drifting at 0.05 m/s: the fixes' path is mostly
  // noise, the speed over ground's is not, and it holds the direction.
  EXPECT_EQ(flips(signs(steady(500, 0.05, 2.5), 1.5, true)), 0);
  // The same GPS at 1.5 m/s ahead: astern would need the noise to reverse 2.2 m of path.
  EXPECT_EQ(flips(signs(steady(2000, 1.5, 0.0), 1.5, true)), 0);
  // A spin on the spot (60°/s) with 0.1 m/s of drift.
  EXPECT_EQ(flips(signs(steady(500, 0.1, 1.0, 0.0, 0.57), 0.02, false)), 0);
}

TEST(TravelDirection, GapsAndMissingFixesGiveNoEvidence) {
  grid::TravelDirection direction;
  // Astern at 1 m/s, but every third step lacks its fix: no window of kWindow known steps.
  for (std::int64_t k = 0; k < 100; ++k) {
    const double north = k % 3 == 0 ? grid::kNaN : -kStep * static_cast<double>(k);
    EXPECT_EQ(direction.update(k, north, 0.0, 0.0, grid::kNaN), 1.0) << k;
  }
  // Steps numbered across a gap (k jumps) are not consecutive either.
  grid::TravelDirection jumping;
  for (std::int64_t i = 0; i < 100; ++i)
    EXPECT_EQ(jumping.update(3 * i, -kStep * static_cast<double>(i), 0.0, 0.0, grid::kNaN), 1.0);
}

}  // namespace
}  // namespace jaia_aie::test
