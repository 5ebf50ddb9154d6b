#pragma once
// A bounded hand-over of batches from one producer thread to one or more consumer threads (each
// batch to one of them, in push order): a fixed number of batches circulates (empty → filled by
// the producer → consumed → empty again), so memory stays bounded whatever the length of the
// stream, and nobody spins.
#include <array>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>

namespace jaia_aie {

template <class Batch, std::size_t kBatches = 4>
class HandOff {
 public:
  HandOff() {
    for (Batch& batch : batches_) free_.push_back(&batch);
  }
  HandOff(const HandOff&) = delete;
  HandOff& operator=(const HandOff&) = delete;

  /// Producer: an empty batch, as the consumer recycled it (waits for one); nullptr once aborted.
  Batch* next_empty() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return aborted_ || !free_.empty(); });
    if (aborted_) return nullptr;
    Batch* batch = free_.front();
    free_.pop_front();
    return batch;
  }
  void push_full(Batch* batch) { put(full_, batch); }
  /// Consumer: the next full batch, in the order pushed; nullptr when finished and all
  /// consumed, or aborted.
  Batch* next_full() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return aborted_ || finished_ || !full_.empty(); });
    if (aborted_ || full_.empty()) return nullptr;
    Batch* batch = full_.front();
    full_.pop_front();
    return batch;
  }
  void recycle(Batch* batch) { put(free_, batch); }
  /// Producer: no more batches.
  void finish() { set(finished_); }
  /// Either side: stop the other (its next call returns nullptr).
  void abort() { set(aborted_); }

 private:
  void put(std::deque<Batch*>& queue, Batch* batch) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue.push_back(batch);
    }
    changed_.notify_all();
  }
  void set(bool& flag) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      flag = true;
    }
    changed_.notify_all();
  }

  std::array<Batch, kBatches> batches_;
  std::deque<Batch*> free_, full_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool finished_ = false, aborted_ = false;
};

}  // namespace jaia_aie
