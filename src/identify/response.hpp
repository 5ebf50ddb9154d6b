#pragma once
// The analytic responses of p'' = -a p' + b u to an input u switched on at t0, written with
// the library's own zero-order-hold model: over τ = t − t0 ≥ 0 with constant u,
//
//     [p(t), p'(t)] = A2(τ) [p0, p'0] + B2(τ) u      (IncrementModel<T>::discretise at step τ)
//
// which is p'(t) = p'0 e^{−aτ} + (b u / a)(1 − e^{−aτ}) and
// p(t) = p0 + p'0 (1 − e^{−aτ})/a + (b u / a)[τ − (1 − e^{−aτ})/a]; before t0, p' = p'0.
// Templated on the scalar so the fits differentiate it with ceres::Jet.
#include "jaia_aie/model.hpp"

namespace jaia_aie::identify {

/// What a step or ramp file measures.
enum class ResponseKind {
  kSpeed,     ///< surge step: speed [m/s]
  kDistance,  ///< surge step: distance travelled [m]
  kHeading,   ///< heading ramp: heading [rad], unwrapped
  kYawRate,   ///< heading ramp: yaw rate [rad/s]
};

inline bool is_rate(ResponseKind kind) {
  return kind == ResponseKind::kSpeed || kind == ResponseKind::kYawRate;
}

/// The response at time t to input `input` switched on at t0, starting from rate `rate0`
/// (speed or yaw rate) and, for positions, from `offset` (distance or heading at t0).
template <class T>
T first_order_response(ResponseKind kind, double t, double input, const T& a, const T& b,
                       const T& t0, const T& rate0, const T& offset) {
  const T tau = T(t) - t0;
  if (!(tau > T(0.0))) return is_rate(kind) ? rate0 : offset + rate0 * tau;
  const auto model = IncrementModel<T>::discretise(a, b, T(1.0), tau);
  const T u(input);
  if (is_rate(kind)) return model.decay() * rate0 + model.B()(kVelocity) * u;
  return offset + model.lag() * rate0 + model.B()(kPosition) * u;
}

}  // namespace jaia_aie::identify
