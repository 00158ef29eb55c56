// Parallel bonds (Potyondy & Cundall 2004; EDEM Hertz-Mindlin with
// bonding). BondUnit.*: the kernel's increments, frame rotation and strength criterion against
// hand-computed values (label unit). BondVerification.*: bonds in the solver against analytic
// results: tension and shear breakage at sigma_c A and tau_c A, an Euler-Bernoulli cantilever, and
// a potato clump bonded to soil (label verification).
#include "test_util.h"

#include "dem/bodies.h"
#include "dem/bonds.h"
#include "dem/rigid_body.h"

#include <cmath>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

namespace
{
/// Paper 2, Table 3: bond parameters between soil particles.
BondClass table3(const std::string& name = "soil_soil")
{
  BondClass c;
  c.name = name;
  c.normal_stiffness = 1.7e8; // [N/m^3]
  c.shear_stiffness = 9e7;    // [N/m^3]
  c.normal_strength = 45000;  // [Pa]
  c.shear_strength = 6000;    // [Pa]
  c.radius_multiplier = 1.0;
  return c;
}

BondParameters one_class(const BondClass& c, int n_materials, double formation_gap)
{
  BondParameters bp;
  bp.classes = {c};
  bp.set_materials(n_materials);
  for (int i = 0; i < n_materials; ++i)
    for (int j = i; j < n_materials; ++j)
      bp.set_class(i, j, 0);
  bp.formation_gap = formation_gap;
  return bp;
}

Vec3 slot3(const double* s, int k)
{
  return {s[k], s[k + 1], s[k + 2]};
}

void expect_vec_near(const Vec3& a, const Vec3& b, double tol, const char* what)
{
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(a[k], b[k], tol) << what << " component " << k;
}

constexpr double soil_E = 2.0 * 4.62e5 * (1.0 + 0.3); // Paper 2 Table 1: E = 2 G (1 + nu) [Pa]
constexpr double soil_nu = 0.3;
/// Density that makes a 5 mm sphere so heavy that a bond cannot change its speed noticeably: the
/// "prescribed constant speed" of the breakage tests (checked in the tests) [kg/m^3].
constexpr double heavy_density = 1e12;
} // namespace

