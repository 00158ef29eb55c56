// Chung & Ooi (2011), Granular Matter 13:643–656, benchmark tests 1–8 at the particle impact
// level. Expected values are computed here from Hertz theory and rigid-body impulse theory; each
// test states its tolerance. Material data of the benchmark (as in the Yade and Kratos
// reimplementations); definitions used: v is the relative normal approach speed, R* and m* the
// effective radius and mass, E* = (sum (1-nu^2)/E)^-1.
#include "test_util.h"

#include "dem/restitution.h"

#include <cmath>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

namespace
{
struct ImpactRecord
{
  double max_overlap = 0, max_force = 0, contact_time = 0;
  Vec3 v1, w1, v2, w2; // velocities after the contact
  Vec3 n_first, n_last; // pairs: line of centres at first and last touching step
};

/// Runs until the bodies have touched and separated again (or max_steps).
ImpactRecord run_impact(DemSolver& s, bool pair, long max_steps)
{
  ImpactRecord r;
  bool touched = false;
  const auto& p = s.particles();
  for (long k = 0; k < max_steps; ++k)
  {
    s.step();
    double overlap;
    if (pair)
    {
      overlap = p.radius[0] + p.radius[1] - norm(p.x[1] - p.x[0]);
      if (overlap > 0)
      {
        r.n_last = normalized(p.x[1] - p.x[0]);
        if (!touched)
          r.n_first = r.n_last;
      }
    }
    else
    {
      const auto& plane = std::get<PlaneGeometry>(s.walls()[0].geometry());
      overlap = p.radius[0] - dot(p.x[0] - plane.point, plane.normal);
    }
    if (overlap > 0)
    {
      touched = true;
      r.contact_time += s.parameters().time_step;
      r.max_overlap = std::max(r.max_overlap, overlap);
      r.max_force = std::max(r.max_force, norm(p.f[0]));
    }
    else if (touched)
      break;
  }
  r.v1 = p.v[0], r.w1 = p.w[0];
  if (pair)
    r.v2 = p.v[1], r.w2 = p.w[1];
  return r;
}

struct HertzPrediction
{
  double d_max, f_max, t_c;
};
/// d_max = (15 m* v^2 / (16 E* sqrt R*))^(2/5); F_max = 4/3 E* sqrt(R*) d_max^(3/2);
/// t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5) (Hertz 1882; Johnson 1985, ch. 11).
HertzPrediction hertz(double E_star, double R_star, double m_star, double v)
{
  HertzPrediction h;
  h.d_max = std::pow(15.0 * m_star * v * v / (16.0 * E_star * std::sqrt(R_star)), 0.4);
  h.f_max = 4.0 / 3.0 * E_star * std::sqrt(R_star) * std::pow(h.d_max, 1.5);
  h.t_c = 2.87 * std::pow(m_star * m_star / (R_star * E_star * E_star * v), 0.2);
  return h;
}

/// Time step: 1/2000 of the Hertz contact time.
double dt_for(const HertzPrediction& h) { return h.t_c / 2000.0; }

void sphere_sphere_elastic(double E, double nu, double rho)
{
  const double R = 0.01, v = 10.0; // each sphere at 10 m/s towards the other
  System s;
  const int m = s.material("m", E, nu, rho);
  s.interaction(m, m, 1.0, 0.0);
  const double m_star = s.mass(m, R) / 2, R_star = R / 2;
  const HertzPrediction h = hertz(e_star(s.materials[m], s.materials[m]), R_star, m_star, 2 * v);
  s.params.time_step = dt_for(h);
  s.params.skin = 1e-4;
  s.domain = {{-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}, {false, false, false}};
  const double gap = 0.5 * v * s.params.time_step;
  s.sphere(1, m, R, {-R - gap, 0, 0}, {v, 0, 0});
  s.sphere(2, m, R, {R + gap, 0, 0}, {-v, 0, 0});
  auto solver = s.build();
  const ImpactRecord r = run_impact(*solver, true, 100000);
  EXPECT_NEAR(r.max_overlap / h.d_max, 1.0, 5e-3) << "peak overlap vs Hertz (0.5 %)";
  EXPECT_NEAR(r.max_force / h.f_max, 1.0, 5e-3) << "peak force vs Hertz (0.5 %)";
  EXPECT_NEAR(r.contact_time / h.t_c, 1.0, 1e-2) << "contact duration vs Hertz (1 %)";
  EXPECT_NEAR(-r.v1.x / v, 1.0, 1e-4) << "rebound speed = impact speed for e = 1 (0.01 %)";
  EXPECT_NEAR(r.v2.x / v, 1.0, 1e-4);
}

void sphere_plane_elastic(double E, double nu, double rho)
{
  const double R = 0.1, v = 0.2;
  System s;
  const int m = s.material("m", E, nu, rho);
  const int w = s.rigid();
  s.interaction(m, w, 1.0, 0.0);
  const HertzPrediction h = hertz(e_star(s.materials[m], s.materials[w]), R, s.mass(m, R), v);
  s.params.time_step = dt_for(h);
  s.params.skin = 1e-4;
  s.walls.emplace_back("plane", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, w, Kinematics{});
  s.sphere(1, m, R, {0, 0, R + v * s.params.time_step}, {0, 0, -v});
  auto solver = s.build();
  const ImpactRecord r = run_impact(*solver, false, 100000);
  EXPECT_NEAR(r.max_overlap / h.d_max, 1.0, 5e-3) << "peak overlap vs Hertz (0.5 %)";
  EXPECT_NEAR(r.max_force / h.f_max, 1.0, 5e-3) << "peak force vs Hertz (0.5 %)";
  EXPECT_NEAR(r.contact_time / h.t_c, 1.0, 1e-2) << "contact duration vs Hertz (1 %)";
  EXPECT_NEAR(r.v1.z / v, 1.0, 1e-4) << "rebound speed = impact speed (0.01 %)";
}
} // namespace

