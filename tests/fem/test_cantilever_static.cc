// Static cantilever under a tip load vs Euler-Bernoulli + Timoshenko shear correction (<= 2 %).
#include "fem_test_utils.h"

#include <gtest/gtest.h>

namespace tuberflow::fem::testing
{
namespace
{
constexpr double tolerance = 0.02; // tip deflection within 2 %

/// L/h = 10, Q2 on 20 x 2 x 2 cells (3075 dofs).
CantileverSpec beam(const double poisson_ratio, const unsigned int degree_cells_along = 20)
{
  CantileverSpec s;
  s.poisson_ratio = poisson_ratio;
  s.cells_along = degree_cells_along;
  s.cells_across = 2;
  return s;
}

double fe_tip_deflection(const CantileverSpec& spec, const unsigned int degree = 2)
{
  const std::string discretisation = "subsection Discretisation\n set Polynomial degree = " +
                                     std::to_string(degree) + "\nend\n";
  const CaseSummary s = run_case(CaseParameters::parse(cantilever_prm(spec, discretisation)),
                                 MPI_COMM_WORLD, "");
  return s.monitor_displacement[2];
}
} // namespace

TEST(CantileverStatic, TipDeflectionMatchesTimoshenkoBeam)
{
  // Measured: -1.4 % on 10 x 1 x 1 cells, -0.9 % on 20 x 2 x 2 (the full clamp of the root face
  // restrains the Poisson contraction that beam theory assumes free: a slightly stiffer root).
  const CantileverSpec spec = beam(0.3);
  const double theory = timoshenko_tip_deflection(spec);
  const double fe = fe_tip_deflection(spec);
  RecordProperty("relative_error", std::to_string(std::abs(fe / theory - 1.0)));
  std::cout << "cantilever nu=0.3: FE " << fe << " m, theory " << theory << " m, rel. error "
            << fe / theory - 1.0 << std::endl;
  EXPECT_NEAR(fe / theory, 1.0, tolerance);
}

TEST(CantileverStatic, NearlyIncompressibleRubberDoesNotLockWithQ2)
{
  // nu = 0.47: Q1 locks (measured -29 % on this mesh), Q2 does not (-3.3 %; -2.3 % on 40 x 4 x 4).
  // The remaining deviation from beam theory converges to ~ -1.7 % (Aitken extrapolation): the
  // clamped root face prevents the lateral contraction nu sigma_xx / E, an effect that grows with
  // nu and is absent from beam theory. Hence the wider tolerance here; the 2 % verification is the
  // nu = 0.3 case above.
  constexpr double rubber_tolerance = 0.04;
  constexpr double locking_threshold = 0.2;
  const CantileverSpec spec = beam(0.47);
  const double theory = timoshenko_tip_deflection(spec);
  const double q2 = fe_tip_deflection(spec, 2);
  const double q1 = fe_tip_deflection(spec, 1);
  std::cout << "cantilever nu=0.47: Q2 " << q2 << " m, Q1 " << q1 << " m, theory " << theory
            << " m, rel. errors " << q2 / theory - 1.0 << ", " << q1 / theory - 1.0 << std::endl;
  EXPECT_NEAR(q2 / theory, 1.0, rubber_tolerance);
  EXPECT_LT(q1 / theory, 1.0 - locking_threshold); // why Q2 is the default for rubber
}
} // namespace tuberflow::fem::testing