// ------------------------------------------------------------------------------------------------
TEST(BondUnit, IncrementsMatchHandComputedValues)
{
  const BondClass c = table3();
  const BondParameters bp = one_class(c, 1, 1e-3);
  const double Ra = 5e-3, Rb = 4e-3, dt = 1e-5;
  // R_B = lambda min(R_a, R_b), A = pi R_B^2, J = pi R_B^4 / 2.
  const double RB = c.radius_multiplier * Rb, A = pi * RB * RB, J = 0.5 * pi * RB * RB * RB * RB;
  const BondSection g = bond_section(c, Ra, Rb);
  EXPECT_DOUBLE_EQ(g.R_B, RB);
  EXPECT_DOUBLE_EQ(g.A, A);
  EXPECT_DOUBLE_EQ(g.J, J);

  double s[bond_slot::count];
  form_bond(s, {1, 0, 0});
  EXPECT_EQ(s[bond_slot::state], bond_intact);

  // Step 1: n = x, prescribed relative velocity and relative rotation, no spin of the pair.
  BondKinematics k;
  k.n = {1, 0, 0};
  k.v_rel = {0.01, -0.02, 0.03};
  k.w_rel = {0.5, -1.0, 2.0};
  k.R_a = Ra, k.R_b = Rb;
  BondResult r = advance_bond(bp, 0, k, dt, s);
  ASSERT_EQ(r.outcome, BondResult::Outcome::intact);
  // dF_n = -v_n S_n A dt, dF_t = -v_t S_t A dt, dM_n = -w_n S_t J dt, dM_t = -w_t S_n J/2 dt.
  const double Fn1 = -0.01 * c.normal_stiffness * A * dt;
  const Vec3 Ft1 = -(c.shear_stiffness * A * dt) * Vec3{0, -0.02, 0.03};
  const double Mn1 = -0.5 * c.shear_stiffness * J * dt;
  const Vec3 Mt1 = -(c.normal_stiffness * 0.5 * J * dt) * Vec3{0, -1.0, 2.0};
  const double tolF = 1e-12 * std::abs(Fn1), tolM = 1e-12 * std::abs(Mn1);
  EXPECT_NEAR(s[bond_slot::F_n], Fn1, tolF);
  expect_vec_near(slot3(s, bond_slot::F_t), Ft1, tolF, "F_t");
  EXPECT_NEAR(s[bond_slot::M_n], Mn1, tolM);
  expect_vec_near(slot3(s, bond_slot::M_t), Mt1, tolM, "M_t");
  // Loads on a are the opposite of those on b.
  expect_vec_near(r.force_on_a, -(Fn1 * k.n + Ft1), tolF, "force on a");
  expect_vec_near(r.moment_on_a, -(Mn1 * k.n + Mt1), tolM, "moment on a");

  // Step 2: the bond axis turned by +90 deg about z (x -> y), no relative motion: the shear force
  // and bending moment turn with it, (x, y, z) -> (-y, x, z); the scalars stay.
  const auto turn_z = [](const Vec3& v) { return Vec3{-v.y, v.x, v.z}; };
  k.n = {0, 1, 0};
  k.v_rel = {};
  k.w_rel = {};
  r = advance_bond(bp, 0, k, dt, s);
  ASSERT_EQ(r.outcome, BondResult::Outcome::intact);
  EXPECT_NEAR(s[bond_slot::F_n], Fn1, tolF);
  EXPECT_NEAR(s[bond_slot::M_n], Mn1, tolM);
  expect_vec_near(slot3(s, bond_slot::F_t), turn_z(Ft1), tolF, "F_t turned");
  expect_vec_near(slot3(s, bond_slot::M_t), turn_z(Mt1), tolM, "M_t turned");
  expect_vec_near(slot3(s, bond_slot::normal), k.n, 1e-15, "frame normal");

  // Step 3: the pair spins about its axis y at Omega (w_mean . n = Omega): the bond frame twists by
  // phi = Omega dt about y; a right-handed turn about y maps (x, z) to (x cos + z sin, z cos - x
  // sin).
  const double Omega = 300.0, phi = Omega * dt;
  k.w_mean = {0, Omega, 0};
  r = advance_bond(bp, 0, k, dt, s);
  ASSERT_EQ(r.outcome, BondResult::Outcome::intact);
  const auto turn_y = [&](const Vec3& v)
  {
    return Vec3{v.x * std::cos(phi) + v.z * std::sin(phi), v.y,
                v.z * std::cos(phi) - v.x * std::sin(phi)};
  };
  expect_vec_near(slot3(s, bond_slot::F_t), turn_y(turn_z(Ft1)), tolF, "F_t twisted");
  expect_vec_near(slot3(s, bond_slot::M_t), turn_y(turn_z(Mt1)), tolM, "M_t twisted");
  EXPECT_NEAR(s[bond_slot::F_n], Fn1, tolF);
}

TEST(BondUnit, RigidlyRotatingPairKeepsItsLoads)
{
  // A preloaded bond whose pair orbits rigidly about z (n turns by Omega dt per step; no relative
  // velocity at the bond centre, no relative rotation): after N steps the shear force is the
  // initial one turned by N Omega dt, to round-off; its length is kept.
  const BondClass c = table3();
  const BondParameters bp = one_class(c, 1, 1e-3);
  const double R = 5e-3, dt = 1e-5, Omega = 50.0, F0 = 0.1;
  double s[bond_slot::count];
  form_bond(s, {1, 0, 0});
  s[bond_slot::F_t + 1] = F0; // along +y
  BondKinematics k;
  k.R_a = k.R_b = R;
  k.w_mean = {0, 0, Omega}; // perpendicular to n: no twist
  const int N = 2000;
  for (int step = 1; step <= N; ++step)
  {
    const double th = Omega * dt * step;
    k.n = {std::cos(th), std::sin(th), 0};
    ASSERT_EQ(advance_bond(bp, 0, k, dt, s).outcome, BondResult::Outcome::intact);
  }
  const double th = Omega * dt * N;
  expect_vec_near(slot3(s, bond_slot::F_t), F0 * Vec3{-std::sin(th), std::cos(th), 0}, 1e-12,
                  "orbiting F_t");
  EXPECT_NEAR(norm(slot3(s, bond_slot::F_t)), F0, 1e-13);
}