TEST(ChungOoi, Test1ElasticSphereSphereGlass) { sphere_sphere_elastic(48e9, 0.20, 2800); }
TEST(ChungOoi, Test1ElasticSphereSphereLimestone) { sphere_sphere_elastic(20e9, 0.25, 2500); }
TEST(ChungOoi, Test2ElasticSpherePlaneAluminium) { sphere_plane_elastic(70e9, 0.33, 2700); }
TEST(ChungOoi, Test2ElasticSpherePlaneMagnesium) { sphere_plane_elastic(40e9, 0.35, 1800); }

// Test 3: output restitution vs input restitution, sphere onto a rigid plane.
namespace
{
double rebound_restitution(double E, double nu, double rho, double e, RestitutionMapping map,
                           bool limit_normal_force = true)
{
  const double R = 2.5e-3, v = 3.9;
  System s;
  s.mapping = map;
  s.params.contact.limit_normal_force = limit_normal_force;
  const int m = s.material("m", E, nu, rho);
  const int w = s.rigid();
  s.interaction(m, w, e, 0.0);
  const HertzPrediction h = hertz(e_star(s.materials[m], s.materials[w]), R, s.mass(m, R), v);
  s.params.time_step = dt_for(h);
  s.params.skin = 1e-5;
  s.domain = {{-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}, {false, false, false}};
  s.walls.emplace_back("plane", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, w, Kinematics{});
  s.sphere(1, m, R, {0, 0, R + v * s.params.time_step}, {0, 0, -v});
  auto solver = s.build();
  const ImpactRecord r = run_impact(*solver, false, 100000);
  return r.v1.z / v;
}
} // namespace

TEST(ChungOoi, Test3RestitutionExactMap)
{
  for (const auto& [E, nu, rho] : {std::tuple{380e9, 0.23, 4000.0}, std::tuple{100e9, 0.25, 7000.0}})
    for (double e : {0.1, 0.3, 0.5, 0.7, 0.9})
    {
      const double out = rebound_restitution(E, nu, rho, e, RestitutionMapping::exact);
      EXPECT_NEAR(out / e, 1.0, 1e-2) << "exact map: output e within 1 % of input, e = " << e;
    }
}

TEST(ChungOoi, Test3RestitutionEdemMapThorntonOffset)
{
  // With the no-tension clamp the EDEM beta(e) gives a higher rebound restitution for a Hertz
  // spring (cf. Thornton et al. 2013). The DEM reproduces the offset predicted by the contact ODE
  // (within 1 %), and the offset itself is reported.
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9})
  {
    const double out = rebound_restitution(380e9, 0.23, 4000, e, RestitutionMapping::edem);
    const double ode = hertz_restitution_from_beta(beta_edem(e), true);
    EXPECT_NEAR(out / ode, 1.0, 1e-2) << "e = " << e;
    std::printf("  EDEM map with Hertz: requested e = %.2f -> rebound e = %.4f (%+.2f %%)\n", e, out,
                100 * (out - e) / e);
  }
  EXPECT_GT(std::abs(hertz_restitution_from_beta(beta_edem(0.5), true) - 0.5), 0.01)
      << "the known offset exists";
}

