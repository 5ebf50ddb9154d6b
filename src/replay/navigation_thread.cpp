#include "replay/navigation_thread.hpp"

#include <stdexcept>

namespace jaia_aie {

NavigationThread::NavigationThread(NavigationTrack& track)
    : thread_([this, &track] {
        try {
          run(track);
        } catch (...) {
          error_ = std::current_exception();
          hand_off_.abort();
        }
      }) {}

NavigationThread::~NavigationThread() { stop(); }

void NavigationThread::stop() {
  if (thread_.joinable()) {
    hand_off_.abort();
    thread_.join();
  }
}

NavigationThread::Batch& NavigationThread::batch() {
  if (batch_ != nullptr &&
      (batch_->samples.size() >= kSamplesPerBatch || batch_->steps.size() >= kStepsPerBatch)) {
    hand_off_.push_full(batch_);
    batch_ = nullptr;
  }
  if (batch_ == nullptr) {
    batch_ = hand_off_.next_empty();
    if (batch_ == nullptr) {  // the thread stopped: its error is the cause
      thread_.join();
      if (error_) std::rethrow_exception(error_);
      throw std::logic_error("navigation: the filter's thread stopped without an error");
    }
    batch_->samples.reserve(kSamplesPerBatch);  // once per batch: the capacity stays
    batch_->steps.reserve(kStepsPerBatch);
  }
  return *batch_;
}

void NavigationThread::add_sample(const LogSample& sample) { batch().samples.push_back(sample); }

void NavigationThread::step(const GridStep& g, const NavigationInputs& inputs) {
  Batch& b = batch();
  b.steps.push_back({g, inputs, b.samples.size()});
}

void NavigationThread::finish() {
  if (batch_ != nullptr) hand_off_.push_full(batch_);
  batch_ = nullptr;
  hand_off_.finish();
  thread_.join();
  if (error_) std::rethrow_exception(error_);
}

void NavigationThread::run(NavigationTrack& track) {
  while (Batch* b = hand_off_.next_full()) {
    std::size_t next = 0;
    for (const Step& s : b->steps) {
      for (; next < s.samples_before; ++next) track.add_sample(b->samples[next]);
      track.step(s.grid);
      track.hold_inputs(s.inputs);
    }
    for (; next < b->samples.size(); ++next) track.add_sample(b->samples[next]);
    b->samples.clear();
    b->steps.clear();
    hand_off_.recycle(b);
  }
}

}  // namespace jaia_aie
