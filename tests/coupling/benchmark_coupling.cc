// Benchmark (not a test): the cost of the coupling on the DEM side. A bed of spheres rests on a
// Q2 plate (the test-only spring plate: its FEM step costs next to nothing, so what is measured is
// the coupling's own work: surface interpolation, contact mapping, exchange) and is run
//   coupled:  the plate is the FEM surface, explicit (or iterated) scheme with ratio n, or
//   rigid:    the same triangles as a static mesh wall (the rigid-belt run),
// for a warm-up and then a timed number of DEM steps. Prints the wall time of the timed steps and,
// coupled, the per-window means of the coupling time series (DEM substeps, FEM, mapping,
// exchange). tests/benchmarks/coupling.sh runs it interleaved and under callgrind.
//
//   coupling_benchmark coupled|rigid N_SPHERES FACES_PER_SIDE RATIO WARMUP_STEPS TIMED_STEPS
//   [iterated]
#include "coupling_test_util.h"
#include "spring_plate_part.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace tuberflow;
using namespace tuberflow::coupling;
using namespace tuberflow::coupling::test;

namespace
{
constexpr double R = 0.005, rho = 1500, E = 5e6, nu = 0.3; // soil-like spheres [m, kg/m^3, Pa, -]
constexpr double plate_half = 0.15;                        // [m]

System bed(int n_spheres)
{
  System s;
  const int m = s.material("soil", E, nu, rho);
  const int w = s.material("belt", 2 * E, 0.45, 1100);
  s.interaction(m, m, 0.3, 0.5);
  s.interaction(m, w, 0.3, 0.6);
  s.params.gravity = {0, 0, -9.81};
  s.params.time_step = 0.2 * dem::rayleigh_time(R, s.materials[m]);
  s.params.skin = 0.2 * R;
  s.domain = {
      {-plate_half, -plate_half, -0.05}, {plate_half, plate_half, 0.5}, {false, false, false}};
  for (int d = 0; d < 2; ++d) // a box around the bed, so that nobody rolls off the plate
    for (double sg : {-1.0, 1.0})
    {
      dem::Vec3 pt, nn;
      pt[d] = sg * (plate_half - R), nn[d] = -sg;
      s.walls.emplace_back("side", dem::PlaneGeometry{pt, nn}, w, dem::Kinematics{});
    }
  const double a = 2.02 * R;
  const int per_row = static_cast<int>(2 * (plate_half - 4 * R) / a); // a margin: nobody rolls off
  for (int k = 0; k < n_spheres; ++k)
  {
    const int i = k % per_row, j = (k / per_row) % per_row, l = k / (per_row * per_row);
    const double jitter = 0.05 * R * std::sin(1.7 * k);
    s.sphere(k + 1, m, R * (1 - 0.1 * ((k * 7) % 3) / 2.0),
             {-plate_half + 4 * R + a * (i + 0.5 * (l % 2)) + jitter,
              -plate_half + 4 * R + a * (j + 0.5 * (l % 2)), 1.02 * R + a * l});
  }
  return s;
}
} // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  if (argc < 7)
  {
    std::fprintf(stderr,
                 "usage: %s coupled|rigid N_SPHERES FACES_PER_SIDE RATIO WARMUP TIMED [iterated]\n",
                 argv[0]);
    MPI_Finalize();
    return 2;
  }
  const bool coupled = std::string(argv[1]) == "coupled";
  const int n_spheres = std::atoi(argv[2]), faces = std::atoi(argv[3]);
  const long long n = std::atoll(argv[4]), warmup = std::atoll(argv[5]),
                  timed = std::atoll(argv[6]);
  const Scheme sch = argc > 7 && std::string(argv[7]) == "iterated" ? Scheme::iterated
                                                                    : Scheme::explicit_staggered;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  {
    System s = bed(n_spheres);
    SpringPlateOptions o;
    o.degree = 2, o.nx = o.ny = faces;
    o.x0 = o.y0 = -plate_half, o.lx = o.ly = 2 * plate_half;
    o.rigid = false;
    o.mass = 2.0, o.stiffness = 2e5, o.damping = 40;
    o.time_step = static_cast<double>(n) * s.params.time_step;
    SpringPlatePart part(o);
    Coupled c;
    std::unique_ptr<dem::DemSolver> rigid;
    dem::DemSolver* solver = nullptr;
    CouplingSummary timed_summary;
    if (coupled)
    {
      c = build_coupled(s, part, scheme(n, sch), 1);
      solver = c.solver.get();
      c.observer->on_window = [&](const WindowRecord& r)
      {
        if (r.time > static_cast<double>(warmup) * s.params.time_step * (1 + 1e-9))
          timed_summary.add(r);
      };
    }
    else
    {
      rigid = build_rigid(s, triangulate(part.surface()), 1);
      solver = rigid.get();
    }
    for (long long k = 0; k < warmup; ++k)
      solver->step();
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < timed; ++k)
      solver->step();
    MPI_Barrier(MPI_COMM_WORLD);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const dem::SolverStats st = solver->stats();
    if (rank == 0)
    {
      std::printf("mode=%s scheme=%s spheres=%lld nodes=%zu ratio=%lld steps=%lld wall_s=%.6f "
                  "us_per_step=%.3f "
                  "wall_contacts=%lld contacts=%lld\n",
                  argv[1], to_string(sch).c_str(), static_cast<long long>(st.particles),
                  part.surface().n_nodes(), n, timed, wall, 1e6 * wall / static_cast<double>(timed),
                  static_cast<long long>(st.wall_contacts), static_cast<long long>(st.contacts));
      if (coupled)
        for (const auto& [key, value] : timed_summary.entries())
          std::printf("  %s = %.6g\n", key.c_str(), value);
    }
  }
  MPI_Finalize();
  return 0;
}
