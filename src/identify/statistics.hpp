#pragma once
// Distribution functions and goodness-of-fit statistics for the identification report. Written
// here (not taken from Boost) so the identifier depends only on the packages the project lists.
#include <vector>

namespace jaia_aie::identify {

/// The two-sided quantile t such that P(|T_ν| ≤ t) = level, Student-t with ν > 0 degrees of
/// freedom (ν = ∞ gives the normal quantile).
double student_t_quantile(double level, double degrees_of_freedom);

/// The normal quantile z with P(|Z| ≤ z) = level (1.959964 for 0.95).
double normal_two_sided_quantile(double level);

/// P(X > x) for X ~ χ²(k).
double chi_squared_survival(double x, double degrees_of_freedom);

/// Ljung–Box test of residual whiteness over `lags` autocorrelation lags.
struct WhitenessTest {
  bool available = false;  ///< false when there are too few residuals (N < 10)
  int lags = 0;
  double q = 0.0;        ///< Q = N (N + 2) Σ_{k=1..h} r_k² / (N − k)
  double p_value = 0.0;  ///< P(χ²(h) > Q)
  /// Fraction of r_1..r_h outside ±1.96/√N (about 5 % for white residuals).
  double fraction_outside = 0.0;
  bool white = false;  ///< p_value ≥ 0.05
};

/// Residuals in time order; h = min(max_lags, N − 1).
WhitenessTest ljung_box(const std::vector<double>& residuals, int max_lags = 20);

/// 100 (1 − ‖y − ŷ‖ / ‖y − ȳ‖); −inf if y has no variance.
double fit_percent(const std::vector<double>& measured, const std::vector<double>& predicted);

}  // namespace jaia_aie::identify
