#include "tune/search.hpp"

#include <algorithm>
#include <cstdio>
#include <new>
#include <nlopt.hpp>
#include <stdexcept>

#include "common/interrupt.hpp"

namespace jaia_aie::tune {

SearchProgress::SearchProgress(bool enabled)
    : enabled_(enabled), start_(Clock::now()), last_(start_) {}

double SearchProgress::elapsed_s() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

void SearchProgress::count(double cost) {
  check_interrupted();  // each evaluation is a pass over the log: a stop waits for one at most
  ++evaluations_;
  if (cost < best_) best_ = cost;
  if (!enabled_ || (evaluations_ & 15) != 0) return;
  const Clock::time_point now = Clock::now();
  if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(500))
    return;
  last_ = now;
  printed_ = true;
  std::fprintf(stderr, "\rtune: %-34s %7lld evaluations, %5.1f s", stage_.c_str(),
               static_cast<long long>(evaluations_), elapsed_s());
  std::fflush(stderr);
}

void SearchProgress::finish() {
  if (!printed_) return;
  std::fprintf(stderr, "\rtune: done: %lld evaluations in %.1f s%30s\n",
               static_cast<long long>(evaluations_), elapsed_s(), "");
  printed_ = false;
}

namespace {

struct CallbackData {
  const CostFunction* cost;
  Minimum* best;
  nlopt::opt* opt;
  bool interrupted = false;
};

double callback(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
  auto* d = static_cast<CallbackData*>(data);
  double c = kDivergedCost;
  try {
    c = (*d->cost)(x);
  } catch (const Interrupted&) {  // NLopt would turn it into a failure: stopped, rethrown below
    d->interrupted = true;
    d->opt->force_stop();
    return c;
  }
  if (c < d->best->cost) {
    d->best->cost = c;
    d->best->x = x;
  }
  return c;
}

}  // namespace

Minimum minimize(const CostFunction& cost, const std::vector<double>& x0,
                 const ParameterSpace& space, int max_evaluations) {
  Minimum best;
  best.x = x0;
  best.cost = cost(x0);
  const unsigned n = static_cast<unsigned>(x0.size());
  // BOBYQA needs at least two dimensions; a single parameter is searched by Sbplx.
  nlopt::opt opt(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX, n);
  opt.set_lower_bounds(space.lower);
  opt.set_upper_bounds(space.upper);
  opt.set_xtol_abs(1e-2);
  opt.set_ftol_abs(1e-7);
  opt.set_maxeval(max_evaluations);
  std::vector<double> step(n);
  for (unsigned i = 0; i < n; ++i)
    step[i] = std::min(1.0, 0.25 * (space.upper[i] - space.lower[i]));
  opt.set_initial_step(step);
  CallbackData data{&cost, &best, &opt};
  opt.set_min_objective(callback, &data);
  std::vector<double> x = x0;
  double value = 0.0;
  try {
    opt.optimize(x, value);
  } catch (const std::bad_alloc&) {
    throw;  // the environment (out of memory), not the search: the caller reports it
  } catch (const std::exception&) {
    // Round-off or an exhausted model: the best point seen so far is kept.
  }
  if (data.interrupted) throw Interrupted();
  return best;
}

}  // namespace jaia_aie::tune
