// Least-squares fit of the full quadratic and its ANOVA: against an independent normal-equations
// solve, an exact fit, leave-one-out refits (PRESS), reduced-model refits (partial sums of
// squares) and the ANOVA identities.
#include "rsm/anova.h"
#include "rsm/box_behnken.h"
#include "rsm/f_distribution.h"
#include "rsm/quadratic_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace tuberflow::apps::rsm;

namespace
{
const std::vector<std::string> abc = {"A", "B", "C"};

/// Solves (X'X) b = X'y by Gauss-Jordan elimination with partial pivoting on plain vectors:
/// deliberately nothing in common with the QR path under test.
std::vector<double> normal_equations(const Eigen::MatrixXd& x, const Eigen::VectorXd& y)
{
  const int n = static_cast<int>(x.rows()), p = static_cast<int>(x.cols());
  std::vector<std::vector<double>> a(p, std::vector<double>(p + 1, 0.0));
  for (int i = 0; i < p; ++i)
  {
    for (int j = 0; j < p; ++j)
      for (int r = 0; r < n; ++r)
        a[i][j] += x(r, i) * x(r, j);
    for (int r = 0; r < n; ++r)
      a[i][p] += x(r, i) * y(r);
  }
  for (int c = 0; c < p; ++c)
  {
    int piv = c;
    for (int r = c + 1; r < p; ++r)
      if (std::abs(a[r][c]) > std::abs(a[piv][c]))
        piv = r;
    std::swap(a[c], a[piv]);
    for (int r = 0; r < p; ++r)
      if (r != c)
      {
        const double f = a[r][c] / a[c][c];
        for (int j = c; j <= p; ++j)
          a[r][j] -= f * a[c][j];
      }
  }
  std::vector<double> b(p);
  for (int i = 0; i < p; ++i)
    b[i] = a[i][p] / a[i][i];
  return b;
}

/// y = 3 - 1.5 A + 0.25 B + 2 C + 0.7 AB - 1.1 AC + 0.4 BC - 2.5 A^2 + 0.3 B^2 - 0.9 C^2
const double known[10] = {3, -1.5, 0.25, 2, 0.7, -1.1, 0.4, -2.5, 0.3, -0.9};
double known_quadratic(const Eigen::VectorXd& z)
{
  const double a = z(0), b = z(1), c = z(2);
  return known[0] + known[1] * a + known[2] * b + known[3] * c + known[4] * a * b +
         known[5] * a * c + known[6] * b * c + known[7] * a * a + known[8] * b * b +
         known[9] * c * c;
}

/// A Box-Behnken design with noisy responses from known_quadratic (fixed seed).
Eigen::VectorXd noisy_responses(const Eigen::MatrixXd& z, double sigma, unsigned seed)
{
  std::mt19937 rng(seed);
  // sigma = 0: the exact responses (std::normal_distribution requires a positive deviation)
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  Eigen::VectorXd y(z.rows());
  for (Eigen::Index r = 0; r < z.rows(); ++r)
    y(r) = known_quadratic(z.row(r).transpose()) + (sigma > 0 ? noise(rng) : 0.0);
  return y;
}
} // namespace

TEST(QuadraticTerms, OrderAndNames)
{
  const auto t = quadratic_terms(3);
  ASSERT_EQ(t.size(), 10u);
  const char* names[] = {"intercept", "A", "B", "C", "A*B", "A*C", "B*C", "A^2", "B^2", "C^2"};
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(term_name(t[i], abc), names[i]);
  EXPECT_EQ(quadratic_terms(4).size(), 15u);
  EXPECT_EQ(quadratic_terms(1).size(), 3u);
}

TEST(QuadraticFit, CoefficientsMatchNormalEquations)
{
  for (unsigned seed : {1u, 2u, 3u})
  {
    const Eigen::MatrixXd z = box_behnken_coded(3, 5);
    const Eigen::VectorXd y = noisy_responses(z, 0.3, seed);
    const QuadraticFit f = fit_quadratic(z, y, abc);
    const std::vector<double> b = normal_equations(model_matrix(quadratic_terms(3), z), y);
    for (int i = 0; i < 10; ++i)
      EXPECT_NEAR(f.model.coefficients()(i), b[i], 1e-12 * (1 + std::abs(b[i]))) << "term " << i;
  }
  // an irregular design (random points in the cube, 30 runs)
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd z(30, 3);
  for (int r = 0; r < 30; ++r)
    for (int c = 0; c < 3; ++c)
      z(r, c) = u(rng);
  const Eigen::VectorXd y = noisy_responses(z, 0.5, 11);
  const QuadraticFit f = fit_quadratic(z, y, abc);
  const std::vector<double> b = normal_equations(model_matrix(quadratic_terms(3), z), y);
  for (int i = 0; i < 10; ++i)
    EXPECT_NEAR(f.model.coefficients()(i), b[i], 1e-10 * (1 + std::abs(b[i]))) << "term " << i;
}

