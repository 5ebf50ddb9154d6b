#include "replay/navigation_samples.hpp"

#include <memory>
#include <stdexcept>
#include <utility>

namespace jaia_aie {

// NavigationTrack's every-sample members: here, with the type they hold.
NavigationTrack::~NavigationTrack() = default;

void NavigationTrack::keep_every_sample() {
  every_sample_ = std::make_unique<NavigationSamples>(
      chunk_, [this](const Filter::Vector& x, const Filter::Matrix& P) { return point(x, P); });
}

std::int64_t NavigationTrack::sample_rows() const {
  return every_sample_ ? every_sample_->rows() : 0;
}

NavigationSampleRow NavigationTrack::sample_row(std::int64_t i) { return every_sample_->row(i); }

NavigationSamples::NavigationSamples(std::size_t chunk, ToPoint point)
    : point_(std::move(point)), records_(chunk), rows_(chunk) {}

void NavigationSamples::add(const Filter::Record& record, Status status, std::int64_t k) {
  records_.push_back(Entry{record, status, k});
}

void NavigationSamples::push_row(const Entry& entry, const NavigationPoint& smooth) {
  NavigationSampleRow row;
  row.t_s = entry.record.time;
  row.nav = point_(entry.record.filtered_state(), entry.record.filtered_cov());
  row.nav.status = entry.status;
  row.smooth = smooth;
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
  SmoothedEstimate<double, Filter::kStates> smoothed{later.record.time, x, P};
  NavigationPoint point = point_(x, P);
  point.status = status;
  push_row(later, point);
  while (--cursor_ >= 0) {
    const Entry entry = records_[cursor_];
    if (entry.k >= 0) break;  // the previous grid step: its own call
    SmoothedEstimate<double, Filter::kStates> earlier;
    const Status step = rts_step(entry.record, later.record, smoothed, earlier);
    point = point_(earlier.state, earlier.covariance);
    point.status = step;
    push_row(entry, point);
    smoothed = earlier;
    later = entry;
  }
}

}  // namespace jaia_aie
