// Every member of the real-time templates compiles for double (explicit
// instantiation): a compile error here is a build failure (jaia_aie_instantiation_check).
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/model.hpp"
#include "jaia_aie/navigation_filter.hpp"

template class jaia_aie::IncrementModel<double>;
template class jaia_aie::KalmanFilter<double>;
template class jaia_aie::AugmentedKalmanFilter<double>;
template class jaia_aie::AdaptiveInputEstimator<double, 4, 8>;
template class jaia_aie::AdaptiveInputEstimator<double, 3, 4>;
template class jaia_aie::AdaptiveInputEstimator<double, 1, 1>;
template class jaia_aie::AdaptiveInputEstimator<double, 8, 16>;
template class jaia_aie::AdaptiveInputEstimator<double, Eigen::Dynamic, Eigen::Dynamic>;
// The biases are run-time switches: one size per scalar.
template class jaia_aie::NavigationFilter<double>;
