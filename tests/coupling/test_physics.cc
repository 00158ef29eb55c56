// Physics of the coupling with the test-only FEM part (spring_plate_part.h): momentum balance,
// a static bed on a supported plate, the stiff limit, energy of an elastic bounce against the
// coupling ratio, and convergence in the ratio. Expected values come from formulas in the tests.
#include "bounce_case.h"
#include "coupling_test_util.h"
#include "spring_plate_part.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace tuberflow;
using namespace tuberflow::coupling;
using namespace tuberflow::coupling::test;

namespace
{
/// The production ratio: dt_FEM = 20 dt_DEM makes the window 0.12 of the Hertz contact time of
/// the bounce case (bounce_case.h), as dt_FEM = 1 ms is for a tuber's ~7 ms contact on the belt.
constexpr long long production_ratio = 20;

int rank_of(MPI_Comm comm)
{
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

/// 27 spheres thrown down onto a Q2 Winkler plate with friction: they hit it (and each other)
/// obliquely, spinning, and bounce off.
System thrown_spheres(double e)
{
  System s;
  const int m = s.material("ball", 1e7, 0.3, 1000);
  const int w = s.material("plate", 2e7, 0.35, 1000);
  s.interaction(m, m, e, 0.4);
  s.interaction(m, w, e, 0.4);
  s.params.gravity = {0, 0, -9.81};
  s.params.time_step = 2e-5;
  s.params.skin = 2e-3;
  s.domain = {{-0.3, -0.3, -1.0}, {0.3, 0.3, 0.3}, {false, false, false}}; // nobody leaves
  int id = 1;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        s.sphere(id++, m, 0.008 + 0.001 * ((i + j + k) % 3),
                 {-0.05 + 0.045 * i + 0.003 * k, -0.05 + 0.045 * j - 0.002 * k, 0.013 + 0.025 * k},
                 {0.3 * (i - 1), -0.2 * (j - 1), -1.0 - 0.1 * k}, {5.0 * (j - 1), 3.0 * k, 0});
  return s;
}

SpringPlatePart winkler_plate(double dt_fem, double mass, double stiffness, double damping = 0)
{
  SpringPlateOptions o;
  o.degree = 2, o.nx = 3, o.ny = 3;
  o.x0 = o.y0 = -0.1, o.lx = o.ly = 0.2;
  o.rigid = false;
  o.mass = mass, o.stiffness = stiffness, o.damping = damping;
  o.time_step = dt_fem;
  return SpringPlatePart(o);
}

/// Runs the thrown spheres on the Winkler plate with scheme `cp` until every sphere has left the
/// plate for two windows after at least one hit; returns the relative momentum defect
/// |J_fem + J_particles| / |J_particles| (J_particles: the impulse the plate gave the particles,
/// from their momentum change minus gravity's impulse; J_fem: the part's own sum of f dt).
double momentum_defect(const CouplingParameters& cp, MPI_Comm comm, double* impulse = nullptr)
{
  System s = thrown_spheres(0.8);
  SpringPlatePart part = winkler_plate(cp.ratio * s.params.time_step, 0.05, 2e4);
  Coupled c = build_coupled(s, part, cp, 1, comm);
  const dem::Vec3 p0 = momentum(*c.solver);
  const double M = total_mass(*c.solver);
  // All spheres have hit the plate by t = 0.08 s (the top layer falls 0.06 m at 1.2 m/s); they
  // rebound to ~3 cm and are back after ~0.15 s: stop in between, when the plate has been free
  // for two windows.
  constexpr double all_hit = 0.08;
  int quiet = 0;
  while (quiet < 2 && c.solver->time() < 0.2)
  {
    for (long long k = 0; k < cp.ratio; ++k)
      c.solver->step();
    const double contacts = c.observer->last_window().contacts;
    quiet = c.solver->time() > all_hit && contacts == 0 ? quiet + 1 : 0;
  }
  EXPECT_EQ(quiet, 2) << "the spheres did not leave the plate";
  const dem::Vec3 J = momentum(*c.solver) - p0 - (M * c.solver->time()) * s.params.gravity;
  const auto Jf = part.received_impulse();
  EXPECT_EQ(c.solver->dropped(), 0); // every particle's momentum is counted
  if (impulse)
    *impulse = norm(J);
  EXPECT_GT(J.z, 0.5 * M * 1.0); // the plate reversed most of the downward momentum
  return norm(dem::Vec3{Jf[0], Jf[1], Jf[2]} + J) / norm(J);
}
} // namespace

TEST(CouplingMomentum, ImpulseGivenToTheFemEqualsMinusTheImpulseTheWallGaveTheParticles)
{
  // Every impulse handed over exactly once (coupling_observer.h): the two sides' independent
  // sums agree to the fixed-point resolution (2^-40 N per contact and step, ~1e-15 relative).
  for (Scheme sch : {Scheme::explicit_staggered, Scheme::iterated})
    for (Predictor pr : {Predictor::constant, Predictor::linear})
    {
      CouplingParameters cp = scheme(10, sch);
      cp.predictor = pr;
      cp.relative_tolerance = 1e-8;
      double J = 0;
      const double defect = momentum_defect(cp, MPI_COMM_WORLD, &J);
      if (rank_of(MPI_COMM_WORLD) == 0)
        std::printf("momentum %s/%s: |J| = %.6e N s, relative defect %.3e\n",
                    to_string(sch).c_str(), to_string(pr).c_str(), J, defect);
      EXPECT_LT(defect, 1e-12) << to_string(sch) << "/" << to_string(pr);
    }
}

TEST(CouplingRebuild, TheWallsDisplacementBoundIsNeverBelowItsTrueDisplacement)
{
  // The coupling states how far its wall's vertices move per DEM step (Wall::
  // add_vertex_step_bound: |x1 - x0| / n plus a rounding margin) instead of the DEM scanning every
  // vertex against its reference at every step; the mesh candidates are rebuilt when the bound
  // passes skin/2. Safe only if the bound is never below the true displacement since the
  // reference. Thrown spheres on a soft Winkler plate (deflections of several skins): at every
  // step, the true max_k |x_k - x_k(reference)| (the reference taken where the bound restarts
  // from 0) <= the bound.
  System s = thrown_spheres(0.8);
  CouplingParameters cp = scheme(20, Scheme::explicit_staggered);
  SpringPlatePart part = winkler_plate(cp.ratio * s.params.time_step, 0.05, 2e3);
  Coupled c = build_coupled(s, part, cp, 1, MPI_COMM_WORLD);
  const dem::Wall& w = c.solver->walls()[c.wall];
  std::vector<dem::Vec3> ref = w.mesh().vertices;
  double largest_bound = 0, largest_true = 0;
  long long resets = 0, checked = 0;
  while (c.solver->time() < 0.12)
  {
    c.solver->step();
    const auto& x = w.mesh().vertices;
    const double bound = w.max_displacement_since_reference();
    if (bound == 0.0)
    {
      ref = x, ++resets; // mark_reference() in this step, at these vertices
      continue;
    }
    double d2 = 0;
    for (std::size_t k = 0; k < x.size(); ++k)
      d2 = std::max(d2, norm2(x[k] - ref[k]));
    ASSERT_LE(std::sqrt(d2), bound) << "step " << c.solver->step_count();
    largest_bound = std::max(largest_bound, bound);
    largest_true = std::max(largest_true, std::sqrt(d2));
    ++checked;
  }
  std::printf("displacement bound: %lld steps checked, %lld references, largest bound %.3e m, "
              "largest true %.3e m (skin/2 %.1e m)\n",
              checked, resets, largest_bound, largest_true, 0.5 * s.params.skin);
  EXPECT_GT(largest_true, 0.5 * 0.5 * s.params.skin); // the plate moved enough to matter
  EXPECT_GT(resets, 10);
}

TEST(CouplingStatics, SupportReactionOfAStaticBedIsItsWeight)
{
  // A bed of 14 spheres (3 x 3, 2 x 2, 1) in a frictionless square box settles on a plate on
  // springs (critically damped; rigid plate, and Winkler nodes with Q2 loads). The box walls
  // carry no vertical load (no friction), so at rest the support reaction is the bed's weight,
  // W = sum m g, and the rigid plate deflects by W / K; both to 1e-6. (The bed is placed off the
  // plate's mesh vertices: a sphere resting on a vertex changes triangles, and its wall contact
  // history, at every wobble.)
  constexpr double settle_time = 2.0; // [s]; the Winkler plate's bed rearranges until ~1.2 s
  for (bool rigid : {true, false})
  {
    System s;
    const int m = s.material("ball", 1e7, 0.3, 1000);
    const int w = s.material("plate", 1e7, 0.3, 1000);
    const int side = s.material("side", 1e7, 0.3, 1000);
    s.interaction(m, m, 0.2, 0.5);
    s.interaction(m, w, 0.2, 0.5);
    s.interaction(m, side, 0.2, 0.0);
    s.params.gravity = {0, 0, -9.81};
    s.params.time_step = 2e-5;
    s.params.skin = 2e-3;
    s.domain = {{-0.12, -0.12, -0.05}, {0.12, 0.12, 0.3}, {false, false, false}};
    const double R = 0.01, a = 2.05 * R, half = a + 1.05 * R;
    const dem::Vec3 c0{0.0037, 0.0061, 0};
    for (int d = 0; d < 2; ++d)
      for (double sg : {-1.0, 1.0})
      {
        dem::Vec3 pt = c0, nn;
        pt[d] += sg * half, nn[d] = -sg;
        s.walls.emplace_back("side", dem::PlaneGeometry{pt, nn}, side, dem::Kinematics{});
      }
    int id = 1;
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i)
        s.sphere(id++, m, R, c0 + dem::Vec3{a * i, a * j, 1.02 * R});
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        s.sphere(id++, m, R, c0 + dem::Vec3{a * (i - 0.5), a * (j - 0.5), 2.62 * R});
    s.sphere(id++, m, R, c0 + dem::Vec3{0, 0, 4.22 * R});
    SpringPlateOptions o;
    o.degree = 2, o.nx = o.ny = 2;
    o.rigid = rigid;
    const double bed_mass = 14 * s.mass(m, R);
    o.mass = 2 * bed_mass;
    o.stiffness = 2e4;
    o.damping = 2 * std::sqrt(o.stiffness * o.mass); // critical
    o.time_step = 10 * s.params.time_step;
    SpringPlatePart part(o);
    Coupled c = build_coupled(s, part, scheme(10), w);
    while (c.solver->time() < settle_time)
      c.solver->step();
    const double W = bed_mass * 9.81;
    const auto Rz = part.support_reaction();
    const dem::SolverStats st = c.solver->stats();
    if (rank_of(MPI_COMM_WORLD) == 0)
      std::printf("static bed (%s): reaction %.12f N, weight %.12f N, rel %.2e, KE %.2e J\n",
                  rigid ? "rigid" : "winkler", Rz[2], W, (Rz[2] - W) / W,
                  st.kinetic_translational + st.kinetic_rotational);
    EXPECT_NEAR(Rz[2], W, 1e-6 * W);
    // Horizontally the bed may lean on the box walls and hold itself by friction on the plate
    // (statically indeterminate): the support's horizontal reaction balances the walls' load.
    dem::Vec3 on_walls;
    for (std::size_t k = 0; k + 1 < c.solver->walls().size(); ++k)
      on_walls += c.solver->walls()[k].total_force;
    EXPECT_NEAR(Rz[0], on_walls.x, 1e-6 * W);
    EXPECT_NEAR(Rz[1], on_walls.y, 1e-6 * W);
    EXPECT_NEAR(on_walls.z, 0.0, 1e-12 * W); // frictionless walls carry no weight
    // The window load the FEM was given is the same weight (what the reaction balances).
    EXPECT_NEAR(-c.observer->last_window().fem_force[2], W, 1e-6 * W);
    if (rigid)
    {
      std::vector<double> u, v;
      part.surface_state(u, v);
      EXPECT_NEAR(u[2], -W / o.stiffness, 1e-6 * W / o.stiffness);
    }
  }
}

