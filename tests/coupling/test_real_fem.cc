// The coupling with the real FEM part (fem/ through the FEM plugin, loaded with dlopen exactly as
// a coupled run loads it; this test itself does not link deal.II): a plate clamped at both ends
// (the cantilever geometry of inputs/fem with both end faces clamped), Q2, linear elasticity,
// direct solver. Static bed (reaction, deflection against the FEM under the equivalent uniform
// load), stiff limit, energy of an elastic bounce, convergence in n.
#include "bounce_case.h"
#include "coupling/face_shape.h"
#include "coupling/fem_plugin_loader.h"
#include "coupling_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <unistd.h>

using namespace tuberflow;
using namespace tuberflow::coupling;
using namespace tuberflow::coupling::test;

namespace
{
constexpr long long production_ratio = 20; // as in test_physics.cc: window ~0.1 contact times
constexpr int top_ids = 2;                 // cantilever: root 0, tip 1, all other faces 2

struct PlateSpec
{
  double length = 0.3, width = 0.2, height = 0.02; ///< [m]
  double youngs_modulus = 1e7;                     ///< [Pa]
  double density = 1000;                           ///< [kg/m^3]
  double rayleigh_mass = 0;                        ///< alpha_R [1/s]
  std::string scheme = "newmark"; ///< newmark (average acceleration) | generalized alpha | static
  double rho_infinity = 1;        ///< generalized alpha: spectral radius at infinity [-]
  int cells_along = 6;
};

std::string write_part(const std::string& name, const PlateSpec& p)
{
  // The id of rank 0's process in the name: ctest -j runs the test cases of this executable at
  // the same time, and a shared file could be truncated by one while another reads it.
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  long long pid = static_cast<long long>(getpid());
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  const std::string file = std::string(TUBERFLOW_COUPLING_WORK_DIR) + "/" + name + "_" +
                           std::to_string(pid) + ".prm";
  if (rank == 0)
  {
    std::ofstream out(file);
    out.precision(17);
    out << "subsection Discretisation\n  set Polynomial degree = 2\nend\n"
        << "subsection Geometry\n  set Part = cantilever\n  subsection Cantilever\n"
        << "    set Length = " << p.length << "\n    set Width = " << p.width
        << "\n    set Height = " << p.height << "\n    set Cells along length = " << p.cells_along
        << "\n    set Cells across = 1\n  end\nend\n"
        << "subsection Material model\n  set Model = linear\nend\n"
        << "subsection Material 0\n  set Young's modulus = " << p.youngs_modulus
        << "\n  set Poisson's ratio = 0.3\n  set Density = " << p.density << "\nend\n"
        << "subsection Boundary conditions\n  set Clamped boundary ids = 0, 1\n  set Traction "
           "boundary ids =\n"
        << "  set Gravity = 0, 0, 0\nend\n"
        << "subsection Time\n  set Scheme = " << p.scheme << "\n  set Time step = 1e-3\n"
        << "  set Spectral radius at infinity = " << p.rho_infinity << "\n"
        << "  set Start from static solution = false\n  set Release loads = false\n"
        << "  set Rayleigh mass coefficient = " << p.rayleigh_mass
        << "\n  set Rayleigh stiffness coefficient = 0\nend\n"
        << "subsection Coupled part\n  set Solver = direct\nend\n"
        << "subsection Output\n  set Write VTU = false\nend\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return file;
}

std::unique_ptr<FemPart> plate(const std::string& name, const PlateSpec& p, double dt_fem)
{
  FemPartOptions o;
  o.part_file = write_part(name, p);
  o.coupled_boundary_ids = {top_ids};
  o.time_step = dt_fem;
  o.output_directory = TUBERFLOW_COUPLING_WORK_DIR;
  return load_fem_part(o, MPI_COMM_WORLD, TUBERFLOW_FEM_PLUGIN);
}

/// Consistent nodal loads of a uniform pressure p [Pa] (force -p z per area) on the surface faces
/// whose outward normal is +z (the top), by 3 x 3 Gauss quadrature of N_a p |X_xi x X_eta|.
std::vector<double> uniform_top_load(const FemSurface& s, double p)
{
  const FaceShape shape(s.support_points);
  const int q = s.degree + 1;
  const double g = std::sqrt(0.6);
  const double gp[3] = {0.5 - 0.5 * g, 0.5, 0.5 + 0.5 * g}, gw[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  std::vector<double> f(3 * s.n_nodes(), 0.0);
  for (std::size_t face = 0; face < s.n_faces(); ++face)
  {
    const std::int32_t* nodes = s.faces.data() + face * s.nodes_per_face();
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
      {
        // The cantilever's faces are affine (a box mesh): dX/dxi x dX/deta is constant, its norm
        // the face area.
        const auto& X00 = s.reference[nodes[0]];
        const auto& X10 = s.reference[nodes[q - 1]];
        const auto& X01 = s.reference[nodes[(q - 1) * q]];
        const dem::Vec3 a{X10[0] - X00[0], X10[1] - X00[1], X10[2] - X00[2]};
        const dem::Vec3 b{X01[0] - X00[0], X01[1] - X00[1], X01[2] - X00[2]};
        const dem::Vec3 n = cross(a, b);
        if (n.z <= 0.5 * norm(n))
          continue; // not a top face
        double N[FaceShape::max_nodes];
        shape.values(gp[i], gp[j], N);
        for (int k = 0; k < shape.n_nodes(); ++k)
          f[3 * nodes[k] + 2] -= gw[i] * gw[j] * N[k] * p * norm(n);
      }
  }
  return f;
}

double mean_bottom_deflection(const FemPart& part)
{
  std::vector<double> u, v;
  part.surface_state(u, v);
  const auto& s = part.surface();
  double zmin = 1e300;
  for (const auto& X : s.reference)
    zmin = std::min(zmin, X[2]);
  double sum = 0;
  int count = 0;
  for (std::size_t k = 0; k < s.n_nodes(); ++k)
    if (s.reference[k][2] < zmin + 1e-9)
      sum += u[3 * k + 2], ++count;
  return sum / count;
}

int rank_of()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
} // namespace

TEST(CouplingRealFem, StaticBedOnAClampedPlate)
{
  // A monolayer of 12 x 8 spheres settles on a clamped-clamped plate (Q2, E = 1e7 Pa, damped,
  // generalized alpha; rolling resistance; explicit scheme at the production ratio). At rest:
  // support reaction = bed weight (1e-6); the mean deflection of the plate's bottom = the same
  // part's static solution under the bed weight as a uniform pressure on the top (the equivalent
  // distributed load), within 1 %.
  System s;
  const double R = 0.008;
  const int m = s.material("ball", 1e7, 0.3, 1000);
  const int w = s.material("plate", 1e7, 0.3, 1000);
  // Rolling resistance (EPSD, Ai et al. 2011: comes to rest without oscillating): without it the
  // spheres roll down the sagging plate towards mid-span and the bed is never static.
  s.interaction(m, w, 0.3, 0.5, 0.1);
  s.interaction(m, m, 0.3, 0.5, 0.1);
  s.params.rolling_model = dem::RollingModel::epsd;
  s.params.gravity = {0, 0, -9.81};
  s.params.time_step = 0.1 * dem::rayleigh_time(R, s.materials[m]);
  s.params.skin = 0.2 * R;
  PlateSpec spec;
  // alpha_R ~ critical for the first mode (f1 ~ 23 Hz); the higher modes, which mass damping barely
  // touches, are damped by generalized alpha's numerical dissipation: with undamped Newmark they
  // keep ringing under the bed at ~1e-4 of the load (both schemes), and the bed is never static.
  spec.rayleigh_mass = 150;
  spec.scheme = "generalized alpha", spec.rho_infinity = 0.5;
  auto part = plate("static_bed_plate", spec, production_ratio * s.params.time_step);
  dem::Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& X : part->surface().reference)
    for (int d = 0; d < 3; ++d)
      lo[d] = std::min(lo[d], X[d]), hi[d] = std::max(hi[d], X[d]);
  s.domain = {lo - dem::Vec3{0.1, 0.1, 0.1}, hi + dem::Vec3{0.1, 0.1, 0.2}, {false, false, false}};
  const int nx = 12, ny = 8;
  const double ax = (hi.x - lo.x) / nx, ay = (hi.y - lo.y) / ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) // centred in lattice cells (not above the mesh nodes)
      s.sphere(1 + j * nx + i, m, R,
               {lo.x + ax * (i + 0.5), lo.y + ay * (j + 0.5), hi.z + 1.05 * R});
  const double W = nx * ny * s.mass(m, R) * 9.81;
  Coupled c = build_coupled(s, *part, scheme(production_ratio), w);
  constexpr double settle_time = 0.8; // [s]
  while (c.solver->time() < settle_time)
    c.solver->step();
  const auto reaction = part->support_reaction();
  const double coupled = mean_bottom_deflection(*part);
  const dem::SolverStats st = c.solver->stats();
  const double load = -c.observer->last_window().fem_force[2];
  if (rank_of() == 0)
    std::printf(
        "  bed kinetic energy %.3e J, load on the FEM %.9f N (rel %.2e), FEM kinetic %.3e J\n",
        st.kinetic_translational + st.kinetic_rotational, load, (load - W) / W,
        part->energies().kinetic);
  // The reference: the same plate, static, under W as a uniform pressure on the top.
  PlateSpec ref_spec = spec;
  ref_spec.scheme = "static";
  auto ref = plate("static_bed_reference", ref_spec, production_ratio * s.params.time_step);
  ref->set_surface_forces(uniform_top_load(ref->surface(), W / ((hi.x - lo.x) * (hi.y - lo.y))));
  ref->advance();
  const double expected = mean_bottom_deflection(*ref);
  if (rank_of() == 0)
    std::printf("real FEM static bed: reaction %.9f N, weight %.9f N (rel %.2e); mean bottom "
                "deflection %.6e m, "
                "uniform-load FEM %.6e m (rel %.2e)\n",
                reaction[2], W, (reaction[2] - W) / W, coupled, expected,
                (coupled - expected) / expected);
  EXPECT_NEAR(reaction[2], W, 1e-6 * W);
  EXPECT_NEAR(coupled, expected, 0.01 * std::abs(expected));
  EXPECT_LT(expected, 0.0);
}

