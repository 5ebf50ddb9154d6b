#include "identify/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace jaia_aie::identify {

namespace {

// Continued fraction of the regularised incomplete beta function (modified Lentz).
double incomplete_beta_fraction(double a, double b, double x) {
  constexpr int kMaxIterations = 500;
  constexpr double kEpsilon = 1e-15;
  constexpr double kTiny = 1e-300;
  const double qab = a + b;
  const double qap = a + 1.0;
  const double qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEpsilon) break;
  }
  return h;
}

// I_x(a, b), the regularised incomplete beta function.
double regularised_incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * incomplete_beta_fraction(a, b, x) / a;
  return 1.0 - front * incomplete_beta_fraction(b, a, 1.0 - x) / b;
}

// Q(s, x) = Γ(s, x) / Γ(s), the regularised upper incomplete gamma function.
double regularised_upper_gamma(double s, double x) {
  if (x <= 0.0) return 1.0;
  constexpr int kMaxIterations = 1000;
  constexpr double kEpsilon = 1e-15;
  const double log_front = -x + s * std::log(x) - std::lgamma(s);
  if (x < s + 1.0) {
    // Series for P(s, x).
    double term = 1.0 / s;
    double sum = term;
    for (int n = 1; n < kMaxIterations; ++n) {
      term *= x / (s + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * kEpsilon) break;
    }
    return 1.0 - sum * std::exp(log_front);
  }
  // Continued fraction for Q(s, x) (modified Lentz).
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - s;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - s);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < kEpsilon) break;
  }
  return std::exp(log_front) * h;
}

// P(|T_ν| ≤ t) for t ≥ 0.
double student_t_two_sided_probability(double t, double nu) {
  return 1.0 - regularised_incomplete_beta(0.5 * nu, 0.5, nu / (nu + t * t));
}

}  // namespace

double normal_two_sided_quantile(double level) {
  // Bisection on erf: P(|Z| ≤ z) = erf(z / √2).
  double low = 0.0;
  double high = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (low + high);
    (std::erf(mid / std::sqrt(2.0)) < level ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

double student_t_quantile(double level, double degrees_of_freedom) {
  if (!(level > 0.0 && level < 1.0) || !(degrees_of_freedom > 0.0))
    throw std::invalid_argument("student_t_quantile: level in (0, 1) and ν > 0 required");
  if (std::isinf(degrees_of_freedom)) return normal_two_sided_quantile(level);
  // Bisection on a logarithmic scale: the quantile for ν = 1 and level 0.999999 is ~6e5.
  double low = 0.0;
  double high = 1e12;
  for (int i = 0; i < 300; ++i) {
    const double mid = low + 0.5 * (high - low);
    (student_t_two_sided_probability(mid, degrees_of_freedom) < level ? low : high) = mid;
    if (high - low <= 1e-13 * high) break;
  }
  return 0.5 * (low + high);
}

double chi_squared_survival(double x, double degrees_of_freedom) {
  return std::clamp(regularised_upper_gamma(0.5 * degrees_of_freedom, 0.5 * x), 0.0, 1.0);
}

WhitenessTest ljung_box(const std::vector<double>& residuals, int max_lags) {
  WhitenessTest test;
  const auto n = static_cast<int>(residuals.size());
  if (n < 10) return test;
  double mean = 0.0;
  for (double e : residuals) mean += e;
  mean /= n;
  double variance_sum = 0.0;
  for (double e : residuals) variance_sum += (e - mean) * (e - mean);
  if (!(variance_sum > 0.0)) return test;
  test.available = true;
  test.lags = std::min(max_lags, n - 1);
  const double band = 1.96 / std::sqrt(static_cast<double>(n));
  int outside = 0;
  double sum = 0.0;
  for (int k = 1; k <= test.lags; ++k) {
    double covariance_sum = 0.0;
    for (int t = k; t < n; ++t) {
      covariance_sum += (residuals[static_cast<std::size_t>(t)] - mean) *
                        (residuals[static_cast<std::size_t>(t - k)] - mean);
    }
    const double r = covariance_sum / variance_sum;
    if (std::fabs(r) > band) ++outside;
    sum += r * r / (n - k);
  }
  test.q = n * (n + 2.0) * sum;
  test.p_value = chi_squared_survival(test.q, test.lags);
  test.fraction_outside = static_cast<double>(outside) / test.lags;
  test.white = test.p_value >= 0.05;
  return test;
}

double fit_percent(const std::vector<double>& measured, const std::vector<double>& predicted) {
  double mean = 0.0;
  for (double y : measured) mean += y;
  mean /= static_cast<double>(measured.size());
  double error_sum = 0.0;
  double spread_sum = 0.0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    error_sum += (measured[i] - predicted[i]) * (measured[i] - predicted[i]);
    spread_sum += (measured[i] - mean) * (measured[i] - mean);
  }
  if (!(spread_sum > 0.0)) return -std::numeric_limits<double>::infinity();
  return 100.0 * (1.0 - std::sqrt(error_sum) / std::sqrt(spread_sum));
}

}  // namespace jaia_aie::identify