TEST(ChungOoi, Test3RestitutionEdemMapWithTensionIsExact)
{
  // Without the clamp (LIGGGHTS' default, limitForce off) the Tsuji dashpot with the EDEM beta
  // reproduces the requested restitution for a Hertz spring (1 %), in the DEM as in the ODE.
  for (double e : {0.1, 0.5, 0.9})
  {
    EXPECT_NEAR(hertz_restitution_from_beta(beta_edem(e), false) / e, 1.0, 1e-3);
    const double out = rebound_restitution(380e9, 0.23, 4000, e, RestitutionMapping::edem, false);
    EXPECT_NEAR(out / e, 1.0, 1e-2) << "e = " << e;
  }
}

// Test 4: oblique impact on a rigid plane at 3.9 m/s, incidence theta from the normal.
// Gross sliding for tan(theta) > 3.5 mu (1 + e): then v_t'/v_t = 1 - mu (1+e) / tan(theta) and
// omega' = 5 mu (1 + e) v_n / (2 R) (rigid-body impulse theory; Maw, Barber & Fawcett 1976).
TEST(ChungOoi, Test4ObliqueImpact)
{
  const double R = 2.5e-3, V = 3.9, mu = 0.092, e = 0.98;
  const double theta_c = std::atan(3.5 * mu * (1 + e));
  EXPECT_NEAR(theta_c * 180 / pi, 32.5, 0.1);
  for (double deg : {5.0, 15.0, 25.0, 40.0, 50.0, 60.0, 70.0, 80.0})
  {
    const double th = deg * pi / 180;
    System s;
    const int m = s.material("alumina", 380e9, 0.23, 4000);
    const int w = s.rigid();
    s.interaction(m, w, e, mu);
    const double vn = V * std::cos(th), vt = V * std::sin(th);
    const HertzPrediction h = hertz(e_star(s.materials[m], s.materials[w]), R, s.mass(m, R), vn);
    s.params.time_step = dt_for(h);
    s.params.skin = 1e-5;
    s.domain = {{-0.05, -0.05, -0.05}, {0.05, 0.05, 0.05}, {false, false, false}};
    s.walls.emplace_back("plane", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, w, Kinematics{});
    s.sphere(1, m, R, {0, 0, R + vn * s.params.time_step}, {vt, 0, -vn});
    auto solver = s.build();
    const ImpactRecord r = run_impact(*solver, false, 100000);
    const double et = r.v1.x / vt;
    const double omega = std::abs(r.w1.y);
    const double et_slide = 1 - mu * (1 + e) / std::tan(th);
    const double omega_slide = 5 * mu * (1 + e) * vn / (2 * R);
    std::printf("  theta %4.1f deg: v_t'/v_t = %+.4f (sliding theory %+.4f), omega' = %8.2f rad/s "
                "(sliding theory %8.2f)\n",
                deg, et, et_slide, omega, omega_slide);
    if (th > theta_c + 5 * pi / 180)
    {
      EXPECT_NEAR(et, et_slide, 0.02) << "gross sliding: tangential restitution (2 %), " << deg;
      EXPECT_NEAR(omega / omega_slide, 1.0, 0.02) << "gross sliding: rebound spin (2 %), " << deg;
    }
    else if (th < theta_c - 5 * pi / 180)
    {
      // Sticking regime: less tangential impulse than sliding would take, and no more than an
      // elastic reversal of the tangential velocity (Kharaz et al. 2001 trends).
      EXPECT_GT(et, et_slide);
      EXPECT_GT(et, -1.0);
      EXPECT_LT(omega, omega_slide);
    }
  }
}

// Tests 5–8: constant normal velocity v_n = 0.2 m/s with tangential velocity or spin, R = 0.1 m,
// mu = 0.4, e = 0.5 (Al alloy). Sliding when psi = 3.5 mu (1+e) v_n / v_slip < 1, then
// sphere–plane: dv_t = mu (1+e) v_n, d omega = 5 mu (1+e) v_n / (2R);
// sphere–sphere (equal spheres, relative speeds): each dv_t = mu (1+e) v_n / 2,
// d omega = 5 mu (1+e) v_n / (4R).
namespace
{
constexpr double R58 = 0.1, vn58 = 0.2, mu58 = 0.4, e58 = 0.5;

ImpactRecord plane_case(const Vec3& v0, const Vec3& w0)
{
  System s;
  const int m = s.material("al", 70e9, 0.33, 2700);
  const int w = s.rigid();
  s.interaction(m, w, e58, mu58);
  const HertzPrediction h = hertz(e_star(s.materials[m], s.materials[w]), R58, s.mass(m, R58), vn58);
  s.params.time_step = dt_for(h);
  s.params.skin = 1e-4;
  s.walls.emplace_back("plane", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, w, Kinematics{});
  s.sphere(1, m, R58, {0, 0, R58 + vn58 * s.params.time_step}, v0, w0);
  auto solver = s.build();
  return run_impact(*solver, false, 200000);
}

ImpactRecord pair_case(double v_slip, double spin)
{
  System s;
  const int m = s.material("al", 70e9, 0.33, 2700);
  s.interaction(m, m, e58, mu58);
  const HertzPrediction h =
      hertz(e_star(s.materials[m], s.materials[m]), R58 / 2, s.mass(m, R58) / 2, vn58);
  s.params.time_step = dt_for(h);
  s.params.skin = 1e-4;
  const double gap = 0.5 * vn58 * s.params.time_step;
  // Sphere 1 moves up (+z) into sphere 2 with the relative normal speed and slides along x.
  s.sphere(1, m, R58, {0, 0, -R58 - gap}, {0.5 * v_slip, 0, 0.5 * vn58}, {0, spin, 0});
  s.sphere(2, m, R58, {0, 0, R58 + gap}, {-0.5 * v_slip, 0, -0.5 * vn58});
  auto solver = s.build();
  return run_impact(*solver, true, 200000);
}
} // namespace