namespace
{
BounceSetup on_real_plate(double E_plate, double e, double mu, double rayleigh_fraction,
                          double alpha_R = 0)
{
  BounceSetup b;
  b.R = 0.008;
  b.e = e, b.mu = mu;
  b.drop = 0.005;
  b.rayleigh_fraction = rayleigh_fraction;
  b.part = [E_plate, alpha_R](double dt)
  {
    PlateSpec p;
    p.youngs_modulus = E_plate;
    p.rayleigh_mass = alpha_R;
    static int count = 0;
    return plate("bounce_plate_" + std::to_string(count++), p, dt);
  };
  return b;
}
} // namespace

TEST(CouplingRealFem, StiffLimitReproducesTheRigidWall)
{
  // E x 1e4: the rebound must match the same surface as a static mesh wall within 0.5 %.
  const BounceSetup b = on_real_plate(1e11, 0.7, 0.3, 0.05);
  const BounceResult rigid = run_bounce(b, 1, Scheme::explicit_staggered, 1, true);
  for (Scheme sch : {Scheme::explicit_staggered, Scheme::iterated})
  {
    const BounceResult r = run_bounce(b, production_ratio, sch, 1);
    ASSERT_EQ(r.rebound.size(), 1u);
    if (rank_of() == 0)
      std::printf("real FEM stiff limit %s: rebound %.6f m/s, rigid wall %.6f m/s (%.3f %%)\n",
                  to_string(sch).c_str(), r.rebound[0], rigid.rebound[0],
                  100 * (r.rebound[0] - rigid.rebound[0]) / rigid.rebound[0]);
    EXPECT_NEAR(r.rebound[0], rigid.rebound[0], 0.005 * rigid.rebound[0]) << to_string(sch);
  }
}

