#pragma once
// Stopping a long computation from outside (Python's Ctrl-C, python/src/bindings.hpp): the work
// checks now and then whether a stop was requested and unwinds with Interrupted.
#include <cstdint>
#include <stdexcept>

namespace jaia_aie {

/// A long computation stopped because a stop was requested (Python's Ctrl-C): neither bad input
/// nor an internal error. Thrown by check_interrupted().
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

/// Marks the calling thread's work as interruptible while it lives: check_interrupted() then
/// throws Interrupted once request_interrupt() is called after the scope began. Outside any
/// scope (the command line, which Ctrl-C simply ends) check_interrupted() never throws.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  std::uint64_t previous_;
};

/// Asks every interruptible work in progress, in any thread, to stop at its next check.
void request_interrupt() noexcept;

/// Throws Interrupted if this thread's work is interruptible and a stop was requested since it
/// began. Cheap (an atomic load): called every few milliseconds of work (each tuning evaluation,
/// every 65536 rows read).
void check_interrupted();

}  // namespace jaia_aie