TEST(ChungOoi, Test5SpherePlaneTangentialVelocity)
{
  const double dvt = mu58 * (1 + e58) * vn58, dw = 5 * mu58 * (1 + e58) * vn58 / (2 * R58);
  for (double vt : {0.5, 1.0, 2.0})
  {
    ASSERT_LT(3.5 * mu58 * (1 + e58) * vn58 / vt, 1.0) << "sliding regime";
    const ImpactRecord r = plane_case({vt, 0, -vn58}, {});
    EXPECT_NEAR((vt - r.v1.x) / dvt, 1.0, 0.02) << "dv_t (2 %), v_t = " << vt;
    EXPECT_NEAR(std::abs(r.w1.y) / dw, 1.0, 0.02) << "d omega (2 %), v_t = " << vt;
    EXPECT_NEAR(r.v1.z / vn58, e58, 0.01) << "normal restitution";
  }
}

TEST(ChungOoi, Test6SpherePlaneSpin)
{
  // Spin about y with contact-point velocity omega R along -x... slip = omega R.
  const double dvt = mu58 * (1 + e58) * vn58, dw = 5 * mu58 * (1 + e58) * vn58 / (2 * R58);
  for (double w0 : {10.0, 20.0})
  {
    const ImpactRecord r = plane_case({0, 0, -vn58}, {0, w0, 0});
    // Contact point at -R z: velocity = omega x (-R z) = (-w0 R, 0, 0); friction pushes +x.
    EXPECT_NEAR(r.v1.x / dvt, 1.0, 0.02) << "dv_t (2 %), omega0 = " << w0;
    EXPECT_NEAR((w0 - r.w1.y) / dw, 1.0, 0.02) << "d omega (2 %), omega0 = " << w0;
  }
}

// For two spheres sliding past each other the line of centres turns during the contact (by
// ~v_slip t_c / 2R), which feeds tangential into normal velocity; the impulse theory is therefore
// checked in the frame of the mean contact normal: tangential impulse = mu x normal impulse, and
// the spin change = 5/2 dv_t / R, for each sphere (2 %).
namespace
{
void check_pair_sliding(double v_slip, double spin)
{
  const ImpactRecord r = pair_case(v_slip, spin);
  const Vec3 v1_0{0.5 * v_slip, 0, 0.5 * vn58}, v2_0{-0.5 * v_slip, 0, -0.5 * vn58};
  const Vec3 n = normalized(r.n_first + r.n_last);
  for (int k = 0; k < 2; ++k)
  {
    const Vec3 dv = k == 0 ? r.v1 - v1_0 : r.v2 - v2_0;
    const double dw = std::abs((k == 0 ? r.w1.y - spin : r.w2.y));
    const double dvn = std::abs(dot(dv, n));
    const double dvt = norm(dv - dot(dv, n) * n);
    EXPECT_NEAR(dvt / (mu58 * dvn), 1.0, 0.02) << "sphere " << k + 1 << ": J_t = mu J_n (2 %)";
    EXPECT_NEAR(dw * R58 / dvt, 2.5, 0.05) << "sphere " << k + 1 << ": d omega = 5/2 dv_t / R (2 %)";
    EXPECT_NEAR(dvn / (0.5 * (1 + e58) * vn58), 1.0, 0.15) << "normal impulse near (1+e) m* v_n";
  }
}
} // namespace

TEST(ChungOoi, Test7SphereSphereTangentialVelocity)
{
  for (double vs : {1.0, 2.0})
  {
    ASSERT_LT(3.5 * mu58 * (1 + e58) * vn58 / vs, 1.0) << "sliding regime";
    check_pair_sliding(vs, 0.0);
  }
}

TEST(ChungOoi, Test8SphereSphereSpin)
{
  check_pair_sliding(0.0, 20.0); // slip omega R = 2 m/s: sliding
}