TEST(CouplingRealFem, ElasticBounceEnergyAndDriftTable)
{
  // e = 1 frictionless sphere on the undamped plate (Newmark average acceleration), 10 bounces.
  // The part itself does not deliver the work f . du of a load that changes between steps (a
  // half-sine pulse of 40 steps through the part alone: ~1 % energy error; the spring plate of
  // test_physics.cc: exact), which sets a floor of ~0.7 % over 10 bounces even at n = 1; the
  // 1 % bound is asserted where that floor leaves room (n <= 5), the table is printed.
  const BounceSetup b = on_real_plate(1e7, 1.0, 0.0, 0.02);
  if (rank_of() == 0)
    std::printf("real FEM energy drift over 10 bounces:\n      n   T/t_c   explicit/constant   "
                "iterated (iterations)\n");
  for (long long n : {1LL, 5LL, 20LL, 50LL})
  {
    const BounceResult c = run_bounce(b, n, Scheme::explicit_staggered, 10);
    const BounceResult it = run_bounce(b, n, Scheme::iterated, 10);
    if (rank_of() == 0)
      std::printf("  %5lld  %6.3f  %17.3e  %10.3e (%.2f)\n", n, n * c.dt / c.contact_time,
                  c.max_drift, it.max_drift, it.mean_iterations);
    EXPECT_EQ(it.bounces, 10);
    if (n <= 5)
    {
      EXPECT_LT(it.max_drift, 0.01) << "iterated, n = " << n;
      EXPECT_LT(c.max_drift, 0.02) << "explicit, n = " << n;
    }
    EXPECT_LT(it.max_drift, 0.03) << "iterated, n = " << n; // bounded up to n = 50
  }
}