TEST(BondUnit, StrengthCriterionAndSeparationLimit)
{
  const BondClass c = table3();
  const BondParameters bp = one_class(c, 1, 0.5e-3);
  const double R = 5e-3;
  const BondSection g = bond_section(c, R, R);
  // sigma = -F_n/A + 2|M_t| R_B/J, tau = |F_t|/A + |M_n| R_B/J (tension positive).
  double s[bond_slot::count];
  form_bond(s, {0, 0, 1});
  s[bond_slot::F_n] = -0.25 * c.normal_strength * g.A;             // tension: sigma 0.25 sigma_c
  s[bond_slot::M_t] = 0.5 * 0.5 * c.normal_strength * g.J / g.R_B; // bending: + 0.5 sigma_c
  s[bond_slot::F_t + 1] = 0.3 * c.shear_strength * g.A;            // shear: tau 0.3 tau_c
  s[bond_slot::M_n] = -0.4 * c.shear_strength * g.J / g.R_B;       // twist: + 0.4 tau_c
  const BondStress st = bond_stress(s, g);
  EXPECT_NEAR(st.sigma / c.normal_strength, 0.75, 1e-14);
  EXPECT_NEAR(st.tau / c.shear_strength, 0.7, 1e-14);

  // One step of pure stretching that takes the tensile stress over sigma_c breaks the bond.
  BondKinematics k;
  k.n = {0, 0, 1};
  k.R_a = k.R_b = R;
  const double dt = 1e-5;
  const double dsigma = 0.3 * c.normal_strength;        // > 0.25 sigma_c of headroom
  k.v_rel = {0, 0, dsigma / (c.normal_stiffness * dt)}; // v_n S_n dt = dsigma
  double s2[bond_slot::count];
  std::copy(s, s + bond_slot::count, s2);
  const BondResult r = advance_bond(bp, 0, k, dt, s2);
  EXPECT_EQ(r.outcome, BondResult::Outcome::broken_stress);
  EXPECT_EQ(s2[bond_slot::state], bond_broken);
  EXPECT_EQ(norm(r.force_on_a), 0.0);
  // A smaller stretch (0.2 sigma_c) keeps it.
  k.v_rel = {0, 0, 0.2 * c.normal_strength / (c.normal_stiffness * dt)};
  std::copy(s, s + bond_slot::count, s2);
  EXPECT_EQ(advance_bond(bp, 0, k, dt, s2).outcome, BondResult::Outcome::intact);
  // Beyond the largest gap an intact bond can have, it breaks by separation.
  k.v_rel = {};
  k.gap = bp.max_intact_gap(0, R, R) * (1.0 + 1e-9);
  std::copy(s, s + bond_slot::count, s2);
  EXPECT_EQ(advance_bond(bp, 0, k, dt, s2).outcome, BondResult::Outcome::broken_separation);
  // max_intact_gap = formation gap + sigma_c / S_n; the list reach covers it.
  EXPECT_DOUBLE_EQ(bp.max_intact_gap(0, R, R), 0.5e-3 + c.normal_strength / c.normal_stiffness);
  EXPECT_GE(bp.reach(R), bp.max_intact_gap(0, R, R));
}

