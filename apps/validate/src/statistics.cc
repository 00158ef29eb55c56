#include "validate/statistics.h"
#include "util/angles.h"

#include <boost/math/distributions/non_central_chi_squared.hpp>
#include <boost/math/special_functions/gamma.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tuberflow::validate::stats
{
namespace
{
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
using util::pi;
/// Below this lambda the first Kolmogorov series is used; both are accurate around it.
constexpr double kolmogorov_switch = 1.18;
/// Terms of the Kolmogorov series (each converges to double precision in far fewer).
constexpr int kolmogorov_terms = 100;
/// Stephens' small-sample correction of the KS statistic.
constexpr double stephens_a = 0.12;
constexpr double stephens_b = 0.11;
/// Kurtosis of a normal distribution.
constexpr double normal_kurtosis = 3.0;

} // namespace

double mean(const std::vector<double>& x)
{
  if (x.empty())
    return nan;
  double s = 0;
  for (double v : x)
    s += v;
  return s / static_cast<double>(x.size());
}

double sample_std(const std::vector<double>& x)
{
  if (x.size() < 2)
    return nan;
  const double m = mean(x);
  double s = 0;
  for (double v : x)
    s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

double median(std::vector<double> x)
{
  if (x.empty())
    return nan;
  const std::size_t h = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(h), x.end());
  const double upper = x[h];
  if (x.size() % 2 == 1)
    return upper;
  const double lower = *std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(h));
  return 0.5 * (lower + upper);
}

double mad_sigma(const std::vector<double>& x)
{
  // 1 / Phi^-1(3/4): MAD -> sigma of a normal distribution
  constexpr double normal_consistency = 1.482602218505602;
  if (x.size() < 2)
    return nan;
  const double m = median(x);
  std::vector<double> dev(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    dev[i] = std::abs(x[i] - m);
  return normal_consistency * median(std::move(dev));
}

double std_error_of_median(double sigma, std::size_t n)
{
  constexpr double pi = 3.14159265358979323846;
  return std::sqrt(pi / 2) * sigma / std::sqrt(static_cast<double>(n));
}

double std_error_of_mad_sigma(double sigma, std::size_t n)
{
  // asymptotic variance of the normalised MAD under normality: 1.3605 sigma^2 / n (Rousseeuw &
  // Croux 1993, efficiency 36.75 %); sqrt(1.3605) = 1.1664
  constexpr double mad_se_factor = 1.1664;
  return mad_se_factor * sigma / std::sqrt(static_cast<double>(n));
}

double pooled_kurtosis(const std::vector<double>& a, const std::vector<double>& b)
{
  double sum = 0;
  std::size_t n = 0;
  for (const auto* x : {&a, &b})
  {
    const double m = mean(*x), s = sample_std(*x);
    if (!(s > 0))
      continue;
    for (double v : *x)
      sum += std::pow((v - m) / s, 4);
    n += x->size();
  }
  return n ? sum / static_cast<double>(n) : normal_kurtosis;
}

double std_error_of_std(double s, std::size_t n, double kappa)
{
  if (n < 2 || !(s >= 0))
    return nan;
  const double dn = static_cast<double>(n);
  const double normal = s / std::sqrt(2 * (dn - 1));
  const double var_s2_over_s4 = (kappa - (dn - 3) / (dn - 1)) / dn;
  if (!(var_s2_over_s4 > 0) || !std::isfinite(var_s2_over_s4))
    return normal;
  return s * std::sqrt(var_s2_over_s4) / 2;
}

double gamma_q(double a, double x)
{
  if (!(a > 0) || !(x >= 0))
    return nan;
  if (x == 0)
    return 1;
  if (std::isinf(x))
    return 0;
  return boost::math::gamma_q(a, x);
}

double chi2_p_value(double chi2, double dof)
{
  if (!(dof > 0))
    return nan;
  return gamma_q(dof / 2, std::max(chi2, 0.0) / 2);
}

double noncentrality_for_power(double dof, double alpha, double power)
{
  if (!(dof > 0) || !(alpha > 0 && alpha < 1) || !(power > 0 && power < 1))
    return nan;
  if (power <= alpha)
    return 0;
  // lambda with P(X(dof, lambda) <= x_crit) = 1 - power
  return boost::math::non_central_chi_squared_distribution<double>::find_non_centrality(
      dof, chi2_critical(alpha, dof), 1 - power);
}

double chi2_critical(double p, double dof)
{
  if (!(p > 0 && p < 1) || !(dof > 0))
    return nan;
  // the tail probability falls monotonically in chi2: bracket, then bisect
  double lo = 0, hi = dof + 10 * std::sqrt(2 * dof) + 10;
  while (chi2_p_value(hi, dof) > p)
    hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i)
  {
    const double mid = (lo + hi) / 2;
    (chi2_p_value(mid, dof) > p ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

double kolmogorov_q(double lambda)
{
  if (!(lambda > 0))
    return 1;
  if (lambda < kolmogorov_switch)
  {
    const double y = -pi * pi / (8 * lambda * lambda);
    double sum = 0;
    for (int j = 1; j <= kolmogorov_terms; ++j)
    {
      const double t = std::exp((2 * j - 1) * (2 * j - 1) * y);
      sum += t;
      if (t < 1e-17 * sum)
        break;
    }
    return std::clamp(1 - std::sqrt(2 * pi) / lambda * sum, 0.0, 1.0);
  }
  double sum = 0, sign = 1;
  for (int j = 1; j <= kolmogorov_terms; ++j)
  {
    const double t = std::exp(-2.0 * j * j * lambda * lambda);
    sum += sign * t;
    sign = -sign;
    if (t < 1e-17)
      break;
  }
  return std::clamp(2 * sum, 0.0, 1.0);
}

KsResult ks_two_sample(std::vector<double> a, std::vector<double> b)
{
  if (a.empty() || b.empty())
    return {nan, nan};
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  std::size_t i = 0, j = 0;
  double d = 0;
  while (i < a.size() && j < b.size())
  {
    const double x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] == x)
      ++i;
    while (j < b.size() && b[j] == x)
      ++j;
    d = std::max(d, std::abs(static_cast<double>(i) / na - static_cast<double>(j) / nb));
  }
  // the remaining steps of one CDF only move it towards 1, where the other already is
  const double ne = na * nb / (na + nb), sq = std::sqrt(ne);
  return {d, kolmogorov_q((sq + stephens_a + stephens_b / sq) * d)};
}

double wasserstein1(std::vector<double> a, std::vector<double> b)
{
  if (a.empty() || b.empty())
    return nan;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  std::size_t i = 0, j = 0;
  double w = 0, x_prev = std::min(a[0], b[0]);
  // between consecutive breakpoints both CDFs are constant: add |F_a - F_b| * width
  while (i < a.size() || j < b.size())
  {
    const double x = j >= b.size() || (i < a.size() && a[i] <= b[j]) ? a[i] : b[j];
    w += std::abs(static_cast<double>(i) / na - static_cast<double>(j) / nb) * (x - x_prev);
    while (i < a.size() && a[i] == x)
      ++i;
    while (j < b.size() && b[j] == x)
      ++j;
    x_prev = x;
  }
  return w;
}
} // namespace tuberflow::validate::stats
