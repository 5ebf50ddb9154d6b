#pragma once
// Shared pieces of the Python bindings (module _core of the package jaia_aie): the
// configuration from a Python object, numpy arrays that own a std::vector, and the
// registration functions, one per file.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/interrupt.hpp"
#include "config/config.hpp"

namespace jaia_aie::python {

namespace nb = nanobind;

/// A read-only 1-D float64 array (any numpy array, converted if needed).
using InputArray = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

/// None (the built-in defaults), a Config, a path (str or os.PathLike: load_config) or a dict
/// with the keys of the JSON configuration (serialised and read by parse_config, so errors name
/// the key as for a file; the source is "<config>").
Config to_config(nb::handle config);

/// "surge" or "heading"; ValueError otherwise.
Channel parse_channel(const std::string& name);

/// The channel's settings as the replay uses them (the surge V2 follows its measurement).
ChannelConfig channel_config(const Config& config, Channel channel);

/// A numpy array that takes ownership of `values` (no copy).
template <class T>
nb::object to_numpy(std::vector<T>&& values) {
  auto* owned = new std::vector<T>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  const std::size_t size = owned->size();
  return nb::cast(nb::ndarray<nb::numpy, T, nb::ndim<1>>(owned->data(), {size}, owner));
}

/// An uninitialised buffer for run()'s outputs (a std::vector would first zero it: one more
/// pass over memory than the loop that fills it), handed to numpy without a copy.
template <class T>
struct Buffer {
  explicit Buffer(std::size_t n) : data(new T[n]), size(n) {}
  std::unique_ptr<T[]> data;
  std::size_t size;
  T& operator[](std::size_t i) { return data[i]; }
};

template <class T>
nb::object to_numpy(Buffer<T>&& buffer) {
  T* owned = buffer.data.release();
  nb::capsule owner(owned, [](void* p) noexcept { delete[] static_cast<T*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, T, nb::ndim<1>>(owned, {buffer.size}, owner));
}

/// A C-ordered rows × columns numpy array that takes ownership of `values`.
inline nb::object to_numpy_2d(std::vector<double>&& values, std::size_t rows, std::size_t columns) {
  auto* owned = new std::vector<double>(std::move(values));
  nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<std::vector<double>*>(p); });
  return nb::cast(
      nb::ndarray<nb::numpy, double, nb::ndim<2>>(owned->data(), {rows, columns}, owner));
}

/// One filter object's runs (run_in_blocks): the mutex that serialises them and whether one is
/// stepping the filter now. Only touched with the GIL held, except the mutex itself.
struct RunState {
  std::mutex mutex;
  bool running = false;
};

inline std::map<const void*, std::shared_ptr<RunState>>& run_states() {
  static std::map<const void*, std::shared_ptr<RunState>> states;
  return states;
}

/// run()'s loop: body(begin, end) over [0, n) in blocks with the GIL released. Runs of one
/// object from several threads are serialised (run() releases the GIL, so two could otherwise
/// step one filter at once); between blocks Python's signals are checked, so Ctrl-C raises
/// KeyboardInterrupt within a block's time (the filter stays at the step it reached).
template <class Body>
void run_in_blocks(const void* object, std::size_t n, Body&& body) {
  std::shared_ptr<RunState>& slot = run_states()[object];
  if (!slot) slot = std::make_shared<RunState>();
  const std::shared_ptr<RunState> state = slot;
  {
    nb::gil_scoped_release release;
    state->mutex.lock();
  }
  state->running = true;
  struct Finish {
    const void* object;
    const std::shared_ptr<RunState>& state;
    ~Finish() {
      state->running = false;
      state->mutex.unlock();
      if (state.use_count() == 2) run_states().erase(object);  // no other thread waits
    }
  } finish{object, state};
  constexpr std::size_t kBlock = std::size_t{1} << 16;  // ~1 ms of the slowest filter's steps
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::size_t end = std::min(n, begin + kBlock);
    {
      nb::gil_scoped_release release;
      body(begin, end);
    }
    if (PyErr_CheckSignals() != 0) throw nb::python_error();
  }
}

/// A command's work (`work()`: C++ only, it must not touch a Python object) on a worker thread,
/// while this thread waits with the GIL released and wakes every 20 ms to let Python run its
/// signal handlers. When one raises (Ctrl-C: KeyboardInterrupt), every interruptible work is
/// asked to stop (request_interrupt: the work's check_interrupted() throws at its next call,
/// within one tuning evaluation or 65536 rows), the worker is joined and the exception is raised
/// here. A work stopped by another thread's request (batch's threads) raises KeyboardInterrupt.
template <class Work>
auto interruptible(Work&& work) -> decltype(work()) {
  using Result = decltype(work());
  std::packaged_task<Result()> task(std::forward<Work>(work));
  std::future<Result> result = task.get_future();
  std::thread worker([&task] {
    const InterruptScope scope;
    task();
  });
  bool signalled = false;
  for (bool done = false; !done;) {
    {
      nb::gil_scoped_release release;
      done = result.wait_for(std::chrono::milliseconds(20)) == std::future_status::ready;
    }
    if (!done && !signalled && PyErr_CheckSignals() != 0) {
      signalled = true;  // the Python exception is set; the work is told to stop
      request_interrupt();
    }
  }
  worker.join();
  if (signalled) throw nb::python_error();
  try {
    return result.get();
  } catch (const Interrupted&) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw nb::python_error();
  }
}

/// Called by every method that changes a filter: refuses while another thread's run() steps it.
inline void refuse_while_running(const void* object) {
  const auto found = run_states().find(object);
  if (found != run_states().end() && found->second->running)
    throw std::runtime_error(
        "this filter is being stepped by run() in another thread: use one filter per thread, or "
        "wait for run() to return");
}

void bind_config(nb::module_& m);
void bind_filters(nb::module_& m);
void bind_navigation(nb::module_& m);
void bind_commands(nb::module_& m);
void bind_geometry(nb::module_& m);

}  // namespace jaia_aie::python