// ------------------------------------------------------------------------------------------------
namespace
{
/// Two heavy soil spheres (R = 5 mm, gap 0.2 mm) bonded with Paper 2's Table 3 values and pulled
/// apart at constant relative speed `v_rel` along `direction` (x: tension, y: shear). Returns the
/// largest |load| the intact bond carried (normal or shear force) and the breaking time.
struct PullResult
{
  double max_force = 0, t_break = -1, max_sigma = 0, v_change = 0;
  BondCounts counts;
  long rebuilds = 0;
};
PullResult pull_apart(const Vec3& direction, double v_rel, bool shear)
{
  System s;
  const int soil = s.material("soil", soil_E, soil_nu, heavy_density);
  s.interaction(soil, soil, 0.13, 0.56);
  s.params.time_step = 1e-5;
  s.params.skin = 2e-5; // small: the list is rebuilt while the bond is stretched beyond contact
  s.params.bonds = one_class(table3(), 1, 0.5e-3); // Paper 2: 0.5 mm formation threshold
  const double R = 5e-3, gap = 0.2e-3;
  const Vec3 v = 0.5 * v_rel * direction;
  s.sphere(1, soil, R, {-(R + 0.5 * gap), 0, 0}, -v);
  s.sphere(2, soil, R, {R + 0.5 * gap, 0, 0}, v);
  auto solver = s.build();
  EXPECT_EQ(solver->form_bonds()[0], 1);
  const BondSection g = bond_section(table3(), R, R);
  PullResult out;
  const long rebuilds0 = solver->rebuilds();
  for (int step = 0; step < 100000; ++step)
  {
    solver->step();
    const auto b = solver->local_bonds();
    EXPECT_EQ(b.size(), 1u) << "the bonded pair stays listed";
    if (b.empty())
      break;
    if (b[0].state != bond_intact)
    {
      out.t_break = solver->time();
      break;
    }
    out.max_force = std::max(out.max_force, shear ? norm(b[0].F_t) : -b[0].F_n);
    double sh[bond_slot::count] = {};
    sh[bond_slot::F_n] = b[0].F_n;
    out.max_sigma = std::max(out.max_sigma, bond_stress(sh, g).sigma);
  }
  out.v_change = norm(solver->particles().v[1] - v) / norm(v);
  out.counts = solver->bond_counts();
  out.rebuilds = solver->rebuilds() - rebuilds0;
  return out;
}
} // namespace

TEST(BondVerification, TensionBreaksAtCriticalNormalForce)
{
  // Pure tension: F_n = -S_n A v t, the bond breaks when -F_n / A first exceeds sigma_c, i.e. at
  // F = sigma_c A after t = sigma_c / (S_n v).
  const BondClass c = table3();
  const double R = 5e-3, v = 0.01;
  const PullResult r = pull_apart({1, 0, 0}, v, false);
  const double F_c = c.normal_strength * pi * R * R;
  const double t_c = c.normal_strength / (c.normal_stiffness * v);
  std::printf("tension: F_max / (sigma_c A) = %.6f, t_break / t_c = %.6f, rebuilds %ld\n",
              r.max_force / F_c, r.t_break / t_c, r.rebuilds);
  EXPECT_LT(r.v_change, 1e-4) << "constant speed";
  EXPECT_LE(r.max_force, F_c);
  EXPECT_NEAR(r.max_force / F_c, 1.0, 0.01);
  EXPECT_NEAR(r.t_break / t_c, 1.0, 0.01);
  EXPECT_GT(r.rebuilds, 3) << "the bond survived neighbour-list rebuilds beyond contact range";
  EXPECT_EQ(r.counts.formed[0], 1);
  EXPECT_EQ(r.counts.intact[0], 0);
  EXPECT_EQ(r.counts.broken[0], 1);
}

TEST(BondVerification, ShearBreaksAtCriticalShearForce)
{
  // Pure shear (the spheres slide past each other): |F_t| = S_t A v t, the bond breaks at
  // |F_t| = tau_c A after t = tau_c / (S_t v); the tension from the slight stretch stays far below
  // sigma_c (so it is the shear criterion that breaks it).
  const BondClass c = table3();
  const double R = 5e-3, v = 0.002; // slower than in tension: the shear force grows faster per m
  const PullResult r = pull_apart({0, 1, 0}, v, true);
  const double F_c = c.shear_strength * pi * R * R;
  const double t_c = c.shear_strength / (c.shear_stiffness * v);
  std::printf("shear: F_max / (tau_c A) = %.6f, t_break / t_c = %.6f, max sigma / sigma_c = %.2e\n",
              r.max_force / F_c, r.t_break / t_c, r.max_sigma / c.normal_strength);
  EXPECT_LT(r.v_change, 1e-4) << "constant speed";
  EXPECT_LE(r.max_force, F_c);
  EXPECT_NEAR(r.max_force / F_c, 1.0, 0.01);
  EXPECT_NEAR(r.t_break / t_c, 1.0, 0.01);
  EXPECT_LT(r.max_sigma, 0.01 * c.normal_strength);
  EXPECT_EQ(r.counts.broken[0], 1);
}

