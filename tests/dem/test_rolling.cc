// Rolling on an incline (rigid bodies) and energy conservation for e = 1.
// The incline is a horizontal plane with gravity turned by theta (as Paper 2 tilts its machine).
#include "test_util.h"

#include <cmath>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

namespace
{
constexpr double g = 9.81, R = 0.01, rho = 2500, E = 1e7, nu = 0.3;

struct Incline
{
  std::unique_ptr<DemSolver> solver;
  double dt;
};

Incline incline(double theta, double mu, double mu_r, RollingModel model)
{
  System s;
  const int m = s.material("ball", E, nu, rho);
  const int w = s.material("floor", E, nu, rho);
  s.interaction(m, w, 0.5, mu, mu_r);
  s.params.gravity = {g * std::sin(theta), 0, -g * std::cos(theta)};
  s.params.rolling_model = model;
  s.params.time_step = 0.05 * rayleigh_time(R, s.materials[m]);
  s.params.skin = 1e-3;
  s.domain = {{-1, -0.1, -0.1}, {2, 0.1, 0.1}, {false, false, false}};
  s.walls.emplace_back("floor", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, w, Kinematics{});
  // Start at the static overlap: m g cos(theta) = 4/3 E* sqrt(R) d^(3/2).
  const double Es = e_star(s.materials[m], s.materials[w]);
  const double d = std::pow(s.mass(m, R) * g * std::cos(theta) / (4.0 / 3.0 * Es * std::sqrt(R)), 2.0 / 3.0);
  s.sphere(1, m, R, {0, 0, R - d});
  const double dt = s.params.time_step;
  return {s.build(), dt};
}
} // namespace

TEST(Rolling, NoSlipSphereAcceleratesAtFiveSeventhsGSinTheta)
{
  const double theta = 20 * pi / 180;
  auto [s, dt] = incline(theta, 0.5, 0.0, RollingModel::none); // mu > 2/7 tan(theta): no slip
  const double T = 0.3;
  while (s->time() < T - 0.5 * dt)
    s->step();
  const double a = 5.0 / 7.0 * g * std::sin(theta);
  const auto& p = s->particles();
  EXPECT_NEAR(p.x[0].x / (0.5 * a * s->time() * s->time()), 1.0, 0.01) << "distance (1 %)";
  EXPECT_NEAR(p.v[0].x / (a * s->time()), 1.0, 0.01) << "velocity (1 %)";
  EXPECT_NEAR(p.w[0].y * R / p.v[0].x, 1.0, 0.01) << "rolls without slip: omega R = v (1 %)";
}

TEST(Rolling, ConstantTorqueDeceleratesRolling)
{
  // With constant-torque resistance the rolling sphere accelerates at
  // a = 5/7 g (sin theta - mu_r cos theta) (torque balance about the contact point).
  const double mu_r = 0.1, theta = std::atan(2 * mu_r);
  auto [s, dt] = incline(theta, 0.5, mu_r, RollingModel::constant_torque);
  const double T = 0.3;
  while (s->time() < T - 0.5 * dt)
    s->step();
  const double a = 5.0 / 7.0 * g * (std::sin(theta) - mu_r * std::cos(theta));
  EXPECT_NEAR(s->particles().x[0].x / (0.5 * a * s->time() * s->time()), 1.0, 0.02) << "(2 %)";
}

TEST(Rolling, ConstantTorqueHoldsAtRestBelowRollingFriction)
{
  const double mu_r = 0.1, theta = std::atan(0.5 * mu_r);
  auto [s, dt] = incline(theta, 0.5, mu_r, RollingModel::constant_torque);
  while (s->time() < 0.3)
    s->step();
  const double free_roll = 0.5 * 5.0 / 7.0 * g * std::sin(theta) * 0.09;
  EXPECT_LT(std::abs(s->particles().x[0].x), 1e-3 * free_roll)
      << "stays at rest for tan(theta) < mu_r (within 0.1 % of the free-rolling distance)";
}

