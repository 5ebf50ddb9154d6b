// Every member of the real-time templates compiles for long double (explicit
// instantiation): a compile error here is a build failure (jaia_aie_instantiation_check).
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/model.hpp"
#include "jaia_aie/navigation_filter.hpp"

template class jaia_aie::IncrementModel<long double>;
template class jaia_aie::KalmanFilter<long double>;
template class jaia_aie::AugmentedKalmanFilter<long double>;
template class jaia_aie::AdaptiveInputEstimator<long double, 3, 4>;
template class jaia_aie::AdaptiveInputEstimator<long double, Eigen::Dynamic, Eigen::Dynamic>;
// The biases are run-time switches: one size per scalar.
template class jaia_aie::NavigationFilter<long double>;