TEST(BondVerification, CantileverDeflectsAsEulerBernoulli)
{
  // A straight chain of n + 1 spheres (R, gap g between neighbours, bond length L_b = 2R + g),
  // bonded neighbour to neighbour; sphere 0 clamped (infinite mass and inertia), a heavy tip sphere
  // n loaded by gravity. Each bond is a beam segment of length L_b with bending stiffness
  // (moment per relative rotation) S_n I, I = pi R_B^4 / 4 = J / 2, i.e. E_b I / L_b = S_n I:
  //   E_b = S_n L_b,  and the tip deflection  delta = F L^3 / (3 E_b I),  L = n L_b.
  // The light chain spheres' own weights P_k at a_k = k L_b add P_k a_k^2 (3L - a_k) / (6 E_b I).
  // The discrete chain differs from Euler-Bernoulli by -1/(4 n^2) (curvature lumped at the bonds)
  // and by its shear compliance n F / (S_t A): +3 S_n I / (S_t A n^2 L_b^2) relative.
  // Undamped, the tip oscillates about the static deflection; in the dominant (tip-mass) mode the
  // midpoint of its extremes is the static value. Tolerance 2 %.
  const BondClass c = table3("beam");
  const int n = 8;
  const double R = 5e-3, gap = 1e-4, L_b = 2 * R + gap, L = n * L_b;
  System s;
  const double rho_chain = 100, rho_tip = 1.2e4; // [kg/m^3]
  const int chain = s.material("chain", soil_E, soil_nu, rho_chain);
  const int tip = s.material("tip", soil_E, soil_nu, rho_tip);
  s.interaction(chain, chain, 0.5, 0.5);
  s.interaction(chain, tip, 0.5, 0.5);
  s.interaction(tip, tip, 0.5, 0.5);
  s.params.bonds =
      one_class(c, 2, 2 * gap); // bonds neighbours only (next ones are 2R + 2 L_b - 2R away)
  const double g = 0.05;        // small load: deflection ~ 1e-3 L, bond stress << strength
  s.params.gravity = {0, 0, -g};
  s.params.time_step = 0.25 * bond_stable_time_step(c, R, s.mass(chain, R));
  s.params.skin = 1e-3;
  for (int k = 0; k <= n; ++k)
    s.sphere(k + 1, k == n ? tip : chain, R, {k * L_b, 0, 0});
  s.particles.inv_mass[0] = 0.0; // the clamp
  s.particles.inv_inertia[0] = 0.0;
  auto solver = s.build();
  ASSERT_EQ(solver->form_bonds()[0], n);

  const BondSection sec = bond_section(c, R, R);
  const double I = 0.5 * sec.J, E_b = c.normal_stiffness * L_b, EI = E_b * I;
  const double m_tip = s.mass(tip, R), m_chain = s.mass(chain, R);
  double delta_eb = m_tip * g * L * L * L / (3 * EI);
  for (int k = 1; k < n; ++k)
  {
    const double a = k * L_b;
    delta_eb += m_chain * g * a * a * (3 * L - a) / (6 * EI);
  }
  // Dominant mode: tip mass + 33/140 of the chain mass (Rayleigh) on the tip stiffness 3 EI / L^3.
  const double period =
      2 * pi * std::sqrt((m_tip + 33.0 / 140.0 * (n - 1) * m_chain) / (3 * EI / (L * L * L)));
  const long steps = std::lround(1.25 * period / s.params.time_step);
  const ParticleStore& p = solver->particles();
  const double z0 = p.x[p.n_owned - 1].z;
  double z_min = 0, z_max = 0;
  for (long k = 0; k < steps; ++k)
  {
    solver->step();
    const double dz = p.x[p.n_owned - 1].z - z0;
    z_min = std::min(z_min, dz), z_max = std::max(z_max, dz);
  }
  const double delta = -0.5 * (z_min + z_max);
  const double chain_correction =
      -1.0 / (4.0 * n * n) +
      3 * c.normal_stiffness * I / (c.shear_stiffness * sec.A * n * n * L_b * L_b);
  std::printf("cantilever: n = %d, dt = %.3g s, %ld steps, delta = %.6e m, Euler-Bernoulli %.6e m, "
              "ratio %.5f (discrete-chain expectation %.5f)\n",
              n, s.params.time_step, steps, delta, delta_eb, delta / delta_eb,
              1 + chain_correction);
  EXPECT_NEAR(delta / delta_eb, 1.0, 0.02);
  EXPECT_EQ(solver->bond_counts().intact[0], n) << "no bond broke";
}

