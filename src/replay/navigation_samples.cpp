#include "replay/navigation_samples.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "replay/packed_symmetric.hpp"

namespace jaia_aie {

// NavigationTrack's every-sample members: here, with the type they hold.
NavigationTrack::~NavigationTrack() = default;

void NavigationTrack::keep_every_sample() {
  every_sample_ = std::make_unique<NavigationSamples>(
      chunk_, [this](const Filter::Vector& x, const Filter::Matrix& P, const BiasSensitivity& j) {
        return point(x, P, j);
      });
}

std::int64_t NavigationTrack::sample_rows() const {
  return every_sample_ ? every_sample_->rows() : 0;
}

NavigationSampleRow NavigationTrack::sample_row(std::int64_t i) { return every_sample_->row(i); }

NavigationUpdates NavigationSamples::no_updates() {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  NavigationUpdates out;
  for (NavigationUpdate& update : out) update = {{kNone, kNone}, {kNone, kNone}, kNone, kNone};
  return out;
}

void NavigationSamples::note_update(const Filter& filter, NavigationSensor sensor, double scale) {
  NavigationUpdate& update = pending_[sensor];
  const auto& innovation = filter.innovation(sensor);
  const auto& covariance = filter.innovation_covariance(sensor);
  const int size = sensor == kSensorGps || sensor == kSensorVelocity ? 2 : 1;
  for (int i = 0; i < size; ++i) {
    update.innovation[i] = innovation(i) * scale;
    update.sd[i] = std::sqrt(covariance(i, i)) * scale;
  }
  update.nis = filter.nis(sensor);
  update.gate = detail::navigation_gate(filter.settings(), sensor).threshold;
}

NavigationSamples::NavigationSamples(std::size_t chunk, ToPoint point)
    : point_(std::move(point)), records_(chunk), rows_(chunk) {}

NavigationSamples::Entry NavigationSamples::pack(const Filter::Record& r, Status status,
                                                 std::int64_t k) {
  Entry e;
  e.time = r.time;
  std::copy(r.predicted, r.predicted + kStates, e.predicted);
  std::copy(r.filtered, r.filtered + kStates, e.filtered);
  pack_lower<kStates>(r.predicted_covariance, e.predicted_covariance);
  pack_lower<kStates>(r.filtered_covariance, e.filtered_covariance);
  for (int n = 0; n < detail::kNavTransitionPatternSize; ++n) {
    const detail::NavigationTransitionEntry& p = detail::kNavTransitionPattern[n];
    e.transition[n] = r.transition[p.column * kStates + p.row];
  }
  e.status = status;
  e.k = k;
  e.updates = no_updates();
  return e;
}

NavigationSamples::Filter::Record NavigationSamples::unpack(const Entry& e) {
  Filter::Record r{};
  r.time = e.time;
  std::copy(e.predicted, e.predicted + kStates, r.predicted);
  std::copy(e.filtered, e.filtered + kStates, r.filtered);
  unpack_lower<kStates>(e.predicted_covariance, r.predicted_covariance);
  unpack_lower<kStates>(e.filtered_covariance, r.filtered_covariance);
  Eigen::Map<Filter::Matrix>(r.transition).setIdentity();
  for (int n = 0; n < detail::kNavTransitionPatternSize; ++n) {
    const detail::NavigationTransitionEntry& p = detail::kNavTransitionPattern[n];
    r.transition[p.column * kStates + p.row] = e.transition[n];
  }
  r.change_rank = -1;  // not kept: rts_step does not read it
  return r;
}

void NavigationSamples::add(const Filter::Record& record, Status status, std::int64_t k,
                            const BiasSensitivity& j) {
  Entry entry = pack(record, status, k);
  entry.updates = pending_;
  pending_ = no_updates();
  entry.bias_sensitivity = j;
  records_.push_back(entry);
}

void NavigationSamples::push_row(const Entry& entry, const Filter::Record& record,
                                 const NavigationPoint& smooth) {
  NavigationSampleRow row;
  row.t_s = record.time;
  row.nav = point_(record.filtered_state(), record.filtered_cov(), entry.bias_sensitivity);
  row.nav.status = entry.status;
  row.smooth = smooth;
  row.updates = entry.updates;
  rows_.push_back(row);
}

void NavigationSamples::smooth_back_from(std::int64_t k, const Filter::Vector& x,
                                         const Filter::Matrix& P, Status status) {
  if (!backward_) {
    backward_ = true;
    cursor_ = records_.size() - 1;
  }
  if (cursor_ < 0 || records_[cursor_].k != k)
    throw std::logic_error("navigation: the every-sample records do not match the grid");  // a bug
  Entry later = records_[cursor_];  // copies: a read may reload the spill's cache
  Filter::Record later_record = unpack(later);
  SmoothedEstimate<double, Filter::kStates> smoothed{later_record.time, x, P};
  NavigationPoint point = point_(x, P, later.bias_sensitivity);
  point.status = status;
  push_row(later, later_record, point);
  while (--cursor_ >= 0) {
    const Entry entry = records_[cursor_];
    if (entry.k >= 0) break;  // the previous grid step: its own call
    const Filter::Record record = unpack(entry);
    SmoothedEstimate<double, Filter::kStates> earlier;
    const Status step = rts_step(record, later_record, smoothed, earlier);
    point = point_(earlier.state, earlier.covariance, entry.bias_sensitivity);
    point.status = step;
    push_row(entry, record, point);
    smoothed = earlier;
    later_record = record;
  }
}

}  // namespace jaia_aie