TEST(QuadraticFit, ExactFitRecoversKnownQuadratic)
{
  const Eigen::MatrixXd z = box_behnken_coded(3, 3);
  const Eigen::VectorXd y = noisy_responses(z, 0.0, 1);
  const QuadraticFit f = fit_quadratic(z, y, abc);
  for (int i = 0; i < 10; ++i)
    EXPECT_NEAR(f.model.coefficients()(i), known[i], 1e-10) << f.term_names[i];
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  EXPECT_NEAR(f.adjusted_r_squared, 1.0, 1e-12);
  EXPECT_NEAR(f.predicted_r_squared, 1.0, 1e-12);
  EXPECT_LT(f.ls.residuals.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(f.row("model").p_value, 1e-12);
  // and the model reproduces the polynomial everywhere, not only at the runs
  Eigen::VectorXd p(3);
  p << 0.31, -0.77, 0.52;
  EXPECT_NEAR(f.model(p), known_quadratic(p), 1e-12);
}

TEST(QuadraticFit, AnovaIdentitiesAndPartialSumsOfSquares)
{
  const Eigen::MatrixXd z = box_behnken_coded(3, 5);
  const Eigen::VectorXd y = noisy_responses(z, 0.4, 5);
  const QuadraticFit f = fit_quadratic(z, y, abc);
  const double sst = (y.array() - y.mean()).square().sum();
  EXPECT_NEAR(f.row("model").sum_of_squares + f.row("residual").sum_of_squares, sst, 1e-10 * sst);
  EXPECT_NEAR(f.row("total").sum_of_squares, sst, 1e-12 * sst);
  EXPECT_EQ(f.row("model").df, 9);
  EXPECT_EQ(f.row("residual").df, 7);
  EXPECT_EQ(f.row("total").df, 16);
  // lack of fit + pure error = residual; pure error from the 5 centre runs (4 df)
  EXPECT_EQ(f.row("pure_error").df, 4);
  EXPECT_EQ(f.row("lack_of_fit").df, 3);
  double centre_mean = y.tail(5).mean(), ss_pe = (y.tail(5).array() - centre_mean).square().sum();
  EXPECT_NEAR(f.row("pure_error").sum_of_squares, ss_pe, 1e-12);
  EXPECT_NEAR(f.row("lack_of_fit").sum_of_squares + ss_pe, f.row("residual").sum_of_squares, 1e-12);
  const auto& lof = f.row("lack_of_fit");
  EXPECT_NEAR(lof.F, (lof.sum_of_squares / 3) / (ss_pe / 4), 1e-10);
  EXPECT_NEAR(lof.p_value, f_survival(lof.F, 3, 4), 1e-15);

  // each term's partial SS = SSE(model without the term) - SSE(full), by refitting
  const auto terms = quadratic_terms(3);
  const Eigen::MatrixXd x = model_matrix(terms, z);
  const double sse = f.ls.sse, ms_res = sse / 7;
  for (int t = 1; t < 10; ++t)
  {
    Eigen::MatrixXd xr(x.rows(), 9);
    for (int c = 0, cc = 0; c < 10; ++c)
      if (c != t)
        xr.col(cc++) = x.col(c);
    const double sse_reduced = least_squares(xr, y).sse;
    const auto& row = f.row(f.term_names[t]);
    EXPECT_NEAR(row.sum_of_squares, sse_reduced - sse, 1e-9) << f.term_names[t];
    EXPECT_EQ(row.df, 1);
    EXPECT_NEAR(row.F, row.sum_of_squares / ms_res, 1e-9 * row.F);
    EXPECT_NEAR(row.p_value, f_survival(row.F, 1, 7), 1e-14);
  }
  // in a Box-Behnken design the linear and interaction columns are orthogonal to all others:
  // SS_A = 8 b_A^2, SS_AB = 4 b_AB^2
  EXPECT_NEAR(f.row("A").sum_of_squares, 8 * std::pow(f.model.linear(0), 2), 1e-10);
  EXPECT_NEAR(f.row("B*C").sum_of_squares, 4 * std::pow(f.model.interaction(1, 2), 2), 1e-10);

  const auto& model = f.row("model");
  EXPECT_NEAR(model.F, (model.sum_of_squares / 9) / ms_res, 1e-9 * model.F);
  EXPECT_NEAR(model.p_value, f_survival(model.F, 9, 7), 1e-15);
  EXPECT_NEAR(f.r_squared, 1 - sse / sst, 1e-14);
  EXPECT_NEAR(f.adjusted_r_squared, 1 - (sse / 7) / (sst / 16), 1e-14);
  // standard errors: sqrt(MS_res / 8) for a linear coefficient of this design
  EXPECT_NEAR(f.standard_errors(1), std::sqrt(ms_res / 8), 1e-12);
}

TEST(QuadraticFit, PressEqualsLeaveOneOutRefits)
{
  const Eigen::MatrixXd z = box_behnken_coded(3, 5);
  const Eigen::VectorXd y = noisy_responses(z, 0.4, 9);
  const QuadraticFit f = fit_quadratic(z, y, abc);
  const auto terms = quadratic_terms(3);
  double press = 0;
  for (Eigen::Index i = 0; i < z.rows(); ++i)
  {
    Eigen::MatrixXd zi(z.rows() - 1, 3);
    Eigen::VectorXd yi(z.rows() - 1);
    for (Eigen::Index r = 0, rr = 0; r < z.rows(); ++r)
      if (r != i)
        zi.row(rr) = z.row(r), yi(rr++) = y(r);
    const Eigen::VectorXd b = least_squares(model_matrix(terms, zi), yi).coefficients;
    const double prediction = QuadraticModel(3, b)(z.row(i).transpose());
    press += std::pow(y(i) - prediction, 2);
  }
  EXPECT_NEAR(f.press, press, 1e-9 * press);
  const double sst = (y.array() - y.mean()).square().sum();
  EXPECT_NEAR(f.predicted_r_squared, 1 - press / sst, 1e-10);
  // leverages: trace of the hat matrix = number of terms
  EXPECT_NEAR(f.ls.leverage.sum(), 10.0, 1e-12);
}

TEST(QuadraticModel, RealUnitsGiveTheSamePredictions)
{
  const std::vector<FactorCoding> fs = {{"t", 30, 60}, {"b", 0.4, 0.8}, {"c", 0.151, 0.453}};
  Eigen::VectorXd coef(10);
  for (int i = 0; i < 10; ++i)
    coef(i) = known[i];
  const QuadraticModel coded(3, coef);
  const QuadraticModel real = coded.in_real_units(fs);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int n = 0; n < 20; ++n)
  {
    Eigen::VectorXd z(3), x(3);
    for (int i = 0; i < 3; ++i)
      z(i) = u(rng), x(i) = fs[i].decode(z(i));
    EXPECT_NEAR(real(x), coded(z), 1e-9);
  }
  EXPECT_NEAR(real.square(0), known[7] / (15.0 * 15.0), 1e-15);
  EXPECT_NEAR(real.interaction(2, 1), known[6] / (0.2 * 0.151), 1e-12);
}

