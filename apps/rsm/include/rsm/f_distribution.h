#pragma once
// The regularised incomplete beta function and the F distribution built on it (for the p values of
// the ANOVA tables). I_x(a, b) is Boost.Math's ibeta (DiDonato & Morris, ACM TOMS 18 (1992) 360,
// relative accuracy near machine precision); these wrappers add the domain checks and the F
// distribution's tails.

namespace tuberflow::apps::rsm
{
/// I_x(a, b) = B(x; a, b) / B(a, b) for a, b > 0 and 0 <= x <= 1 (relative accuracy ~1e-14).
/// Throws std::invalid_argument outside that domain.
double regularized_incomplete_beta(double a, double b, double x);

/// P(X <= f) for X ~ F(d1, d2), d1, d2 > 0; f <= 0 gives 0.
double f_cdf(double f, double d1, double d2);

/// Upper tail P(X > f) for X ~ F(d1, d2): the p value of an F test. Computed directly (not as
/// 1 - cdf) so that small p values keep their relative accuracy. f = +inf gives 0.
double f_survival(double f, double d1, double d2);
} // namespace tuberflow::apps::rsm
