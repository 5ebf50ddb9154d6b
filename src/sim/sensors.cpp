#include "sim/sensors.hpp"

#include <algorithm>
#include <limits>

#include "jaia_aie/angles.hpp"
#include "sim/random_streams.hpp"

namespace jaia_aie::sim {

// ---- SampleClock ----

SampleClock::SampleClock(double rate_hz, double jitter_s, std::uint64_t seed, std::uint64_t stream)
    : period_s_(1.0 / rate_hz), jitter_s_(jitter_s), random_(seed, stream) {
  draw();
}

void SampleClock::advance() {
  ++index_;
  draw();
}

void SampleClock::draw() {
  const double jitter = jitter_s_ > 0.0 ? random_.uniform(-jitter_s_, jitter_s_) : 0.0;
  next_s_ = std::max(0.0, round_to_microsecond(static_cast<double>(index_) * period_s_ + jitter));
}

// ---- GpsModel ----

GpsModel::GpsModel(const Scenario& scenario)
    : p_(scenario.gps),
      noise_(scenario.seed, kGpsNoiseStream),
      bias_random_(scenario.seed, kGpsBiasStream),
      dropout_(scenario.seed, kGpsDropoutStream),
      outlier_(scenario.seed, kGpsOutlierStream),
      velocity_(scenario.seed, kGpsVelocityStream),
      hdop_(scenario.seed, kGpsHdopStream),
      bias_north_(p_.bias_std_m, p_.bias_time_constant_s),
      bias_east_(p_.bias_std_m, p_.bias_time_constant_s) {
  bias_north_.start(bias_random_);
  bias_east_.start(bias_random_);
  schedule_gap(0.0);
}

bool GpsModel::measure(LogRow& row, double ground_north_mps, double ground_east_mps) {
  if (has_previous_) {
    bias_north_.step(bias_random_, row.time_s - previous_s_);
    bias_east_.step(bias_random_, row.time_s - previous_s_);
  }
  has_previous_ = true;
  previous_s_ = row.time_s;
  // Every draw happens on every fix so that each stream stays aligned with the fix count.
  const FixQualityChange* change = quality_at(row.time_s);
  const double noise_std = change && !std::isnan(change->noise_sd_m)
                               ? change->noise_sd_m
                               : std::sqrt(p_.noise_variance_m2);
  const double white_north = noise_std * noise_.normal();
  const double white_east = noise_std * noise_.normal();
  const bool outlier = outlier_.uniform() < p_.outlier_probability;
  const double outlier_north = p_.outlier_std_m * outlier_.normal();
  const double outlier_east = p_.outlier_std_m * outlier_.normal();
  const double velocity_north = ground_north_mps + p_.sog_noise_std_mps * velocity_.normal();
  const double velocity_east = ground_east_mps + p_.sog_noise_std_mps * velocity_.normal();
  const double hdop_mean =
      change && !std::isnan(change->hdop_mean) ? change->hdop_mean : p_.hdop_mean;
  const double hdop =
      std::max(0.5, quantize(hdop_mean + p_.hdop_std * hdop_.normal(), kHdopResolution));

  while (row.time_s >= gap_end_s_) schedule_gap(gap_end_s_);
  if (row.time_s >= gap_start_s_) return false;
  if (change && change->quality == 0) return false;  // no fix: the receiver reports none

  // Without quality changes the correlated error enters unscaled (the bits of today's logs).
  const double bias_north = change ? change->bias_scale * bias_north_.value() : bias_north_.value();
  const double bias_east = change ? change->bias_scale * bias_east_.value() : bias_east_.value();
  row.gps_outlier = outlier;
  row.gps_north_m = row.true_north_m + bias_north + white_north + (outlier ? outlier_north : 0.0);
  row.gps_east_m = row.true_east_m + bias_east + white_east + (outlier ? outlier_east : 0.0);
  if (!p_.fix_quality_changes.empty()) {
    row.gps_quality = change ? change->quality : kAutonomousQuality;
    row.fix_sd_m = change ? change->reported_sd_m : LogRow::kMissing;
  }
  row.sog_mps = std::hypot(velocity_north, velocity_east);
  row.cog_deg = wrap_360(std::atan2(velocity_east, velocity_north) * kDegreesPerRadian);
  row.hdop = hdop;
  row.gps_mode = 3;
  return true;
}

const FixQualityChange* GpsModel::quality_at(double time_s) {
  const auto& changes = p_.fix_quality_changes;
  while (changes_passed_ < changes.size() && changes[changes_passed_].from_s <= time_s)
    ++changes_passed_;
  return changes_passed_ == 0 ? nullptr : &changes[changes_passed_ - 1];
}

void GpsModel::schedule_gap(double from_s) {
  if (p_.dropouts_per_hour <= 0.0) {
    gap_start_s_ = gap_end_s_ = std::numeric_limits<double>::infinity();
    return;
  }
  gap_start_s_ = from_s + dropout_.exponential(3600.0 / p_.dropouts_per_hour);
  gap_end_s_ = gap_start_s_ + dropout_.exponential(p_.dropout_mean_s);
}

// ---- CompassModel ----

CompassModel::CompassModel(const Scenario& scenario)
    : p_(scenario.compass),
      noise_(scenario.seed, kCompassNoiseStream),
      drift_random_(scenario.seed, kCompassBiasStream),
      drift_deg_(p_.bias_drift_std_deg, p_.bias_drift_time_constant_s) {
  drift_deg_.start(drift_random_);
}

void CompassModel::measure(LogRow& row) {
  if (has_previous_) drift_deg_.step(drift_random_, row.time_s - previous_s_);
  has_previous_ = true;
  previous_s_ = row.time_s;
  const double bias = p_.bias_deg + drift_deg_.value();
  const double raw = row.true_heading_deg + bias + p_.noise_std_deg * noise_.normal();
  row.heading_deg = wrap_360(quantize(wrap_360(raw), p_.quantization_deg));
}

// ---- TankInstruments ----

TankInstruments::TankInstruments(const Scenario& scenario)
    : distance_noise_m_(scenario.mission_settings.tank_distance_noise_m),
      speed_noise_mps_(scenario.mission_settings.tank_speed_noise_mps),
      noise_(scenario.seed, kTankStream) {}

void TankInstruments::measure(LogRow& row) {
  row.distance_m =
      quantize(row.true_distance_m + distance_noise_m_ * noise_.normal(), kTankDistanceResolutionM);
  row.speed_mps =
      quantize(row.true_surge_mps + speed_noise_mps_ * noise_.normal(), kTankSpeedResolutionMps);
}

}  // namespace jaia_aie::sim
