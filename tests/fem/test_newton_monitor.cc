// The contraction monitor of modified Newton (fem/newton_solver.h, correction_norm()), on the
// linear iteration it rests on: A x = b solved with a kept symmetric positive definite tangent
// J != A, du_k = -J^-1 R_k, R_k = A x_k - b. The iteration matrix G = I - J^-1 A has real
// eigenvalues (J^-1 A is similar to J^-1/2 A J^-1/2), and rho(G) is computed here independently
// by Eigen's generalized symmetric eigensolver (A v = mu J v, rho = max |1 - mu|).
#include "fem/newton_solver.h"

#include <deal.II/lac/vector.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace
{
using Eigen::MatrixXd;
using Eigen::VectorXd;

dealii::Vector<double> to_dealii(const VectorXd& v)
{
  dealii::Vector<double> w(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i)
    w[i] = v[i];
  return w;
}

/// A random symmetric positive definite matrix with eigenvalues spread log-uniformly over
/// [1, condition] (a stiffness matrix's spread of scales).
MatrixXd random_spd(const int n, const double condition, std::mt19937& rng)
{
  std::normal_distribution<double> normal;
  MatrixXd Q = MatrixXd::NullaryExpr(n, n, [&]() { return normal(rng); });
  Q = Eigen::HouseholderQR<MatrixXd>(Q).householderQ();
  VectorXd lambda(n);
  for (int i = 0; i < n; ++i)
    lambda[i] = std::pow(condition, double(i) / (n - 1));
  return Q * lambda.asDiagonal() * Q.transpose();
}

struct Problem
{
  MatrixXd A, J; // the true and the kept tangent
  VectorXd b;
  double rho = 0; // spectral radius of G = I - J^-1 A
};

/// J = A + a symmetric perturbation of relative size `size` in the eigenbasis of a second
/// random matrix, so that J^-1 A has eigenvalues on both sides of 1.
Problem random_problem(const int n, const double size, std::mt19937& rng)
{
  Problem p;
  p.A = random_spd(n, 1e4, rng);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(p.A);
  std::uniform_real_distribution<double> uniform(-size, size);
  VectorXd factor(n);
  for (int i = 0; i < n; ++i)
    factor[i] = 1.0 + uniform(rng);
  // J = A^1/2 (S diag(factor) S^T) A^1/2 with a random rotation S: J^-1 A has the eigenvalues
  // 1 / factor, and its eigenvectors are not those of A (the residual mixes them).
  const MatrixXd sqrt_A = eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().asDiagonal() *
                          eig.eigenvectors().transpose();
  std::normal_distribution<double> normal;
  MatrixXd S = MatrixXd::NullaryExpr(n, n, [&]() { return normal(rng); });
  S = Eigen::HouseholderQR<MatrixXd>(S).householderQ();
  p.J = sqrt_A * S * factor.asDiagonal() * S.transpose() * sqrt_A;
  p.J = 0.5 * (p.J + p.J.transpose());
  p.b = VectorXd::NullaryExpr(n, [&]() { return normal(rng); });
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> g(p.A, p.J);
  p.rho = (VectorXd::Ones(n) - g.eigenvalues()).cwiseAbs().maxCoeff();
  return p;
}

struct Ratios
{
  std::vector<double> monitor, residual; // ||du_k+1||_J / ||du_k||_J and ||R_k+1|| / ||R_k||
};

Ratios iterate(const Problem& p, const int iterations)
{
  // The residual is updated, R_k+1 = R_k + A du_k (x_0 = 0: R_0 = -b), not recomputed as
  // A x_k - b: the same in exact arithmetic, but A x_k - b cancels, losing ~eps cond(A) ||b|| /
  // ||R_k||, 1e-6 relative after 30 iterations at cond 1e4 (a -march=native build's monitor
  // exceeded rho(G) by 2e-6 that way). The update keeps R_k to ~eps cond(J) relative.
  const Eigen::LLT<MatrixXd> J(p.J);
  VectorXd R = -p.b;
  Ratios r;
  double last_norm = 0, last_residual = 0;
  for (int k = 0; k < iterations; ++k)
  {
    const VectorXd du = J.solve(-R);
    const double norm = tuberflow::fem::correction_norm(to_dealii(du), to_dealii(R));
    if (k > 0)
    {
      r.monitor.push_back(norm / last_norm);
      r.residual.push_back(R.norm() / last_residual);
    }
    last_norm = norm;
    last_residual = R.norm();
    R += p.A * du;
  }
  return r;
}
} // namespace

TEST(NewtonMonitor, CorrectionNormIsTheKeptTangentsEnergyNorm)
{
  // sqrt(du^T J du) for du = -J^-1 R, against the quadratic form itself (1e-12 relative).
  std::mt19937 rng(3);
  const Problem p = random_problem(30, 0.3, rng);
  const VectorXd R = p.A * VectorXd::Ones(30) - p.b;
  const VectorXd du = Eigen::LLT<MatrixXd>(p.J).solve(-R);
  const double expected = std::sqrt(du.dot(p.J * du));
  EXPECT_NEAR(tuberflow::fem::correction_norm(to_dealii(du), to_dealii(R)), expected,
              1e-12 * expected);
}

TEST(NewtonMonitor, RatioNeverExceedsTheContractionRateAndTendsToIt)
{
  // 20 random problems, n = 40, A's condition number 1e4, J^-1 A eigenvalues 1 / (1 +- 0.4)
  // (rho(G) 0.54-0.67), 30 iterations (the norms fall by ~1e-6; the residual updated, see
  // iterate()):
  //  - the monitor's ratio never exceeds rho(G) (1e-9 relative, far above the generalized
  //    eigenvalues' ~eps cond(J) and the updated residual's round-off; measured: at most
  //    rho(G) (1 - 1e-11)), so a ratio above theta_max proves that the kept tangent contracts
  //    more slowly than theta_max;
  //  - after 30 iterations (a power method) it is within 5 % of rho(G) (measured: at most
  //    3.9 %): it measures the rate, it does not only bound it;
  //  - the Euclidean residual ratio exceeds rho(G) in some iteration of most problems (the old
  //    monitor's false alarms), at least once over all 20.
  std::mt19937 rng(2026);
  int residual_exceeds = 0;
  double largest_excess = -1.0; // max of monitor / rho - 1
  for (int trial = 0; trial < 20; ++trial)
  {
    const Problem p = random_problem(40, 0.4, rng);
    ASSERT_LT(p.rho, 1.0);
    const Ratios r = iterate(p, 30);
    for (std::size_t k = 0; k < r.monitor.size(); ++k)
    {
      EXPECT_LE(r.monitor[k], p.rho * (1.0 + 1e-9)) << "trial " << trial << " k " << k + 1;
      largest_excess = std::max(largest_excess, r.monitor[k] / p.rho - 1.0);
    }
    EXPECT_NEAR(r.monitor.back(), p.rho, 0.05 * p.rho) << "trial " << trial;
    if (*std::max_element(r.residual.begin(), r.residual.end()) > p.rho)
      ++residual_exceeds;
  }
  std::cout << "the residual ratio exceeded rho(G) in " << residual_exceeds
            << " of 20 problems; the monitor's largest ratio / rho(G) - 1: " << largest_excess
            << std::endl;
  EXPECT_GE(residual_exceeds, 1);
}
