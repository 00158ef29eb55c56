#include "rsm/f_distribution.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tuberflow::apps::rsm
{
namespace
{
/// Continued fraction for I_x(a, b) (Numerical Recipes eq. 6.4.5), evaluated by the modified
/// Lentz method; converges quickly for x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double a, double b, double x)
{
  constexpr int max_iterations = 10000;
  constexpr double eps = 1e-16;
  constexpr double tiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < tiny)
    d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= max_iterations; ++m)
  {
    const double m2 = 2.0 * m;
    // even step: d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m))
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny)
      d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny)
      c = tiny;
    d = 1.0 / d;
    h *= d * c;
    // odd step: d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1))
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny)
      d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny)
      c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps)
      return h;
  }
  throw std::runtime_error(
      "regularized_incomplete_beta: continued fraction did not converge for a = " +
      std::to_string(a) + ", b = " + std::to_string(b) + ", x = " + std::to_string(x));
}

/// x^a (1 - x)^b / (a B(a, b)), the prefactor of the continued fraction, via logarithms.
double beta_prefactor(double a, double b, double x)
{
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  return std::exp(log_front) / a;
}
} // namespace

double regularized_incomplete_beta(double a, double b, double x)
{
  if (!(a > 0) || !(b > 0) || !(x >= 0 && x <= 1))
    throw std::invalid_argument(
        "regularized_incomplete_beta: need a > 0, b > 0, 0 <= x <= 1 (got a = " +
        std::to_string(a) + ", b = " + std::to_string(b) + ", x = " + std::to_string(x) + ")");
  if (x == 0)
    return 0;
  if (x == 1)
    return 1;
  // Use the fraction where it converges fast; otherwise the symmetry I_x(a,b) = 1 - I_{1-x}(b,a).
  if (x < (a + 1.0) / (a + b + 2.0))
    return beta_prefactor(a, b, x) * beta_continued_fraction(a, b, x);
  return 1.0 - beta_prefactor(b, a, 1.0 - x) * beta_continued_fraction(b, a, 1.0 - x);
}

double f_cdf(double f, double d1, double d2)
{
  if (!(d1 > 0) || !(d2 > 0))
    throw std::invalid_argument("f_cdf: degrees of freedom must be positive");
  if (std::isnan(f))
    return std::numeric_limits<double>::quiet_NaN();
  if (f <= 0)
    return 0;
  if (std::isinf(f))
    return 1;
  // P(X <= f) = I_{d1 f / (d1 f + d2)}(d1/2, d2/2)
  return regularized_incomplete_beta(d1 / 2.0, d2 / 2.0, d1 * f / (d1 * f + d2));
}

double f_survival(double f, double d1, double d2)
{
  if (!(d1 > 0) || !(d2 > 0))
    throw std::invalid_argument("f_survival: degrees of freedom must be positive");
  if (std::isnan(f))
    return std::numeric_limits<double>::quiet_NaN();
  if (f <= 0)
    return 1;
  if (std::isinf(f))
    return 0;
  // P(X > f) = I_{d2 / (d2 + d1 f)}(d2/2, d1/2)
  return regularized_incomplete_beta(d2 / 2.0, d1 / 2.0, d2 / (d2 + d1 * f));
}
} // namespace tuberflow::apps::rsm
