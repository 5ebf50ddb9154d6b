#include "common/interrupt.hpp"

#include <atomic>
#include <limits>

namespace jaia_aie {

namespace {

// Requests so far; a scope remembers the count at its start. kNotInterruptible: no scope.
std::atomic<std::uint64_t> interrupt_requests{0};
constexpr std::uint64_t kNotInterruptible = std::numeric_limits<std::uint64_t>::max();
thread_local std::uint64_t requests_at_scope_start = kNotInterruptible;

}  // namespace

InterruptScope::InterruptScope() : previous_(requests_at_scope_start) {
  requests_at_scope_start = interrupt_requests.load();
}

InterruptScope::~InterruptScope() { requests_at_scope_start = previous_; }

void request_interrupt() noexcept { interrupt_requests.fetch_add(1); }

void check_interrupted() {
  if (requests_at_scope_start != kNotInterruptible &&
      interrupt_requests.load(std::memory_order_relaxed) != requests_at_scope_start)
    throw Interrupted();
}

}  // namespace jaia_aie
