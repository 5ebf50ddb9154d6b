#pragma once
// The status every real-time step returns: a bitfield of what happened and what went wrong.
// Faults are reported, never repaired; the caller decides what to do.
#include <array>
#include <cstdint>
#include <utility>

namespace jaia_aie {

enum StatusBit : std::uint32_t {
  /// Informational: no (finite) measurement at this step; the filter only predicted.
  kNoMeasurement = 1u << 0,
  /// The state estimate or the innovation is not finite.
  kNonFiniteState = 1u << 1,
  /// The state covariance lost symmetry beyond round-off before it was symmetrised.
  kCovarianceAsymmetric = 1u << 2,
  /// The state covariance (or the innovation variance) is not positive definite.
  kCovarianceNotPositiveDefinite = 1u << 3,
  /// The RLS covariance P^θ has a non-positive or non-finite diagonal entry.
  kRlsCovarianceNotPositiveDefinite = 1u << 4,
  /// The 2×2 RLS gain system λR̃⁻¹ + Φ̃PΦ̃ᵀ is not positive definite.
  kRlsGainSingular = 1u << 5,
  /// The input-estimator coefficients θ are not finite.
  kNonFiniteCoefficients = 1u << 6,
  /// |û| exceeded the configured bound (max_abs_input): the input estimate is running away.
  kInputRunaway = 1u << 7,
  /// The input given to a known-input filter is not finite.
  kNonFiniteInput = 1u << 8,
  /// A navigation step was asked for a time before the filter's (or a non-finite time): nothing
  /// changed. (An equal time is a duplicated timestamp: no prediction, no bit.)
  kTimeWentBackwards = 1u << 9,
  /// A measurement variance given to the navigation filter is not finite and > 0: not fused.
  kInvalidMeasurementVariance = 1u << 10,
  /// A navigation measurement failed its χ² innovation gate and was not fused (per sensor).
  kGpsRejected = 1u << 11,
  kHeadingRejected = 1u << 12,
  kSogRejected = 1u << 13,
  kCogRejected = 1u << 14,
  /// A run of rejections persisted (a jump, not an outlier): the measured states were reset to
  /// the measurement with inflated covariance (per sensor).
  kGpsReset = 1u << 15,
  kHeadingReset = 1u << 16,
  kSogReset = 1u << 17,
  kCogReset = 1u << 18,
  /// The AIE's divergence monitor fired at this step: θ and P^θ were reset to their initial values.
  kInputReset = 1u << 19,
  /// The navigation filter's ground-velocity vector (SOG and COG together) was rejected / reset.
  kVelocityRejected = 1u << 20,
  kVelocityReset = 1u << 21,
  /// The navigation filter's yaw rate went beyond what the vehicle can do (max_yaw_rate): the
  /// heading and the yaw rate were re-initialised; the next compass reading sets the heading.
  kNavigationDiverged = 1u << 22,
};

inline constexpr std::array<std::pair<StatusBit, const char*>, 23> kStatusBitNames = {{
    {kNoMeasurement, "no_measurement"},
    {kNonFiniteState, "non_finite_state"},
    {kCovarianceAsymmetric, "covariance_asymmetric"},
    {kCovarianceNotPositiveDefinite, "covariance_not_positive_definite"},
    {kRlsCovarianceNotPositiveDefinite, "rls_covariance_not_positive_definite"},
    {kRlsGainSingular, "rls_gain_singular"},
    {kNonFiniteCoefficients, "non_finite_coefficients"},
    {kInputRunaway, "input_runaway"},
    {kNonFiniteInput, "non_finite_input"},
    {kTimeWentBackwards, "time_went_backwards"},
    {kInvalidMeasurementVariance, "invalid_measurement_variance"},
    {kGpsRejected, "gps_rejected"},
    {kHeadingRejected, "heading_rejected"},
    {kSogRejected, "sog_rejected"},
    {kCogRejected, "cog_rejected"},
    {kGpsReset, "gps_reset"},
    {kHeadingReset, "heading_reset"},
    {kSogReset, "sog_reset"},
    {kCogReset, "cog_reset"},
    {kInputReset, "input_reset"},
    {kVelocityRejected, "velocity_rejected"},
    {kVelocityReset, "velocity_reset"},
    {kNavigationDiverged, "navigation_diverged"},
}};

struct Status {
  std::uint32_t bits = 0;

  constexpr bool has(StatusBit bit) const noexcept { return (bits & bit) != 0; }
  constexpr void set(StatusBit bit) noexcept { bits |= bit; }
  /// True when no fault is flagged (a missing measurement is not a fault).
  constexpr bool ok() const noexcept {
    return (bits & ~static_cast<std::uint32_t>(kNoMeasurement)) == 0;
  }
};

}  // namespace jaia_aie
