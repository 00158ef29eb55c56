// Rank independence of the FEM part: the same part on all ranks of MPI_COMM_WORLD and, on every
// rank, alone on MPI_COMM_SELF (the 1-rank run), driven with the same surface forces. The
// replicated paths (direct: linear and neo-Hookean; modal) must agree bitwise and be the same on
// every rank; the distributed CG + AMG path to its solver tolerance. Run at 2 and 3 ranks.
#include "fem_part_test_utils.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>

namespace tuberflow::coupling::testing
{
namespace
{
/// Surface u, v and the energies and reaction after `n` steps under a load that changes sign
/// every 3 steps, all in one vector.
std::vector<double> drive(FemPart& part, const PartSpec& spec, const unsigned int n)
{
  const double EI = spec.youngs_modulus * spec.width * std::pow(spec.height, 3) / 12.0;
  const double P = EI / (spec.length * spec.length);
  std::vector<double> result, u, v;
  for (unsigned int k = 0; k < n; ++k)
  {
    const double sign = (k / 3) % 2 == 0 ? 1.0 : -0.5;
    part.set_surface_forces(surface_load(part.surface(), {{0.1 * P * sign, 0.02 * P, -P * sign}}, spec.length));
    part.advance();
  }
  part.surface_state(u, v);
  result = u;
  result.insert(result.end(), v.begin(), v.end());
  const FemEnergies e = part.energies();
  result.push_back(e.kinetic);
  result.push_back(e.strain);
  for (const double r : part.support_reaction())
    result.push_back(r);
  return result;
}

void compare(const std::string& solver, const std::string& model, const bool bitwise)
{
  PartSpec spec;
  spec.solver = solver;
  spec.model = model;
  spec.scheme = "generalized alpha";
  spec.cells_along = 6;
  const std::string name = "ranks_" + solver + "_" + model;
  const auto world = make_part(name, spec, MPI_COMM_WORLD);
  const auto self = make_part(name, spec, MPI_COMM_SELF);
  EXPECT_EQ(world->surface().node_ids, self->surface().node_ids);
  const std::vector<double> a = drive(*world, spec, 8), b = drive(*self, spec, 8);
  ASSERT_EQ(a.size(), b.size());
  if (bitwise)
  {
    EXPECT_TRUE(bitwise_equal(a, b)) << solver << " " << model;
    const std::uint64_t h = hash(a);
    EXPECT_EQ(dealii::Utilities::MPI::max(h, MPI_COMM_WORLD), dealii::Utilities::MPI::min(h, MPI_COMM_WORLD))
      << solver << " " << model << ": ranks differ";
  }
  else
  {
    // CG tolerance 1e-12 relative, condition number ~1e5.
    const std::size_t n_u = world->surface().n_nodes() * 3;
    const std::vector<double> ua(a.begin(), a.begin() + n_u), ub(b.begin(), b.begin() + n_u);
    EXPECT_LT(max_abs_difference(ua, ub), 1e-7 * max_abs(ub)) << solver << " " << model;
    // energies and the support reaction (the last 5 values)
    for (std::size_t i = a.size() - 5; i < a.size(); ++i)
      EXPECT_NEAR(a[i], b[i], 1e-7 * std::max(std::abs(b[i]), max_abs({b.end() - 3, b.end()})))
        << solver << " " << model << " value " << i - (a.size() - 5);
  }
}
} // namespace

TEST(FemPartRanks, WorldHasSeveralRanks)
{
  EXPECT_GE(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u);
}
TEST(FemPartRanks, DirectLinearIsBitwiseRankIndependent) { compare("direct", "linear", true); }
TEST(FemPartRanks, DirectNeoHookeanIsBitwiseRankIndependent) { compare("direct", "neo-Hookean", true); }
TEST(FemPartRanks, ModalIsBitwiseRankIndependent) { compare("modal", "linear", true); }
TEST(FemPartRanks, IterativeAgreesToSolverTolerance) { compare("iterative", "linear", false); }
} // namespace tuberflow::coupling::testing
