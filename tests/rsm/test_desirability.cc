// Derringer-Suich desirability and its maximisation over the coded cube.
#include "rsm/desirability.h"
#include "rsm/nelder_mead.h"
#include "rsm/quadratic_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace tuberflow::apps::rsm;

namespace
{
DesirabilityGoal maximise(double lower, double upper, double shape = 1, double importance = 3)
{
  DesirabilityGoal g;
  g.response = "y";
  g.lower = lower;
  g.upper = upper;
  g.shape = shape;
  g.importance = importance;
  return g;
}
} // namespace

TEST(Desirability, IndividualRamp)
{
  const DesirabilityGoal g = maximise(80, 100);
  EXPECT_EQ(individual_desirability(70, g), 0.0);
  EXPECT_EQ(individual_desirability(80, g), 0.0);
  EXPECT_NEAR(individual_desirability(95, g), 0.75, 1e-15);
  EXPECT_EQ(individual_desirability(100, g), 1.0);
  EXPECT_EQ(individual_desirability(120, g), 1.0);
  EXPECT_NEAR(individual_desirability(95, maximise(80, 100, 2)), 0.5625, 1e-15);
  DesirabilityGoal m = g;
  m.kind = DesirabilityGoal::Kind::minimise;
  EXPECT_NEAR(individual_desirability(85, m), 0.75, 1e-15);
  EXPECT_EQ(individual_desirability(79, m), 1.0);
}

TEST(Desirability, OverallIsImportanceWeightedGeometricMean)
{
  const std::vector<DesirabilityGoal> goals = {maximise(0, 1, 1, 5), maximise(0, 1, 1, 3),
                                               maximise(0, 1, 1, 3)};
  const std::vector<double> d = {0.9, 0.5, 0.8};
  EXPECT_NEAR(overall_desirability(d, goals),
              std::pow(std::pow(0.9, 5) * std::pow(0.5, 3) * std::pow(0.8, 3), 1.0 / 11), 1e-14);
  // equal importances: plain geometric mean
  const std::vector<DesirabilityGoal> equal = {maximise(0, 1), maximise(0, 1)};
  EXPECT_NEAR(overall_desirability({0.25, 1.0}, equal), 0.5, 1e-15);
  EXPECT_EQ(overall_desirability({0.0, 1.0}, equal), 0.0);
}

TEST(Desirability, OptimumOfConcaveQuadraticIsItsMaximiser)
{
  // y = 10 - (z1 - 0.3)^2 - 2 (z2 + 0.2)^2 - (z3 - 0.45)^2 + 0.5 (z1 - 0.3)(z3 - 0.45):
  // concave (Hessian eigenvalues < 0), maximiser (0.3, -0.2, 0.45) inside the cube, y_max = 10.
  // With U above y_max, D = ((y - L) / (U - L))^s is increasing in y: its maximiser is y's.
  const ResponseModel y = [](const Eigen::VectorXd& z)
  {
    const double a = z(0) - 0.3, b = z(1) + 0.2, c = z(2) - 0.45;
    return 10 - a * a - 2 * b * b - c * c + 0.5 * a * c;
  };
  for (double shape : {1.0, 0.5, 3.0})
  {
    const DesirabilityOptimum o = maximise_desirability({y}, {maximise(0, 11, shape)}, 3);
    EXPECT_NEAR(o.point(0), 0.3, 1e-6) << "shape " << shape;
    EXPECT_NEAR(o.point(1), -0.2, 1e-6);
    EXPECT_NEAR(o.point(2), 0.45, 1e-6);
    EXPECT_NEAR(o.predicted[0], 10.0, 1e-10);
    EXPECT_NEAR(o.desirability, std::pow(10.0 / 11.0, shape), 1e-10);
  }
}

TEST(Desirability, OptimumOfFittedStyleQuadraticModel)
{
  // The same kind of concave quadratic given as a QuadraticModel (as the command does):
  // y = 5 + 0.8 A - 0.4 B - 1.0 A^2 - 0.5 B^2  ->  maximiser A = 0.4, B = -0.4.
  Eigen::VectorXd b(6);
  b << 5, 0.8, -0.4, 0.0, -1.0, -0.5;
  const QuadraticModel m(2, b);
  const DesirabilityOptimum o =
      maximise_desirability({[m](const Eigen::VectorXd& z) { return m(z); }}, {maximise(0, 6)}, 2);
  EXPECT_NEAR(o.point(0), 0.4, 1e-6);
  EXPECT_NEAR(o.point(1), -0.4, 1e-6);
}