TEST(Rolling, EpsdComesToRestWithoutOscillation)
{
  // EPSD (Ai et al. 2011): the rolling spring holds the sphere; the dashpot damps the elastic
  // rocking, so |omega| decays to rest, whereas the constant-torque model chatters at a level set
  // by the time step (its |omega| does not decay).
  const double mu_r = 0.1, theta = std::atan(0.5 * mu_r);
  auto run = [&](RollingModel model, double& late_max, double& early_max) {
    auto [s, dt] = incline(theta, 0.5, mu_r, model);
    late_max = 0, early_max = 0;
    while (s->time() < 0.5)
    {
      s->step();
      const double w = std::abs(s->particles().w[0].y);
      if (s->time() < 0.05)
        early_max = std::max(early_max, w);
      else if (s->time() > 0.45)
        late_max = std::max(late_max, w);
    }
    return std::abs(s->particles().x[0].x);
  };
  double late_epsd, early_epsd, late_cdt, early_cdt;
  const double x_epsd = run(RollingModel::epsd, late_epsd, early_epsd);
  run(RollingModel::constant_torque, late_cdt, early_cdt);
  std::printf("  |omega| max: EPSD early %.3e late %.3e; constant torque early %.3e late %.3e\n",
              early_epsd, late_epsd, early_cdt, late_cdt);
  EXPECT_LT(late_epsd, 1e-3 * early_epsd) << "EPSD: rocking decays by 1000x (comes to rest)";
  EXPECT_GT(late_cdt, 0.1 * early_cdt) << "constant torque keeps chattering (the contrast)";
  // At rest the rolling spring carries the gravity torque M = m g sin(theta) R at the elastic
  // angle M / k_r, k_r = 2.25 S_n mu_r^2 R^2: the centre sits ~R M / k_r down the slope.
  const double m = 4.0 / 3.0 * pi * R * R * R * rho;
  const double Es = 1.0 / (2 * (1 - nu * nu) / E);
  const double d = std::pow(m * g * std::cos(theta) / (4.0 / 3.0 * Es * std::sqrt(R)), 2.0 / 3.0);
  const double k_r = 2.25 * 2 * Es * std::sqrt(R * d) * mu_r * mu_r * R * R;
  const double x_elastic = R * m * g * std::sin(theta) * R / k_r;
  EXPECT_LT(x_epsd, 1.5 * x_elastic) << "EPSD holds the sphere at its elastic rolling angle";
  const double free_roll = 0.5 * 5.0 / 7.0 * g * std::sin(theta) * 0.25;
  EXPECT_LT(x_epsd, 1e-2 * free_roll);
}

TEST(Energy, ElasticFrictionlessGasConservesKineticEnergy)
{
  // 27 spheres with e = 1, mu = 0 in a closed box, no gravity: whenever no contact is active the
  // kinetic energy equals the initial one (Hertz springs are conservative; velocity Verlet is
  // symplectic). Tolerance 1e-4 relative.
  System s;
  const int m = s.material("m", E, nu, rho);
  const int w = s.material("w", E, nu, rho);
  s.interaction(m, m, 1.0, 0.0);
  s.interaction(m, w, 1.0, 0.0);
  s.params.time_step = 0.02 * rayleigh_time(R, s.materials[m]);
  s.params.skin = 1e-3;
  s.domain = {{-0.1, -0.1, -0.1}, {0.1, 0.1, 0.1}, {false, false, false}};
  s.walls.emplace_back("box", BoxGeometry{{-0.08, -0.08, -0.08}, {0.08, 0.08, 0.08}, true}, w, Kinematics{});
  GlobalId id = 1;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k, ++id)
        s.sphere(id, m, R, {0.04 * i, 0.04 * j, 0.04 * k},
                 {std::sin(1.0 * id), std::cos(2.0 * id), std::sin(3.0 * id + 1)});
  auto solver = s.build();
  const double e0 = solver->stats().kinetic_translational;
  int checks = 0, collisions = 0;
  for (int k = 0; k < 40000; ++k)
  {
    solver->step();
    const SolverStats st = solver->stats();
    if (st.contacts + st.wall_contacts > 0)
      ++collisions;
    else if (k % 50 == 0)
    {
      ++checks;
      EXPECT_NEAR((st.kinetic_translational + st.kinetic_rotational) / e0, 1.0, 1e-4);
    }
  }
  EXPECT_GT(collisions, 100) << "the gas must actually collide";
  EXPECT_GT(checks, 50);
}
