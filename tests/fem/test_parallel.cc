// The same case on 1 rank (MPI_COMM_SELF) and on all ranks of MPI_COMM_WORLD gives the same
// result to solver tolerance (run with 2 ranks).
#include "fem_test_utils.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <iostream>

namespace tuberflow::fem::testing
{
namespace
{
constexpr double tolerance = 1.0e-8; // solver tolerance 1e-12, condition number ~ 1e4

void expect_same(const CaseSummary& serial, const CaseSummary& parallel)
{
  const double scale = serial.monitor_displacement.norm();
  ASSERT_GT(scale, 0.0);
  EXPECT_LT((serial.monitor_displacement - parallel.monitor_displacement).norm(), tolerance * scale);
  EXPECT_NEAR(parallel.energy_final / serial.energy_final, 1.0, tolerance);
  EXPECT_EQ(serial.n_dofs, parallel.n_dofs);
}
} // namespace

TEST(Parallel, WorldHasSeveralRanks)
{
  EXPECT_GE(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u);
}

TEST(Parallel, DynamicCantileverSameOnOneAndAllRanks)
{
  CantileverSpec spec;
  spec.cells_along = 8;
  const std::string prm = cantilever_prm(
    spec, "subsection Time\n set Scheme = generalized alpha\n set Time step = 0.05\n"
          " set End time = 0.5\n set Rayleigh stiffness coefficient = 1e-3\nend\n");
  const CaseParameters p = CaseParameters::parse(prm);
  const CaseSummary serial = run_case(p, MPI_COMM_SELF, "");
  const CaseSummary parallel = run_case(p, MPI_COMM_WORLD, "");
  EXPECT_EQ(parallel.n_ranks, dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD));
  expect_same(serial, parallel);
}

TEST(Parallel, NeoHookeanCantileverSameOnOneAndAllRanks)
{
  // Neo-Hookean rubber cantilever: static Newton solve under a tip load with
  // alpha = P L^2 / (E I) = 0.3 (deflection ~ 0.1 L), then released: 3 steps of generalised-alpha
  // (dt ~ T1 / 12), each solved by Newton; CG + GAMG. Newton tolerances 1e-10, so that the Newton
  // error stays below the 1e-8 comparison tolerance.
  CantileverSpec spec;
  spec.cells_along = 8;
  spec.poisson_ratio = 0.47;
  const double EI = spec.youngs_modulus * spec.width * std::pow(spec.height, 3) / 12.0;
  spec.tip_force = -0.3 * EI / (spec.length * spec.length);
  const std::string prm = cantilever_prm(
    spec, "subsection Material model\n set Model = neo-Hookean\nend\n"
          "subsection Nonlinear solver\n set Residual tolerance = 1e-10\n"
          " set Increment tolerance = 1e-10\nend\n"
          "subsection Linear solver\n set Preconditioner = gamg\nend\n"
          "subsection Time\n set Scheme = generalized alpha\n set Time step = 0.05\n"
          " set End time = 0.15\n set Start from static solution = true\n"
          " set Release loads = true\nend\n");
  const CaseParameters p = CaseParameters::parse(prm);
  const CaseSummary serial = run_case(p, MPI_COMM_SELF, "");
  const CaseSummary parallel = run_case(p, MPI_COMM_WORLD, "");
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "neo-Hookean 1 vs " << parallel.n_ranks << " ranks: |du_tip| / |u_tip| = "
              << (serial.monitor_displacement - parallel.monitor_displacement).norm() /
                   serial.monitor_displacement.norm()
              << ", energy ratio - 1 = " << parallel.energy_final / serial.energy_final - 1.0
              << ", Newton iterations " << serial.newton_iterations_total << " / "
              << parallel.newton_iterations_total << std::endl;
  EXPECT_GT(serial.newton_iterations_total, 2 * (serial.n_steps + 1)); // really nonlinear
  expect_same(serial, parallel);
}

TEST(Parallel, StaticPintleBeltSameOnOneAndAllRanks)
{
  // Tensioned belt (support 1 pulled by 1 mm) with a load on the top face; rubber + steel;
  // CG + GAMG (the cantilever case above uses BoomerAMG).
  const std::string prm =
    "subsection Geometry\n set Part = pintle belt\n subsection Pintle belt\n"
    "  set Span = 0.12\n  set Rod pitch = 0.04\n  set Element size = 0.02\n"
    "  set Width = 0.3\n  set Thickness = 0.01\n  set Strap width = 0.05\n  set Rod width = 0.01\n"
    " end\nend\n"
    "subsection Material 0\n set Young's modulus = 5e6\n set Poisson's ratio = 0.47\n set Density = 1100\nend\n"
    "subsection Material 1\n set Young's modulus = 210e9\n set Poisson's ratio = 0.3\n set Density = 7850\nend\n"
    "subsection Boundary conditions\n set Clamped boundary ids = 0\n"
    " set Prescribed displacement boundary ids = 1\n set Prescribed displacement = 0.001, 0, 0\n"
    " set Traction boundary ids = 2\n set Traction = 0, 0, -1000\nend\n"
    "subsection Linear solver\n set Preconditioner = gamg\n set Relative tolerance = 1e-12\nend\n"
    "subsection Output\n set Monitor point = 0.06, 0.125, 0.005\nend\n";
  const CaseParameters p = CaseParameters::parse(prm);
  const CaseSummary serial = run_case(p, MPI_COMM_SELF, "");
  const CaseSummary parallel = run_case(p, MPI_COMM_WORLD, "");
  expect_same(serial, parallel);
}
} // namespace tuberflow::fem::testing