TEST(Desirability, MaximiserOutsideTheCubeEndsOnItsBoundary)
{
  // y = -(z1 - 2)^2 - (z2 - 0.5)^2: the constrained maximiser is (1, 0.5).
  const ResponseModel y = [](const Eigen::VectorXd& z)
  { return -std::pow(z(0) - 2, 2) - std::pow(z(1) - 0.5, 2); };
  const DesirabilityOptimum o = maximise_desirability({y}, {maximise(-20, 1)}, 2);
  EXPECT_EQ(o.point(0), 1.0);
  EXPECT_NEAR(o.point(1), 0.5, 1e-6);
}

TEST(Desirability, TwoConflictingResponsesWithImportance)
{
  // y1 = z wants z = +1, y2 = -z wants z = -1; both linear ramps on [-1, 1]:
  // d1 = (1 + z) / 2, d2 = (1 - z) / 2, D^(r1 + r2) = d1^r1 d2^r2 -> z* = (r1 - r2) / (r1 + r2).
  const ResponseModel y1 = [](const Eigen::VectorXd& z) { return z(0); };
  const ResponseModel y2 = [](const Eigen::VectorXd& z) { return -z(0); };
  const DesirabilityOptimum equal =
      maximise_desirability({y1, y2}, {maximise(-1, 1, 1, 3), maximise(-1, 1, 1, 3)}, 1);
  EXPECT_NEAR(equal.point(0), 0.0, 1e-6);
  const DesirabilityOptimum weighted =
      maximise_desirability({y1, y2}, {maximise(-1, 1, 1, 5), maximise(-1, 1, 1, 3)}, 1);
  EXPECT_NEAR(weighted.point(0), 0.25, 1e-6);
}

TEST(Desirability, PlateauIsReported)
{
  // y = z on [-1, 1] with d = 1 at or above 0: D = 1 on half the interval, the optimum is not
  // unique
  const ResponseModel y = [](const Eigen::VectorXd& z) { return z(0); };
  const DesirabilityOptimum o = maximise_desirability({y}, {maximise(-1, 0)}, 1);
  EXPECT_EQ(o.desirability, 1.0);
  EXPECT_GE(o.point(0), 0.0);
  EXPECT_NEAR(o.plateau_fraction, 21.0 / 41.0, 1e-12);
  // a strict maximum: no plateau
  const ResponseModel q = [](const Eigen::VectorXd& z) { return -z(0) * z(0); };
  EXPECT_EQ(maximise_desirability({q}, {maximise(-1, 0.5)}, 1).plateau_fraction, 1.0 / 41.0);
}

TEST(NelderMead, MinimisesRosenbrockInsideBox)
{
  const auto rosen = [](const Eigen::VectorXd& x)
  { return 100 * std::pow(x(1) - x(0) * x(0), 2) + std::pow(1 - x(0), 2); };
  Eigen::VectorXd x0(2);
  x0 << -1.2, 1.0;
  const NelderMeadResult r = nelder_mead_box(rosen, x0, 0.5, -2, 2, 1e-15, 1e-10, 100000);
  EXPECT_NEAR(r.x(0), 1.0, 1e-5);
  EXPECT_NEAR(r.x(1), 1.0, 1e-5);
}

TEST(Desirability, RejectsBadGoals)
{
  const ResponseModel y = [](const Eigen::VectorXd& z) { return z(0); };
  EXPECT_THROW(maximise_desirability({y}, {maximise(1, 1)}, 1), std::invalid_argument);
  EXPECT_THROW(maximise_desirability({y}, {maximise(0, 1, 0)}, 1), std::invalid_argument);
  EXPECT_THROW(maximise_desirability({y}, {maximise(0, 1, 1, -1)}, 1), std::invalid_argument);
}
