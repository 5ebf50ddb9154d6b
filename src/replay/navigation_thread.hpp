#pragma once
// replay's navigation filter on a second thread during the forward pass. The filter and its
// smoother's composition cost more than the parsing and the increment filters together, and
// nothing in the increment filters waits for them: the reader's thread only hands on, in order,
// what NavigationTrack would have been called with (each raw sample; each grid step with the
// inputs the increment filters left there), and this thread makes exactly those calls. So the
// results are the single-threaded ones, bit for bit.
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

#include "common/hand_off.hpp"
#include "log/grid_step.hpp"
#include "log/log_sample.hpp"
#include "replay/navigation_track.hpp"

namespace jaia_aie {

class NavigationThread {
 public:
  /// Starts the thread; `track` is its own until finish() returns (touch nothing of it before,
  /// except NavigationTrack::inputs).
  explicit NavigationThread(NavigationTrack& track);
  /// Stops and joins the thread if finish() was not called (an exception).
  ~NavigationThread();
  NavigationThread(const NavigationThread&) = delete;
  NavigationThread& operator=(const NavigationThread&) = delete;

  /// As NavigationTrack::add_sample.
  void add_sample(const LogSample& sample);
  /// As NavigationTrack::step(g), then hold_inputs(inputs).
  void step(const GridStep& g, const NavigationInputs& inputs);
  /// Hands on the rest and waits for the thread; rethrows its error.
  void finish();

 private:
  struct Step {
    GridStep grid;
    NavigationInputs inputs;
    std::size_t samples_before;  ///< the batch's samples that come before this step
  };
  struct Batch {
    std::vector<LogSample> samples;
    std::vector<Step> steps;
  };
  static constexpr std::size_t kSamplesPerBatch = 4096, kStepsPerBatch = 1024;

  void run(NavigationTrack& track);
  /// The batch to fill, handing on a full one; throws the thread's error if it stopped.
  Batch& batch();
  void stop();

  HandOff<Batch> hand_off_;
  Batch* batch_ = nullptr;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace jaia_aie
