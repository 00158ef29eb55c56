// The regularised incomplete beta function and the F distribution against closed forms and
// tabulated values (critical values of F tables; reference digits from scipy.special.betainc
// and scipy.stats.f.sf, which use the Cephes routines).
#include "rsm/f_distribution.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace tuberflow::apps::rsm;

TEST(IncompleteBeta, ClosedForms)
{
  const double pi = std::acos(-1.0);
  for (double x : {0.0, 1e-6, 0.1, 0.3, 0.5, 0.77, 0.999, 1.0})
  {
    EXPECT_NEAR(regularized_incomplete_beta(1, 1, x), x, 1e-14); // uniform
    EXPECT_NEAR(regularized_incomplete_beta(1, 4.5, x), 1 - std::pow(1 - x, 4.5),
                1e-13);                                                             // I_x(1,b)
    EXPECT_NEAR(regularized_incomplete_beta(3.25, 1, x), std::pow(x, 3.25), 1e-13); // I_x(a,1)
    EXPECT_NEAR(regularized_incomplete_beta(0.5, 0.5, x), 2 / pi * std::asin(std::sqrt(x)),
                1e-13); // arcsine
  }
  // integer a, b: binomial tail, I_0.4(2, 3) = sum_{j=2}^{4} C(4,j) 0.4^j 0.6^(4-j) = 0.5248
  EXPECT_NEAR(regularized_incomplete_beta(2, 3, 0.4), 0.5248, 1e-14);
  // symmetry I_x(a, b) = 1 - I_{1-x}(b, a) and I_0.5(a, a) = 1/2
  EXPECT_NEAR(regularized_incomplete_beta(7.5, 2.5, 0.8) +
                  regularized_incomplete_beta(2.5, 7.5, 0.2),
              1.0, 1e-14);
  EXPECT_NEAR(regularized_incomplete_beta(40, 40, 0.5), 0.5, 1e-13);
}

TEST(IncompleteBeta, ReferenceValues)
{
  struct Case
  {
    double a, b, x, value;
  };
  const Case cases[] = {{10, 20, 0.3, 0.3640040810719437},  {0.1, 5, 0.01, 0.769088920784346},
                        {50, 40, 0.6, 0.8011534179744884},  {3.5, 1.5, 0.99, 0.9946485626338517},
                        {1e-3, 1, 0.5, 0.9993070929904525}, {200, 300, 0.4, 0.502428616319897}};
  for (const auto& c : cases)
    EXPECT_NEAR(regularized_incomplete_beta(c.a, c.b, c.x), c.value, 1e-12 * std::max(1.0, c.value))
        << "a = " << c.a << ", b = " << c.b << ", x = " << c.x;
}

TEST(IncompleteBeta, RejectsOutsideDomain)
{
  EXPECT_THROW(regularized_incomplete_beta(0, 1, 0.5), std::invalid_argument);
  EXPECT_THROW(regularized_incomplete_beta(1, -1, 0.5), std::invalid_argument);
  EXPECT_THROW(regularized_incomplete_beta(1, 1, 1.5), std::invalid_argument);
}

TEST(FDistribution, CriticalValuesFromTables)
{
  // 5 % points of F tables: F_0.05(1, 10) = 4.96, F_0.05(2, 5) = 5.79, F_0.05(9, 7) = 3.68;
  // 1 % point F_0.01(3, 7) = 8.45.
  EXPECT_NEAR(f_survival(4.96, 1, 10), 0.05, 2e-4);
  EXPECT_NEAR(f_survival(4.9646027437307128, 1, 10), 0.05, 1e-12); // the exact critical value
  EXPECT_NEAR(f_survival(5.7861, 2, 5), 0.05, 1e-5);
  EXPECT_NEAR(f_survival(3.6767, 9, 7), 0.05, 1e-5);
  EXPECT_NEAR(f_survival(8.4513, 3, 7), 0.01, 1e-6);
}

TEST(FDistribution, ReferenceValues)
{
  struct Case
  {
    double f, d1, d2, p;
  };
  const Case cases[] = {{4.96, 1, 10, 0.050087650566468196},  {0.5, 4, 12, 0.7364861336930797},
                        {25.0, 9, 7, 0.00016358291124615924}, {2.0, 20, 40, 0.03071417286992074},
                        {0.01, 6, 4, 0.9999872328148145},     {10.0, 30, 1, 0.24598055188295892},
                        {1e4, 9, 7, 1.544991947352694e-13}};
  for (const auto& c : cases)
  {
    EXPECT_NEAR(f_survival(c.f, c.d1, c.d2), c.p, 1e-11 * c.p)
        << "F(" << c.d1 << ", " << c.d2 << ") = " << c.f;
    EXPECT_NEAR(f_cdf(c.f, c.d1, c.d2), 1 - c.p, 1e-12);
  }
}

TEST(FDistribution, ClosedForms)
{
  // F(1, 2) = T^2 with 2 degrees of freedom: P(|T| > t) = 1 - t / sqrt(t^2 + 2)
  for (double t : {0.3, 1.0, 4.0, 10.0})
    EXPECT_NEAR(f_survival(t * t, 1, 2), 1 - t / std::sqrt(t * t + 2), 1e-14);
  // F(2, 2): P(X > f) = 1 / (1 + f); F(d, d) has median 1
  for (double f : {0.1, 1.0, 3.0, 50.0})
    EXPECT_NEAR(f_survival(f, 2, 2), 1 / (1 + f), 1e-14);
  EXPECT_NEAR(f_survival(1.0, 3, 3), 0.5, 1e-14);
  EXPECT_EQ(f_survival(0.0, 3, 5), 1.0);
  EXPECT_EQ(f_survival(INFINITY, 3, 5), 0.0);
  EXPECT_TRUE(std::isnan(f_survival(NAN, 3, 5)));
}
