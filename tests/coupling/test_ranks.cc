// Rank independence (run under mpiexec with S ranks): the same coupled case runs on the first
// 1, 2, ..., S ranks (sub-communicators of MPI_COMM_WORLD, one after the other) and must give
// bitwise the same particle states, FEM loads and FEM displacements. The particles are spread over
// the plate, so every decomposition splits the contacts of shared nodes between ranks; the loads
// are exact fixed-point sums (coupling/fixed_point.h), the rest replicated.
#include "coupling_test_util.h"
#include "spring_plate_part.h"

#include <gtest/gtest.h>

#include <cstring>

using namespace tuberflow;
using namespace tuberflow::coupling;
using namespace tuberflow::coupling::test;

namespace
{
/// 48 spheres of three sizes falling in a loose heap onto a Q2 Winkler plate with friction.
System heap()
{
  System s;
  const int m = s.material("ball", 1e7, 0.3, 1000);
  const int w = s.material("plate", 2e7, 0.35, 1200);
  s.interaction(m, m, 0.4, 0.5);
  s.interaction(m, w, 0.6, 0.4);
  s.params.gravity = {0.5, -0.3, -9.81};
  s.params.time_step = 2e-5;
  s.params.skin = 1.5e-3;
  s.params.balance_interval = 200;
  s.params.balance_tolerance = 1.01;
  s.domain = {
      {-0.15, -0.15, -0.05}, {0.15, 0.15, 0.15}, {false, false, false}}; // cuts across the plate
  int id = 1;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i)
        s.sphere(id++, m, 0.007 + 0.001 * ((i + 2 * j + k) % 3),
                 {-0.07 + 0.045 * i + 0.004 * k, -0.07 + 0.045 * j - 0.003 * k, 0.012 + 0.02 * k},
                 {0.2 * (i - 1.5), -0.1 * (j - 1.5), -0.8}, {2.0 * (j - 1.5), 0, 1.0 * k});
  return s;
}

struct Result
{
  std::vector<double> state, load, u, series;
};

/// Runs the heap on `comm` for 0.04 s (200 windows of n = 10); the result on every rank of comm.
Result run(MPI_Comm comm, Scheme sch)
{
  System s = heap();
  SpringPlateOptions o;
  o.degree = 2, o.nx = o.ny = 3;
  o.x0 = o.y0 = -0.12, o.lx = o.ly = 0.24;
  o.rigid = false;
  o.mass = 0.1, o.stiffness = 3e4, o.damping = 2;
  o.time_step = 10 * s.params.time_step;
  SpringPlatePart part(o);
  CouplingParameters cp = scheme(10, sch);
  cp.relative_tolerance = 1e-8;
  Coupled c = build_coupled(s, part, cp, 1, comm);
  std::vector<double> series;
  double most = 0;
  c.observer->on_window = [&](const WindowRecord& r)
  {
    most = std::max(most, r.contacts);
    for (const auto* v : {&r.fem_force, &r.impulse_to_fem, &r.impulse_on_particles})
      series.insert(series.end(), v->begin(), v->end());
    series.push_back(r.max_deflection);
    series.push_back(r.contacts);
    series.push_back(r.coupling_iterations);
  };
  long long mapped_here = 0; // contacts this rank mapped (every rank must map some)
  while (c.solver->time() < 0.04)
  {
    c.solver->step();
    mapped_here += static_cast<long long>(c.solver->walls()[c.wall].mesh_hits.size());
  }
  long long fewest = 0;
  MPI_Allreduce(&mapped_here, &fewest, 1, MPI_LONG_LONG, MPI_MIN, comm);
  EXPECT_GT(fewest, 0)
      << "a rank mapped no contact: the decomposition did not split the plate's contacts";
  Result out;
  out.state = gathered_state(*c.solver);
  out.load = c.observer->window_load();
  std::vector<double> v;
  part.surface_state(out.u, v);
  out.series = series;
  EXPECT_GT(most, 8.0); // the heap landed: more than 8 plate contacts at a time (13 measured)
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
} // namespace

TEST(CouplingRanks, OneToAllRanksGiveBitwiseIdenticalParticlesAndFemLoads)
{
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  for (Scheme sch : {Scheme::explicit_staggered, Scheme::iterated})
  {
    std::vector<Result> results;
    for (int k = 1; k <= size; ++k)
    {
      MPI_Comm sub;
      MPI_Comm_split(MPI_COMM_WORLD, rank < k ? 0 : MPI_UNDEFINED, rank, &sub);
      if (sub != MPI_COMM_NULL)
      {
        results.push_back(run(sub, sch));
        MPI_Comm_free(&sub);
      }
      MPI_Barrier(MPI_COMM_WORLD);
    }
    if (rank != 0)
      continue; // rank 0 took part in every run
    ASSERT_EQ(results.size(), static_cast<std::size_t>(size));
    for (int k = 1; k < size; ++k)
    {
      EXPECT_TRUE(same_bits(results[k].state, results[0].state))
          << to_string(sch) << ": particles, " << k + 1 << " ranks vs 1";
      EXPECT_TRUE(same_bits(results[k].load, results[0].load))
          << to_string(sch) << ": FEM load, " << k + 1 << " ranks vs 1";
      EXPECT_TRUE(same_bits(results[k].u, results[0].u))
          << to_string(sch) << ": FEM displacement, " << k + 1 << " ranks vs 1";
      EXPECT_TRUE(same_bits(results[k].series, results[0].series))
          << to_string(sch) << ": time series, " << k + 1 << " ranks vs 1";
    }
    std::printf("%s: %d rank counts compared, %zu particle values, %zu load values\n",
                to_string(sch).c_str(), size, results[0].state.size(), results[0].load.size());
  }
}
