#pragma once
// A sphere bouncing on the test part's plate (rigid plate on a spring, or Winkler nodes): the
// system of the energy, stiff-limit and convergence tests.
#include "coupling_test_util.h"
#include "spring_plate_part.h"

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace tuberflow::coupling::test
{
struct BounceSetup
{
  double R = 0.01, rho = 1000, E = 1e7, nu = 0.3; ///< sphere (and wall material) [m, kg/m^3, Pa, -]
  double e = 1.0, mu = 0.0;                       ///< restitution, friction [-]
  double drop = 0.02;                             ///< initial gap below the sphere [m]
  double rayleigh_fraction = 0.02;                ///< dt_DEM / T_R [-]
  double mass_ratio = 2;                          ///< plate mass / sphere mass [-]
  double period_ratio = 5;  ///< plate period 2 pi sqrt(M/K) / Hertz contact time [-]
  double damping_ratio = 0; ///< plate C / (2 sqrt(K M)) [-]
  bool rigid = true;
  int degree = 2, faces = 2;
  long long sample_steps = 0; ///< sample the deflection every this many DEM steps (0: window ends)
  /// Another FEM part (e.g. the real one from the plugin) for the window dt_FEM [s], instead of
  /// the spring plate; the sphere falls onto the top (largest z) of its surface, centred.
  std::function<std::unique_ptr<FemPart>(double)> part;
  double run_until = 0; ///< keep running after the last counted bounce until this time [s]
};

struct BounceResult
{
  double dt = 0, contact_time = 0;   ///< DEM step, Hertz contact time on a rigid wall [s]
  double E0 = 0;                     ///< initial total energy [J]
  double max_drift = 0;              ///< max |E - E0| / E0 at window ends without contact [-]
  double final_drift = 0;            ///< (E - E0) / E0 at the last window end without contact [-]
  std::vector<double> rebound;       ///< sphere's upward speed when each contact ends [m/s]
  double impact_speed = 0;           ///< speed at the first impact [m/s]
  double max_deflection = 0;         ///< max |u| of the plate at the window ends [m]
  double max_sampled_deflection = 0; ///< max |u_z| of the plate every sample_steps DEM steps [m]
  int bounces = 0;
  double mean_iterations = 0;
};

/// Hertz contact time of a sphere on a rigid wall at speed v: t_c = 2.87 (m^2 / (R E*^2 v))^(1/5)
/// (Johnson 1985, sec. 11.4).
inline double hertz_contact_time(double m, double R, double E_star, double v)
{
  return 2.87 * std::pow(m * m / (R * E_star * E_star * v), 0.2);
}

/// Drops the sphere and runs until `bounces` contacts have ended (or `max_time`), coupled with
/// ratio n and `scheme` (rigid_wall: a static mesh wall instead of the coupling).
inline BounceResult run_bounce(const BounceSetup& b, long long n, Scheme sch, int bounces,
                               bool rigid_wall = false, Predictor predictor = Predictor::constant,
                               double max_time = 10.0)
{
  System s;
  const int mat = s.material("ball", b.E, b.nu, b.rho);
  const int wmat = s.material("plate", b.E, b.nu, b.rho);
  s.interaction(mat, wmat, b.e, b.mu);
  s.params.gravity = {0, 0, -9.81};
  s.params.time_step = b.rayleigh_fraction * dem::rayleigh_time(b.R, s.materials[mat]);
  s.params.skin = 0.2 * b.R;
  const double m = s.mass(mat, b.R);
  const double E_star = 1.0 / (2 * (1 - b.nu * b.nu) / b.E);
  BounceResult out;
  out.dt = s.params.time_step;
  out.impact_speed = std::sqrt(2 * 9.81 * b.drop);
  out.contact_time = hertz_contact_time(m, b.R, E_star, out.impact_speed);

  SpringPlateOptions po;
  po.degree = b.degree, po.nx = po.ny = b.faces;
  po.rigid = b.rigid;
  po.mass = b.mass_ratio * m;
  const double omega = 2 * dem::test::pi / (b.period_ratio * out.contact_time);
  po.stiffness = po.mass * omega * omega;
  po.damping = b.damping_ratio * 2 * std::sqrt(po.stiffness * po.mass);
  po.time_step = static_cast<double>(n) * out.dt;
  std::unique_ptr<FemPart> owned =
      b.part ? b.part(po.time_step) : std::make_unique<SpringPlatePart>(po);
  FemPart& part = *owned;
  // The domain around the part's surface; the sphere above the middle of its top.
  dem::Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& X : part.surface().reference)
    for (int d = 0; d < 3; ++d)
      lo[d] = std::min(lo[d], X[d]), hi[d] = std::max(hi[d], X[d]);
  constexpr double margin = 0.2; // [m]
  s.domain = {lo - dem::Vec3{margin, margin, margin},
              hi + dem::Vec3{margin, margin, 2 * margin},
              {false, false, false}};
  s.sphere(1, mat, b.R,
           {0.5 * (lo.x + hi.x) + 0.003, 0.5 * (lo.y + hi.y) - 0.002, hi.z + b.R + b.drop});

  Coupled c;
  std::unique_ptr<dem::DemSolver> rigid;
  dem::DemSolver* solver = nullptr;
  if (rigid_wall)
  {
    rigid = build_rigid(s, triangulate(part.surface()), wmat);
    solver = rigid.get();
  }
  else
  {
    CouplingParameters cp = scheme(n, sch);
    cp.predictor = predictor;
    c = build_coupled(s, part, cp, wmat);
    c.observer->record_energies = true;
    solver = c.solver.get();
  }
  auto energy = [&]
  {
    double e = particle_energy(*solver);
    if (!rigid_wall)
      e += c.observer->last_window().fem_kinetic + c.observer->last_window().fem_strain;
    return e;
  };
  out.E0 = energy();
  bool in_contact = false, was_contact = false;
  double iterations = 0;
  long long windows = 0;
  const long long block = rigid_wall ? 1 : n;
  while ((out.bounces < bounces || solver->time() < b.run_until) && solver->time() < max_time)
  {
    for (long long k = 0; k < block; ++k)
    {
      solver->step();
      const auto& p = solver->particles();
      in_contact = solver->walls().back().history.size() > 0; // one rank: all contacts are here
      if (was_contact && !in_contact && out.bounces < bounces)
      {
        out.rebound.push_back(p.v[0].z);
        ++out.bounces;
      }
      was_contact = in_contact;
    }
    if (!rigid_wall && b.sample_steps > 0 && solver->step_count() % b.sample_steps == 0)
    {
      // At a window end the part has advanced one step beyond: the surface the DEM reached is
      // the part's state before that step, i.e. the window record's (max over nodes) deflection.
      out.max_sampled_deflection =
          std::max(out.max_sampled_deflection, c.observer->last_window().max_deflection);
    }
    if (!rigid_wall)
    {
      ++windows;
      iterations += c.observer->last_window().coupling_iterations;
      out.max_deflection = std::max(out.max_deflection, c.observer->last_window().max_deflection);
      // Energies at the window end, only when nothing touches the plate in the whole window.
      if (c.observer->last_window().contacts == 0 && !in_contact)
      {
        const double drift = (energy() - out.E0) / out.E0;
        out.final_drift = drift;
        out.max_drift = std::max(out.max_drift, std::abs(drift));
      }
    }
  }
  out.mean_iterations = windows > 0 ? iterations / windows : 0;
  return out;
}
} // namespace tuberflow::coupling::test