TEST(QuadraticFit, RejectsTooFewRunsAndConfoundedDesigns)
{
  const Eigen::MatrixXd z = box_behnken_coded(3, 1); // 13 runs
  EXPECT_THROW(fit_quadratic(z.topRows(10), Eigen::VectorXd::Ones(10), abc), std::invalid_argument);
  // corners + centre of a 2^3 factorial: the squares are confounded with the intercept
  Eigen::MatrixXd f(12, 3);
  for (int r = 0; r < 8; ++r)
    for (int c = 0; c < 3; ++c)
      f(r, c) = (r >> c) & 1 ? 1.0 : -1.0;
  f.bottomRows(4).setZero();
  Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(12, 0, 1);
  EXPECT_THROW(fit_quadratic(f, y, abc), std::invalid_argument);
}

TEST(PureError, GroupsReplicatedSettings)
{
  Eigen::MatrixXd z(6, 2);
  z << 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, -1, 1;
  Eigen::VectorXd y(6);
  y << 1, 5, 2, 7, 3, 0;
  const PureError pe = pure_error(z, y);
  EXPECT_EQ(pe.distinct_settings, 3);
  EXPECT_EQ(pe.df, 3);
  EXPECT_NEAR(pe.sum_of_squares, 2.0 + 2.0, 1e-14); // (1,2,3): 2; (5,7): 2
}
