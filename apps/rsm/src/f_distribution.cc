#include "rsm/f_distribution.h"

#include <boost/math/special_functions/beta.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tuberflow::apps::rsm
{
double regularized_incomplete_beta(double a, double b, double x)
{
  if (!(a > 0) || !(b > 0) || !(x >= 0 && x <= 1))
    throw std::invalid_argument(
        "regularized_incomplete_beta: need a > 0, b > 0, 0 <= x <= 1 (got a = " +
        std::to_string(a) + ", b = " + std::to_string(b) + ", x = " + std::to_string(x) + ")");
  return boost::math::ibeta(a, b, x);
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