TEST(BondVerification, PotatoClumpBondedToSoilFeelsTheBondForce)
{
  // A two-sphere potato clump bonded to a soil sphere that is pulled away: the bond is of the
  // potato-soil class (chosen from the two materials), and its force on the member sphere is summed
  // onto the clump like a contact force: F_clump = -f_soil (no gravity, no other interaction).
  System s;
  const int potato = s.material("potato", 2 * 1.12e6 * 1.49, 0.49, 1120);
  const int soil = s.material("soil", soil_E, soil_nu, heavy_density);
  BondParameters bp;
  bp.classes = {table3("soil_soil"), table3("potato_soil")};
  bp.classes[1].normal_strength = 2 * bp.classes[0].normal_strength; // tell the classes apart
  bp.set_materials(2);
  bp.set_class(soil, soil, 0);
  bp.set_class(potato, soil, 1);
  bp.formation_gap = 0.5e-3;
  s.params.bonds = bp;
  s.params.time_step = 1e-5;
  const double r_m = 0.02, off = 0.01, R = 5e-3, gap = 0.2e-3, v = 0.01;
  const ClumpShape shape = clump_mass_properties({{-off, 0, 0}, {off, 0, 0}}, {r_m, r_m}, 1120);
  BodyStore bodies;
  bodies.push_back(1, shape.mass, shape.inertia, shape.centre_of_mass, {}, shape.orientation, {});
  ParticleStore members;
  for (int k = 0; k < 2; ++k)
  {
    members.push_back_sphere(k + 1, potato, r_m, shape.mass,
                             shape.centre_of_mass + shape.orientation.rotate(shape.offsets[k]), {},
                             {});
    members.clump.back() = 1;
    members.body_offset.back() = shape.offsets[k];
  }
  members.n_owned = members.size();
  s.sphere(10, soil, R, {off + r_m + gap + R, 0, 0}, {v, 0, 0});
  std::vector<InteractionProperties> ip(4, {0.5, 0.5, 0.0});
  DemSolver solver(MPI_COMM_WORLD, s.params, s.domain,
                   MaterialTable(s.materials, ip, RestitutionMapping::exact), {});
  solver.add_particles(s.particles);
  solver.add_clumps(bodies, members);
  solver.setup();
  const auto formed = solver.form_bonds();
  EXPECT_EQ(formed[0], 0);
  EXPECT_EQ(formed[1], 1) << "one potato-soil bond (member 2 - soil)";
  double max_rel = 0;
  for (int k = 0; k < 500; ++k)
  {
    solver.step();
    const ParticleStore& p = solver.particles();
    const std::int64_t is = find_owned(p, 10);
    const Vec3 f_soil = p.f[is];
    ASSERT_GT(norm(f_soil), 0.0);
    max_rel = std::max(max_rel, norm(solver.bodies().F[0] + f_soil) / norm(f_soil));
  }
  EXPECT_LT(max_rel, 1e-12) << "the clump receives the bond force";
  EXPECT_GT(norm(solver.bodies().V[0]), 0.0) << "and moves";
  const BondCounts bc = solver.bond_counts();
  EXPECT_EQ(bc.intact[1], 1);
  EXPECT_EQ(bc.names[1], "potato_soil");
}

