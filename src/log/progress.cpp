#include "log/progress.hpp"

#include <cstdio>

#include "common/interrupt.hpp"

namespace jaia_aie::log {

Progress::Progress(bool enabled, std::int64_t total_bytes)
    : enabled_(enabled), total_bytes_(total_bytes), start_(Clock::now()), last_(start_) {}

void Progress::update(std::int64_t rows, std::int64_t bytes) {
  check_interrupted();  // called every 65536 rows: a stop (Python's Ctrl-C) within milliseconds
  if (!enabled_) return;
  const auto now = Clock::now();
  if (now - last_ < std::chrono::milliseconds(500)) return;
  last_ = now;
  print(rows, bytes, now);
}

void Progress::finish(std::int64_t rows, std::int64_t bytes) {
  if (!enabled_ || !printed_) return;
  print(rows, bytes, Clock::now());
  std::fputc('\n', stderr);
}

void Progress::print(std::int64_t rows, std::int64_t bytes, Clock::time_point now) {
  printed_ = true;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  const double rate = seconds > 0.0 ? static_cast<double>(rows) / seconds : 0.0;
  if (total_bytes_ > 0) {
    std::fprintf(stderr, "\rjaia-aie: %lld rows, %.0f rows/s, %3.0f%%",
                 static_cast<long long>(rows), rate,
                 100.0 * static_cast<double>(bytes) / static_cast<double>(total_bytes_));
  } else {
    std::fprintf(stderr, "\rjaia-aie: %lld rows, %.0f rows/s", static_cast<long long>(rows), rate);
  }
  std::fflush(stderr);
}

}  // namespace jaia_aie::log
