// fem::SparseCholesky (CHOLMOD, simplicial LL'): it solves a symmetric positive definite system
// to round-off, keeps the fixed (Dirichlet) rows out of the factor, refactorises a matrix of the
// same pattern, and refuses an indefinite matrix (the replicated model turns that into its
// "the Newton tangent is indefinite" message).
#include "fem/sparse_cholesky.h"

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace
{
constexpr unsigned int n = 200;

/// A pentadiagonal symmetric matrix: 3 + shift on the diagonal, -1 beside it, 0.25 at distance
/// 2. Positive definite for shift > -1.5 (RefusesAnIndefiniteMatrix: its eigenvalues).
struct Banded
{
  dealii::SparsityPattern pattern;
  dealii::SparseMatrix<double> A;

  explicit Banded(const double shift)
  {
    dealii::DynamicSparsityPattern dsp(n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = i >= 2 ? i - 2 : 0; j < n && j <= i + 2; ++j)
        dsp.add(i, j);
    pattern.copy_from(dsp);
    A.reinit(pattern);
    fill(shift);
  }
  void fill(const double shift)
  {
    for (unsigned int i = 0; i < n; ++i)
    {
      A.set(i, i, 2.0 + 1.0 + shift);
      if (i + 1 < n)
        A.set(i, i + 1, -1.0), A.set(i + 1, i, -1.0);
      if (i + 2 < n)
        A.set(i, i + 2, 0.25), A.set(i + 2, i, 0.25);
    }
  }
};

dealii::Vector<double> random_vector(const unsigned int seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  dealii::Vector<double> b(n);
  for (double& x : b)
    x = uniform(rng);
  return b;
}
} // namespace

TEST(SparseCholesky, SolvesToRoundOffAndRefactorises)
{
  // ||A x - b|| <= 1e-12 ||b|| (condition <= 3: round-off ~1e-15), before and after a
  // refactorisation of new values on the same pattern (same_pattern = true).
  Banded m(0.5);
  tuberflow::fem::SparseCholesky chol;
  for (const double shift : {0.5, 3.0})
  {
    m.fill(shift);
    chol.factorise(m.A, nullptr, chol.factorised());
    ASSERT_TRUE(chol.factorised());
    const dealii::Vector<double> b = random_vector(1);
    dealii::Vector<double> x(n), r(n);
    chol.solve(b, x);
    m.A.vmult(r, x);
    r -= b;
    EXPECT_LT(r.l2_norm(), 1e-12 * b.l2_norm()) << "shift " << shift;
  }
}

TEST(SparseCholesky, FixedRowsAreLeftOutOfTheFactor)
{
  // With rows/columns `fixed` replaced by A_ii I, the factor solves the free-free block: on the
  // free rows A_ff x_f = b_f (1e-12), and x_i = b_i / A_ii on the fixed ones.
  Banded m(0.5);
  std::vector<bool> fixed(n, false);
  fixed[0] = fixed[1] = fixed[n / 2] = fixed[n - 1] = true;
  tuberflow::fem::SparseCholesky chol;
  chol.factorise(m.A, &fixed);
  const dealii::Vector<double> b = random_vector(2);
  dealii::Vector<double> x(n);
  chol.solve(b, x);
  double residual = 0.0;
  for (unsigned int i = 0; i < n; ++i)
  {
    if (fixed[i])
    {
      EXPECT_NEAR(x[i], b[i] / m.A.diag_element(i), 1e-14) << "row " << i;
      continue;
    }
    double r = -b[i];
    for (auto it = m.A.begin(i); it != m.A.end(i); ++it)
      if (!fixed[it->column()])
        r += it->value() * x[it->column()];
    residual += r * r;
  }
  EXPECT_LT(std::sqrt(residual), 1e-12 * b.l2_norm());
}

TEST(SparseCholesky, RefusesAnIndefiniteMatrix)
{
  // The band's symbol is lambda(theta) = d - 2 cos(theta) + 0.5 cos(2 theta) with d = 3 + shift,
  // increasing on [0, pi] from d - 1.5 to d + 2.5: the eigenvalues fill (d - 1.5, d + 2.5) as n
  // grows. shift -2 (d = 1): positive diagonal, so the first pivots pass, but eigenvalues down
  // to about -0.5: indefinite, found at a later pivot. shift -4 (d = -1): the first pivot fails.
  for (const double shift : {-2.0, -4.0})
  {
    Banded m(shift);
    tuberflow::fem::SparseCholesky chol;
    EXPECT_THROW(chol.factorise(m.A), std::runtime_error) << "shift " << shift;
  }
}