TEST(CouplingStiffLimit, AVeryStiffPartReproducesTheRigidWall)
{
  // A sphere (e = 0.7, friction 0.3, oblique) hits the plate; with the part's springs 1e4 times
  // stiffer than the bounce case's, the rebound velocity must match the run against the same
  // surface as a static mesh wall within 0.5 %, at the production ratio, for each scheme.
  BounceSetup b;
  b.e = 0.7, b.mu = 0.3;
  b.mass_ratio = 20;
  b.period_ratio = 5.0 / 100; // stiffness x 1e4
  b.rigid = false;            // Winkler nodes: the Q2 nodal loads drive the nodes individually
  const BounceResult rigid = run_bounce(b, 1, Scheme::explicit_staggered, 1, true);
  ASSERT_EQ(rigid.rebound.size(), 1u);
  for (Scheme sch : {Scheme::explicit_staggered, Scheme::iterated})
  {
    const BounceResult r = run_bounce(b, production_ratio, sch, 1);
    ASSERT_EQ(r.rebound.size(), 1u);
    if (rank_of(MPI_COMM_WORLD) == 0)
      std::printf("stiff limit %s: rebound %.6f m/s, rigid wall %.6f m/s (%.3f %%), max deflection "
                  "%.3e m\n",
                  to_string(sch).c_str(), r.rebound[0], rigid.rebound[0],
                  100 * (r.rebound[0] - rigid.rebound[0]) / rigid.rebound[0], r.max_deflection);
    EXPECT_NEAR(r.rebound[0], rigid.rebound[0], 0.005 * rigid.rebound[0]) << to_string(sch);
  }
}

