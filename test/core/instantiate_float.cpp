// Every member of the real-time templates compiles for float (explicit
// instantiation): a compile error here is a build failure (jaia_aie_instantiation_check).
#include "jaia_aie/adaptive_input_estimator.hpp"
#include "jaia_aie/augmented_kalman_filter.hpp"
#include "jaia_aie/kalman_filter.hpp"
#include "jaia_aie/model.hpp"
#include "jaia_aie/navigation_filter.hpp"

template class jaia_aie::IncrementModel<float>;
template class jaia_aie::KalmanFilter<float>;
template class jaia_aie::AugmentedKalmanFilter<float>;
template class jaia_aie::AdaptiveInputEstimator<float, 4, 8>;
template class jaia_aie::AdaptiveInputEstimator<float, Eigen::Dynamic, Eigen::Dynamic>;
// The biases are run-time switches: one size per scalar.
template class jaia_aie::NavigationFilter<float>;
