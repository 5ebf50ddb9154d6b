#include "log/resampler.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "common/errors.hpp"
#include "common/temporary_file.hpp"

namespace jaia_aie::log {

namespace {

using grid::kNaN;
constexpr int kChunkSteps = 1024;
constexpr std::int64_t kMaxStepsInMemory = 4096;

}  // namespace

/// A FIFO of resolved steps in an anonymous temporary file (only used when a sensor stops for
/// longer than kMaxStepsInMemory steps).
class StepSpill {
 public:
  StepSpill() = default;
  StepSpill(const StepSpill&) = delete;
  StepSpill& operator=(const StepSpill&) = delete;
  ~StepSpill() {
    if (file_ != nullptr) std::fclose(file_);
  }
  bool empty() const { return count_ == 0; }
  void push(const ResampledStep& step) {
    if (file_ == nullptr) {
      file_ = anonymous_temporary_file("the resampler's step spill");
    }
    if (count_ == 0) {
      read_offset_ = write_offset_ = 0;
      front_ = step;
    }
    if (std::fseek(file_, write_offset_, SEEK_SET) != 0 ||
        std::fwrite(&step, sizeof step, 1, file_) != 1)
      throw InputError(temporary_write_error("the resampler's step spill", errno));
    write_offset_ += static_cast<long>(sizeof step);
    ++count_;
  }
  double front_time() const { return front_.t; }
  void pop(ResampledStep& step) {
    step = front_;
    read_offset_ += static_cast<long>(sizeof step);
    --count_;
    if (count_ > 0) {
      if (std::fseek(file_, read_offset_, SEEK_SET) != 0 ||
          std::fread(&front_, sizeof front_, 1, file_) != 1)
        throw InputError("cannot read back the temporary step file");
    }
  }

 private:
  std::FILE* file_ = nullptr;
  long read_offset_ = 0, write_offset_ = 0;
  std::int64_t count_ = 0;
  ResampledStep front_;
};

ResampledStep& Resampler::PendingSteps::push(double t, std::int64_t k) {
  if (static_cast<std::size_t>(end_ - front_) == steps_.size()) grow();
  ResampledStep& step = (*this)[end_++];
  step.t = t;
  step.k = k;
  step.v.fill(kNaN);
  return step;
}

void Resampler::PendingSteps::grow() {
  std::vector<ResampledStep> bigger(steps_.size() * 2);
  for (std::int64_t k = front_; k < end_; ++k)
    bigger[static_cast<std::size_t>(k) & (bigger.size() - 1)] = (*this)[k];
  steps_.swap(bigger);
}

Resampler::Resampler(double step_s, double max_gap_s, Emit emit)
    : emit_(std::move(emit)),
      grid_(step_s, max_gap_s,
            grid::HeldLayout{kPositionSignal, kHeadingSignal, kHeldNorth, kHeldEast,
                             kHeldHeadingDeg}),
      spill_(new StepSpill) {
  using grid::SignalKind;
  const std::array<std::pair<SignalKind, int>, kSignalCount> layout = {{
      {SignalKind::kPosition, kNorth},
      {SignalKind::kAngleDegrees, kHeadingDeg},
      {SignalKind::kLinear, kSogValue},
      {SignalKind::kPosition, kTrueNorth},
      {SignalKind::kAngleDegrees, kTrueHeadingDeg},
      {SignalKind::kLinear, kTrueSpeedValue},
      {SignalKind::kLinear, kTrueThrustValue},
      {SignalKind::kLinear, kTrueTorqueValue},
      {SignalKind::kHold, kThrottleValue},
      {SignalKind::kHold, kRudderValue},
  }};
  for (int s = 0; s < kSignalCount; ++s) {
    grid_.signal(s).kind = layout[s].first;
    grid_.signal(s).slot = layout[s].second;
  }
  grid_.signal(kSogSignal).integral_slot = kSogIntegral;
}

Resampler::~Resampler() = default;

void Resampler::begin_row(double t) {
  // A long jump in time creates many steps: they are created, resolved and handed on in chunks
  // so that the ring stays small.
  grid_.begin_row(t, kChunkSteps, [this] {
    emit_ready();
    return true;
  });
}

void Resampler::set_origin(double lat_deg, double lon_deg) {
  grid_.set_plane(TangentPlane(lat_deg, lon_deg));
}

void Resampler::add(SignalId id, double t, double a, double b) { grid_.signal(id).add(t, a, b); }

bool Resampler::end_row(double t) {
  const bool starts = grid_.end_row(t);
  emit_ready();
  return starts;
}

// Hands on the steps that are resolved and inside the grid's span known so far (the grid ends at
// the last time with both a fix and a heading). Resolved steps beyond that span wait; when many
// wait (a sensor stopped for a long time), they go to the spill file, so memory stays bounded.
void Resampler::emit_ready() {
  const double bound =
      std::min(grid_.signal(kPositionSignal).cur.t, grid_.signal(kHeadingSignal).cur.t);
  drain_spill(bound);
  PendingSteps& pending = grid_.steps();
  if (spill_->empty()) {
    while (!pending.empty()) {
      const std::int64_t k = pending.front();
      if (!grid_.resolved(k) || !(pending[k].t <= bound)) break;
      emit_(pending[k], pending[k].k);
      pending.pop();
    }
  }
  while (pending.end() - pending.front() > kMaxStepsInMemory && grid_.resolved(pending.front())) {
    spill_->push(pending[pending.front()]);
    pending.pop();
  }
}

void Resampler::drain_spill(double bound) {
  ResampledStep step;
  while (!spill_->empty() && spill_->front_time() <= bound) {
    spill_->pop(step);
    emit_(step, step.k);
  }
}

void Resampler::finish() {
  grid_.finish();
  const double end =
      std::min(grid_.signal(kPositionSignal).cur.t, grid_.signal(kHeadingSignal).cur.t);
  drain_spill(end);
  if (!spill_->empty()) return;  // the rest lies beyond the grid's end
  PendingSteps& pending = grid_.steps();
  while (!pending.empty() && pending[pending.front()].t <= end) {
    emit_(pending[pending.front()], pending[pending.front()].k);
    pending.pop();
  }
}

}  // namespace jaia_aie::log
