#pragma once
// Small coupled DEM-FEM systems built in code for the coupling tests: a dem::test::System (its
// materials, interactions, particles, other walls) plus a FEM part whose surface becomes the
// coupled mesh wall.
#include "coupling/coupling_observer.h"
#include "coupling/surface_wall.h"

#include "test_util.h" // tests/dem

#include <algorithm>
#include <memory>
#include <numeric>

namespace tuberflow::coupling::test
{
using dem::test::System;

/// Parameters of the coupling for tests (no files involved).
inline CouplingParameters scheme(long long n, Scheme s = Scheme::explicit_staggered)
{
  CouplingParameters p;
  p.mesh_wall = "plate";
  p.part_file = "(test part)";
  p.boundary_ids = {0};
  p.ratio = n;
  p.scheme = s;
  p.relative_tolerance = 1e-9;
  p.max_iterations = 100;
  return p;
}

struct Coupled
{
  std::unique_ptr<CouplingObserver> observer;
  std::unique_ptr<dem::DemSolver> solver;
  std::size_t wall = 0;
};

/// Builds the solver of `s` with the FEM surface of `part` as an extra mesh wall named "plate" of
/// material `wall_material`, attaches the coupling and sets up.
inline Coupled build_coupled(System& s, FemPart& part, const CouplingParameters& cp,
                             int wall_material, MPI_Comm comm = MPI_COMM_WORLD)
{
  Coupled c;
  c.observer = std::make_unique<CouplingObserver>(part, cp);
  std::vector<dem::Wall> walls = s.walls;
  walls.push_back(
      make_coupled_wall(dem::Wall("plate", dem::PlaneGeometry{}, wall_material, dem::Kinematics{}),
                        c.observer->triangles()));
  c.wall = walls.size() - 1;
  const std::size_t n = s.materials.size();
  s.interactions.assign(n * n, {});
  for (std::size_t k = 0; k < s.pair_keys.size(); ++k)
  {
    s.interactions[s.pair_keys[k][0] * n + s.pair_keys[k][1]] = s.pair_values[k];
    s.interactions[s.pair_keys[k][1] * n + s.pair_keys[k][0]] = s.pair_values[k];
  }
  c.solver =
      std::make_unique<dem::DemSolver>(comm, s.params, s.domain,
                                       dem::MaterialTable(s.materials, s.interactions, s.mapping,
                                                          s.params.contact.limit_normal_force),
                                       walls);
  c.solver->add_particles(s.particles);
  c.observer->attach(*c.solver, c.wall);
  c.solver->setup();
  return c;
}

/// The same case with the surface as a static (rigid) mesh wall instead of the coupling.
inline std::unique_ptr<dem::DemSolver> build_rigid(System& s, const SurfaceTriangles& tri,
                                                   int wall_material,
                                                   MPI_Comm comm = MPI_COMM_WORLD)
{
  dem::test::System copy = s;
  dem::MeshGeometry m = tri.mesh;
  m.externally_driven = false;
  copy.walls.emplace_back("plate", m, wall_material, dem::Kinematics{});
  return copy.build(comm);
}

/// Collective: sum over ranks of m v of the owned free spheres [N s].
inline dem::Vec3 momentum(const dem::DemSolver& s)
{
  const auto& p = s.particles();
  double local[3] = {0, 0, 0}, global[3];
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (int d = 0; d < 3; ++d)
      local[d] += p.mass[i] * p.v[i][d];
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_SUM, s.comm());
  return {global[0], global[1], global[2]};
}

/// Collective: total mass of the particles [kg].
inline double total_mass(const dem::DemSolver& s)
{
  const auto& p = s.particles();
  double local = 0, global = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    local += p.mass[i];
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, s.comm());
  return global;
}

/// Collective: kinetic (translational + rotational) plus gravitational potential energy
/// -m g . x of the particles [J].
inline double particle_energy(dem::DemSolver& s)
{
  const dem::SolverStats st = s.stats();
  const auto& p = s.particles();
  double local = 0, global = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    local -= p.mass[i] * dot(s.parameters().gravity, p.x[i]);
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, s.comm());
  return st.kinetic_translational + st.kinetic_rotational + global;
}

/// Collective: the particle states (gid, x, v, w) of all ranks, sorted by gid, on every rank.
inline std::vector<double> gathered_state(const dem::DemSolver& s)
{
  const auto& p = s.particles();
  std::vector<double> local;
  for (std::size_t i = 0; i < p.n_owned; ++i)
  {
    local.push_back(static_cast<double>(p.gid[i]));
    for (const dem::Vec3* v : {&p.x[i], &p.v[i], &p.w[i]})
      for (int d = 0; d < 3; ++d)
        local.push_back((*v)[d]);
  }
  int n_ranks = 0;
  MPI_Comm_size(s.comm(), &n_ranks);
  int count = static_cast<int>(local.size());
  std::vector<int> counts(n_ranks), offsets(n_ranks, 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, s.comm());
  std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
  std::vector<double> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(local.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                 MPI_DOUBLE, s.comm());
  constexpr std::size_t stride = 10;
  std::vector<std::size_t> order(all.size() / stride);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return all[a * stride] < all[b * stride]; });
  std::vector<double> sorted;
  for (std::size_t k : order)
    sorted.insert(sorted.end(), all.begin() + k * stride, all.begin() + (k + 1) * stride);
  return sorted;
}
} // namespace tuberflow::coupling::test