namespace
{
/// The energy case: a frictionless e = 1 sphere dropped 5 mm onto an undamped support (plate
/// mass mu x the sphere's, period 5 Hertz contact times); 10 bounces.
BounceSetup elastic_bounce(double mass_ratio)
{
  BounceSetup b;
  b.e = 1.0, b.mu = 0.0;
  b.drop = 0.005;
  b.mass_ratio = mass_ratio;
  b.period_ratio = 5;
  b.damping_ratio = 0;
  return b;
}
constexpr int energy_bounces = 10;
} // namespace

TEST(CouplingEnergy, ElasticBounceConservesEnergyAtTheProductionRatioAndTheDriftTable)
{
  // E = sphere kinetic + potential m g z + part kinetic + strain, sampled at window ends with no
  // contact (the contact spring holds no energy then); drift = max |E - E0| / E0 over 10 bounces.
  const BounceSetup light = elastic_bounce(2); // a belt's local mass is of the order of a tuber's
  const int r0 = rank_of(MPI_COMM_WORLD);
  if (r0 == 0)
    std::printf(
        "energy drift over %d bounces, mass ratio %g (T/t_c = window / Hertz contact time):\n"
        "      n   T/t_c   explicit/constant  explicit/linear   iterated (iterations/window)\n",
        energy_bounces, light.mass_ratio);
  double drift_constant_n1 = 0, ratio_n1 = 0;
  for (long long n : {1LL, 5LL, 20LL, 50LL})
  {
    const BounceResult c = run_bounce(light, n, Scheme::explicit_staggered, energy_bounces);
    const BounceResult l =
        run_bounce(light, n, Scheme::explicit_staggered, energy_bounces, false, Predictor::linear);
    const BounceResult it = run_bounce(light, n, Scheme::iterated, energy_bounces);
    const double T_over_tc = static_cast<double>(n) * c.dt / c.contact_time;
    if (r0 == 0)
      std::printf("  %5lld  %6.3f  %17.3e  %15.3e  %10.3e (%.2f)\n", n, T_over_tc, c.max_drift,
                  l.max_drift, it.max_drift, it.mean_iterations);
    EXPECT_EQ(it.bounces, energy_bounces);
    // The iterated scheme conserves energy within 1 % at the production ratio and beyond.
    EXPECT_LT(it.max_drift, 0.01) << "iterated, n = " << n;
    if (n == 1)
    {
      drift_constant_n1 = c.max_drift, ratio_n1 = T_over_tc;
      EXPECT_LT(l.max_drift, 0.01); // the linear predictor is second order: fine on a light part
    }
  }
  // The constant predictor gains about 2 (T/t_c)/mu per impact (coupling_observer.h); the
  // documented law, within a factor 2.
  const double law = energy_bounces * 2 * ratio_n1 / light.mass_ratio;
  EXPECT_GT(drift_constant_n1, 0.5 * law);
  EXPECT_LT(drift_constant_n1, 2.0 * law);
  // At the production ratio the explicit scheme holds 1 % on heavier parts: by the law above
  // mu > 2 * 10 * 0.107 / 1 % ~ 200 for the constant predictor (mu = 1000 here), less for the
  // linear one (mu = 200).
  const BounceResult heavy = run_bounce(elastic_bounce(1000), production_ratio,
                                        Scheme::explicit_staggered, energy_bounces);
  const BounceResult linear =
      run_bounce(elastic_bounce(200), production_ratio, Scheme::explicit_staggered, energy_bounces,
                 false, Predictor::linear);
  if (r0 == 0)
    std::printf("  n = %lld: explicit/constant, mass ratio 1000: %.3e; explicit/linear, mass ratio "
                "200: %.3e\n",
                production_ratio, heavy.max_drift, linear.max_drift);
  EXPECT_EQ(heavy.bounces, energy_bounces);
  EXPECT_LT(heavy.max_drift, 0.01);
  EXPECT_LT(linear.max_drift, 0.01);
}

