#pragma once
// Statistics of the validation workflow: moments, the chi^2 tail probability, the two-sample
// Kolmogorov-Smirnov test and the 1-Wasserstein distance. Formulas and references next to each
// function; the implementations are in statistics.cc.
#include <cstddef>
#include <vector>

namespace tuberflow::validate::stats
{
/// Arithmetic mean; NaN for an empty list.
double mean(const std::vector<double>& x);

/// Sample standard deviation s = sqrt(sum (x_i - mean)^2 / (n - 1)); NaN for n < 2.
double sample_std(const std::vector<double>& x);

/// Median (the mean of the two middle values for even n); NaN for an empty list.
double median(std::vector<double> x);

/// Robust scale: the median absolute deviation from the median times 1.4826, which estimates the
/// standard deviation of a normal distribution (1 / Phi^-1(3/4) = 1.4826; Rousseeuw & Croux 1993,
/// J. Am. Stat. Assoc. 88:1273). Its breakdown point is 50 %: a fraction of gross errors below
/// half moves it by a bounded amount. NaN for n < 2.
double mad_sigma(const std::vector<double>& x);

/// Normal-theory standard errors of the two robust statistics of n samples of scale sigma:
///   SE(median)    = sqrt(pi / 2) sigma / sqrt(n)    (asymptotic; Cramer 1946, section 28.5)
///   SE(mad_sigma) = 1.1664 sigma / sqrt(n)          (asymptotic efficiency 36.75 % against s,
///                                                    whose SE is sigma / sqrt(2 n))
double std_error_of_median(double sigma, std::size_t n);
double std_error_of_mad_sigma(double sigma, std::size_t n);

/// Standardised fourth moment (kurtosis, 3 for a normal distribution) pooled over two samples,
///   kappa = (sum_a ((x - mean_a)/s_a)^4 + sum_b ((y - mean_b)/s_b)^4) / (n_a + n_b),
/// which under the hypothesis "same distribution" estimates the common kurtosis better than
/// either sample alone.
double pooled_kurtosis(const std::vector<double>& a, const std::vector<double>& b);

/// Standard error of the sample standard deviation s of n samples from a distribution of
/// kurtosis kappa, by the delta method on Var(s^2):
///   Var(s^2) = s^4 (kappa - (n - 3)/(n - 1)) / n,   SE(s) = sqrt(Var(s^2)) / (2 s)
/// (e.g. Cramer 1946, Mathematical Methods of Statistics, section 27.4). For a normal
/// distribution (kappa = 3) this is s / sqrt(2 (n - 1)). A non-positive Var(s^2) (kappa estimated
/// very low from few samples) falls back to the normal-theory value.
double std_error_of_std(double s, std::size_t n, double kappa);

/// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a), a > 0, x >= 0:
/// Boost.Math's gamma_q (DiDonato & Morris 1986, Temme's uniform asymptotics; relative accuracy
/// near machine precision); NaN outside the domain.
double gamma_q(double a, double x);

/// Tail probability of the chi^2 distribution with dof degrees of freedom,
///   p = P(X >= chi2) = Q(dof/2, chi2/2).
/// dof <= 0 gives NaN.
double chi2_p_value(double chi2, double dof);

/// The chi^2 value whose tail probability is p: chi2_p_value(chi2_critical(p, dof), dof) = p,
/// by bisection (relative accuracy 1e-12). E.g. chi2_critical(0.05, 1) = 3.841.
double chi2_critical(double p, double dof);

/// Power of the chi^2 goodness-of-fit test: the non-centrality lambda at which a chi^2 with dof
/// degrees of freedom and non-centrality lambda (the sum of the squared mean shifts of the
/// normalised residuals) exceeds chi2_critical(alpha, dof) with probability `power`. 0 when the
/// central distribution already does (power <= alpha). Boost.Math's non-central chi^2
/// (find_non_centrality). E.g. dof 1, alpha 0.05, power 0.8: (z_0.975 + z_0.8)^2 =
/// (1.95996 + 0.84162)^2 = 7.849, as the non-central chi^2 with one dof is (Z + sqrt(lambda))^2.
double noncentrality_for_power(double dof, double alpha, double power);

/// Kolmogorov's limiting distribution, Q_KS(lambda) = P(sqrt(n) D > lambda)
///   = 2 sum_{j>=1} (-1)^(j-1) exp(-2 j^2 lambda^2)                          (lambda >= 1.18)
///   = 1 - sqrt(2 pi)/lambda sum_{j>=1} exp(-(2j-1)^2 pi^2 / (8 lambda^2))   (lambda < 1.18)
/// (Numerical Recipes, 3rd ed., section 6.14.12; both series converge fast on their side). Kept
/// here: Boost.Math has the Kolmogorov-Smirnov distribution only from Boost 1.75 (Debian 12 ships
/// 1.74).
double kolmogorov_q(double lambda);

struct KsResult
{
  double d = 0; ///< sup_x |F_a(x) - F_b(x)|
  double p = 1; ///< asymptotic p-value
};

/// Two-sample Kolmogorov-Smirnov test: D = sup_x |F_a(x) - F_b(x)| of the empirical CDFs, and
///   p = Q_KS((sqrt(n_e) + 0.12 + 0.11 / sqrt(n_e)) D),  n_e = n_a n_b / (n_a + n_b),
/// Stephens' (1970) small-sample correction (Numerical Recipes, 3rd ed., section 14.3.3). Ties are
/// handled by stepping both CDFs past equal values together. Empty input gives d = NaN, p = NaN.
KsResult ks_two_sample(std::vector<double> a, std::vector<double> b);

/// 1-Wasserstein (earth mover's) distance of the two empirical distributions,
///   W1 = integral |F_a(x) - F_b(x)| dx,
/// exactly, by sweeping the merged sorted samples (Villani 2009, Optimal Transport, remark 2.19).
/// Same unit as the samples. Empty input gives NaN.
double wasserstein1(std::vector<double> a, std::vector<double> b);
} // namespace tuberflow::validate::stats