TEST(BondVerification, BrokenBondIsNotReformedUnlessAsked)
{
  // A bond is broken in tension, the spheres drift far beyond the neighbour range (the pair leaves
  // the list; its broken state is kept as a dormant record through the rebuilds) and come back
  // within the formation gap: form_bonds() does not bond them again, form_bonds(true) does.
  System s;
  const int soil = s.material("soil", soil_E, soil_nu, heavy_density);
  s.interaction(soil, soil, 0.13, 0.56);
  s.params.time_step = 1e-4;
  s.params.skin = 1e-4;
  s.domain = {{-0.05, -0.05, -0.05}, {0.05, 0.05, 0.05}, {false, false, false}};
  s.params.bonds = one_class(table3(), 1, 0.5e-3);
  const double R = 5e-3, gap = 0.2e-3, v = 0.05;
  s.sphere(1, soil, R, {-(R + 0.5 * gap), 0, 0}, {-v, 0, 0});
  s.sphere(2, soil, R, {R + 0.5 * gap, 0, 0}, {v, 0, 0});
  auto solver = s.build();
  ASSERT_EQ(solver->form_bonds()[0], 1);
  const BondParameters& bp = solver->parameters().bonds;
  auto surface_gap = [&]
  {
    const ParticleStore& p = solver->particles();
    return norm(p.x[1] - p.x[0]) - 2 * R;
  };
  const double far = bp.reach(R) + 10 * s.params.skin; // beyond any list reach
  while (surface_gap() < far)
    solver->step();
  EXPECT_EQ(solver->bond_counts().broken[0], 1);
  EXPECT_TRUE(solver->local_bonds().empty()) << "the pair has left the neighbour list";
  const long rebuilds = solver->rebuilds();
  for (auto& vel : solver->particles().v)
    vel = -1.0 * vel; // come back
  while (surface_gap() > gap)
    solver->step();
  EXPECT_GT(solver->rebuilds(), rebuilds);
  for (auto& vel : solver->particles().v)
    vel = {};
  EXPECT_EQ(solver->form_bonds()[0], 0) << "a broken bond is not re-formed";
  EXPECT_EQ(solver->bond_counts().intact[0], 0);
  EXPECT_EQ(solver->form_bonds(true)[0], 1) << "unless asked";
  const BondCounts c = solver->bond_counts();
  EXPECT_EQ(c.formed[0], 2);
  EXPECT_EQ(c.intact[0], 1);
  EXPECT_EQ(c.broken[0], 1);
}

TEST(BondVerification, DormantRecordOfAPartnerThatLeftIsPruned)
{
  // Issue 17 (memory stays flat): a bond broken in tension; one sphere drifts slowly, the other
  // leaves the box through a non-periodic face. While both are in the run, the broken bond is kept
  // as a dormant record by each member (it must be, or the pair could bond again); once one has
  // left, its record goes with it and the other's at the same rebuild: nothing accumulates when
  // bonded soil leaves the domain.
  System s;
  const int soil = s.material("soil", soil_E, soil_nu, heavy_density);
  s.interaction(soil, soil, 0.13, 0.56);
  s.params.time_step = 1e-4;
  s.params.skin = 1e-4;
  s.domain = {{-0.05, -0.05, -0.05}, {0.05, 0.05, 0.05}, {false, false, false}};
  s.params.bonds = one_class(table3(), 1, 0.5e-3);
  const double R = 5e-3, gap = 0.2e-3;
  s.sphere(1, soil, R, {-(R + 0.5 * gap), 0, 0}, {-0.01, 0, 0});
  s.sphere(2, soil, R, {R + 0.5 * gap, 0, 0}, {1.0, 0, 0});
  auto solver = s.build();
  ASSERT_EQ(solver->form_bonds()[0], 1);
  const double far = solver->parameters().bonds.reach(R) + 10 * s.params.skin;
  auto surface_gap = [&]
  {
    const ParticleStore& p = solver->particles();
    return norm(p.x[1] - p.x[0]) - 2 * R;
  };
  while (surface_gap() < far)
    solver->step();
  const long rebuilds = solver->rebuilds();
  while (solver->rebuilds() == rebuilds) // the list without the pair
    solver->step();
  EXPECT_EQ(solver->bond_counts().broken[0], 1);
  EXPECT_TRUE(solver->local_bonds().empty());
  EXPECT_EQ(solver->dormant_bond_records(), 2u) << "the broken bond is remembered by both members";
  while (solver->dropped() == 0 && solver->step_count() < 100000)
    solver->step();
  ASSERT_EQ(solver->dropped(), 1) << "sphere 2 has left through the +x face";
  EXPECT_EQ(solver->particles().n_owned, 1u);
  EXPECT_EQ(solver->dormant_bond_records(), 0u) << "the record of a partner that left is pruned";
}