TEST(CouplingConvergence, ReboundAndDeflectionConvergeAsTheRatioFalls)
{
  // A sphere (e = 0.5) hits a plate of 20 times its mass; the reference is the iterated scheme
  // at n = 1. The explicit scheme with the constant predictor converges at first order in n
  // (error ratio ~2 per halving), the iterated one faster. Deflections are sampled every 32 DEM
  // steps (a window end for every n here) up to the same time, 40 ms (fall 32 ms, contact 2 ms,
  // then a plate period of free vibration; the sphere is in flight), the same for all n.
  BounceSetup b;
  b.e = 0.5, b.mu = 0.0;
  b.drop = 0.005;
  b.mass_ratio = 20;
  b.sample_steps = 32;
  b.run_until = 0.040;
  const BounceResult ref = run_bounce(b, 1, Scheme::iterated, 1);
  ASSERT_EQ(ref.rebound.size(), 1u);
  const int r0 = rank_of(MPI_COMM_WORLD);
  if (r0 == 0)
    std::printf(
        "convergence (reference n = 1 iterated: rebound %.6f m/s, max deflection %.6e m):\n"
        "      n   rebound error: explicit  iterated   deflection error: explicit  iterated\n",
        ref.rebound[0], ref.max_sampled_deflection);
  std::vector<double> e_explicit, e_iterated, d_iterated;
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
    if (r0 == 0)
      std::printf("  %5lld   %22.3e  %8.3e   %25.3e  %8.3e\n", n, ex, ei, dx, di);
    e_explicit.push_back(ex), e_iterated.push_back(ei), d_iterated.push_back(di);
    EXPECT_LT(dx, 0.01) << "n = " << n; // max deflection within 1 % up to n = 32
    EXPECT_LT(di, 0.01) << "n = " << n;
  }
  for (std::size_t k = 1; k < e_explicit.size(); ++k)
  {
    const int n = 2 << k;
    const double order_explicit = std::log2(e_explicit[k] / e_explicit[k - 1]);
    const double order_iterated = std::log2(e_iterated[k] / e_iterated[k - 1]);
    EXPECT_GT(order_explicit, 0.7) << "explicit, n = " << n; // first order
    EXPECT_LT(order_explicit, 1.5) << "explicit, n = " << n;
    EXPECT_GT(order_iterated, 1.5) << "iterated, n = " << n; // about second order
    EXPECT_GT(d_iterated[k], d_iterated[k - 1]) << "iterated deflection, n = " << n;
  }
  EXPECT_LT(e_explicit.front(), 0.005); // n = 2: rebound within 0.5 % of the reference
}