TEST(CouplingRealFem, ReboundAndDeflectionConvergeInTheRatio)
{
  // A sphere (e = 0.5) hits the plate; reference: iterated at n = 1. The errors stay small up to
  // n = 32 (T/t_c = 0.17) and the explicit one grows with n overall; deflections sampled every 32
  // DEM steps up to the same time.
  BounceSetup b = on_real_plate(1e7, 0.5, 0.0, 0.02);
  b.sample_steps = 32;
  b.run_until = 0.045;
  const BounceResult ref = run_bounce(b, 1, Scheme::iterated, 1);
  if (rank_of() == 0)
    std::printf("real FEM convergence (reference n = 1 iterated: rebound %.6f m/s, max deflection "
                "%.6e m):\n",
                ref.rebound[0], ref.max_sampled_deflection);
  std::vector<double> e_explicit;
  for (long long n : {2LL, 4LL, 8LL, 16LL, 32LL})
  {
    const BounceResult x = run_bounce(b, n, Scheme::explicit_staggered, 1);
    const BounceResult it = run_bounce(b, n, Scheme::iterated, 1);
    const double ex = std::abs(x.rebound[0] - ref.rebound[0]) / ref.rebound[0];
    const double ei = std::abs(it.rebound[0] - ref.rebound[0]) / ref.rebound[0];
    const double dx = std::abs(x.max_sampled_deflection - ref.max_sampled_deflection) /
                      ref.max_sampled_deflection;
    const double di = std::abs(it.max_sampled_deflection - ref.max_sampled_deflection) /
                      ref.max_sampled_deflection;
    if (rank_of() == 0)
      std::printf("  n %2lld  rebound error explicit %.3e iterated %.3e  deflection error explicit "
                  "%.3e iterated %.3e\n",
                  n, ex, ei, dx, di);
    e_explicit.push_back(ex);
    EXPECT_LT(ex, 0.01) << "n = " << n;
    EXPECT_LT(ei, 0.005) << "n = " << n;
    EXPECT_LT(dx, 0.02) << "n = " << n;
    EXPECT_LT(di, 0.02) << "n = " << n;
  }
  EXPECT_GT(e_explicit.back(), 5 * e_explicit.front()); // n = 32 against n = 2
}
