#pragma once
// Implicit time integration of M a + C v + K u = f(t) with C = alpha_R M + beta_R K (Rayleigh).
//
// Generalised-alpha (Chung & Hulbert 1993, J. Appl. Mech. 60:371) balances inertia at
// t_{n+1-alpha_m} and internal/external forces at t_{n+1-alpha_f}:
//   M a_{n+1-alpha_m} + C v_{n+1-alpha_f} + K u_{n+1-alpha_f} = f_{n+1-alpha_f},
//   x_{n+1-alpha} = (1 - alpha) x_{n+1} + alpha x_n,
// with Newmark's updates (Newmark 1959; Hughes 1987, sec. 9.1)
//   u_{n+1} = u_n + dt v_n + dt^2 ((1/2 - beta) a_n + beta a_{n+1}),
//   v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1}).
// Optimal parameters for the spectral radius rho_inf at dt -> infinity:
//   alpha_m = (2 rho_inf - 1) / (rho_inf + 1), alpha_f = rho_inf / (rho_inf + 1),
//   gamma = 1/2 - alpha_m + alpha_f, beta = 1/4 (1 - alpha_m + alpha_f)^2.
// alpha_m = alpha_f = 0, beta = 1/4, gamma = 1/2 is Newmark's average acceleration (trapezoidal)
// rule: unconditionally stable, second order, no numerical damping, and for undamped linear
// systems it conserves E = 1/2 v.M v + 1/2 u.K u exactly (Hughes 1987, sec. 9.1.3).
//
// Unknown per step: u_{n+1}. Eliminating a_{n+1} = c0 (u_{n+1} - u_n) - c1 v_n - c2 a_n with
// c0 = 1/(beta dt^2), c1 = 1/(beta dt), c2 = 1/(2 beta) - 1 gives
//   [ (1 - alpha_m) c0 M + (1 - alpha_f) (gamma / (beta dt)) C + (1 - alpha_f) K ] u_{n+1} = rhs,
// so Dirichlet conditions u_{n+1} = g(t_{n+1}) apply directly.
//
// Neo-Hookean model: K u is replaced by the internal force f_int(u), evaluated as the average
// (1 - alpha_f) f_int(u_{n+1}) + alpha_f f_int(u_n) of the end-point forces (generalised-alpha
// for nonlinear structural dynamics as in Kuhl & Crisfield 1999, Int. J. Numer. Meth. Eng.
// 45:569; its accuracy for nonlinear problems is analysed by Erlicher, Bonaventura & Bursi
// 2002, Comput. Mech. 28:83). For linear f_int it is the linear scheme above. Each step then solves by Newton (newton_solver.h), from the predictor
// u_n (extrapolating with v_n, a_n - the linear step's CG guess u_n + dt v_n + dt^2/2 a_n - can
// invert elements or leave Newton's basin when they carry the rough high-frequency content of a
// large step, e.g. after a load release: measured on a released cantilever at dt = T1/12),
//   (1 - alpha_m) c0 M u + (1 - alpha_f) (gamma / (beta dt)) beta_R K_0 u + (1 - alpha_f) f_int(u)
//     = rhs,
// with the consistent tangent of the left side. Rayleigh damping uses the constant K_0 (the
// stiffness at u = 0): it is linear in v, but not frame-indifferent - beta_R K_0 damps a rigid
// rotation of a body that is already rotated by a finite angle. For bodies on a spinning hub use
// alpha_R, beta_R = 0 and numerical damping (rho_inf < 1) instead.
// Energy: 1/2 v.M v + int W(F) dV; Newmark's rule conserves it exactly only in the linear case.
#include "fem/elastic_solver.h"

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <limits>
#include <string>

namespace tuberflow::fem
{
enum class TimeScheme
{
  static_solve,
  newmark,
  generalized_alpha
};

struct TimeParameters
{
  TimeScheme scheme = TimeScheme::static_solve;
  double time_step = unset;        ///< dt [s]; NaN (unset) if the file does not give it
  double end_time = unset;         ///< [s]; NaN (unset) if the file does not give it
  double rho_infinity = 0.8;       ///< spectral radius at dt -> infinity, [0, 1] [-]
  double rayleigh_alpha = 0.0;     ///< mass-proportional damping alpha_R [1/s]
  double rayleigh_beta = 0.0;      ///< stiffness-proportional damping beta_R [s]
  bool start_from_static = false;  ///< u_0 = static solution under the loads at t = 0
  bool release_loads = false;      ///< f = 0 for t > 0 (free vibration after release)

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads subsection "Time".
  void parse_parameters(dealii::ParameterHandler& prm);
  /// For a `tuberflow fem` case: throws InputError naming the key if the scheme needs the time
  /// step or the end time and it is not set (a static solve needs the end time only if the
  /// boundary conditions depend on time).
  void require_for_case(bool time_dependent_loads) const;
  static constexpr double unset = std::numeric_limits<double>::quiet_NaN();
  static bool is_set(double v) { return !std::isnan(v); }
  std::string scheme_name() const;
};

struct GeneralizedAlphaCoefficients
{
  double alpha_m = 0.0;
  double alpha_f = 0.0;
  double beta = 1.0 / 4.0;
  double gamma = 1.0 / 2.0;

  static GeneralizedAlphaCoefficients newmark_average_acceleration();
  /// Chung & Hulbert (1993), eqs. (25), (17), (20); rho_inf in [0, 1].
  static GeneralizedAlphaCoefficients chung_hulbert(double rho_infinity);
};

/// Displacement, velocity and acceleration at one time level (locally owned vectors).
template <typename Vector>
struct DynamicStateT
{
  Vector u, v, a;
  double time = 0.0;
};
using DynamicState = DynamicStateT<VectorType>;

/// The scheme above for any model with the interface of ElasticSolver (make_vector, model,
/// mass_matrix, stiffness_matrix, internal_force, solve, solve_nonlinear, kinetic_energy,
/// strain_energy): the distributed ElasticSolver, the replicated ReplicatedElasticSolver
/// (replicated_solver.h) and the reduced modal model (modal_model.h). Instantiated for those.
template <typename Solver>
class TimeIntegratorT
{
public:
  using Vector = typename Solver::vector_type;
  using State = DynamicStateT<Vector>;

  TimeIntegratorT(Solver& solver, const GeneralizedAlphaCoefficients& coefficients,
                  double rayleigh_alpha, double rayleigh_beta, double time_step);

  /// Consistent initial acceleration: M a_0 = f_0 - K u_0 - C v_0 (a_0 = 0 on Dirichlet dofs).
  SolveStatistics initialize(State& state, const Vector& f_0);

  /// Advances `state` from t_n to t_{n+1} = t_n + dt; f_n, f_{n+1} are the external loads at both
  /// levels; `dirichlet` are the prescribed displacements at t_{n+1}.
  SolveStatistics advance(State& state, const Vector& f_n, const Vector& f_np1,
                          const DirichletValues& dirichlet);

  /// Total mechanical energy 1/2 v.M v + 1/2 u.K u [J] (neo-Hookean: + int W(F) dV instead).
  double energy(const State& state) const;
  double time_step() const { return dt_; }
  const GeneralizedAlphaCoefficients& coefficients() const { return c_; }
  double rayleigh_alpha() const { return alpha_R_; }
  double rayleigh_beta() const { return beta_R_; }
  /// Newton history of the last advance() of a neo-Hookean solver (empty if linear).
  const NewtonStatistics& last_newton() const { return last_newton_; }

private:
  Solver& solver_;
  GeneralizedAlphaCoefficients c_;
  double alpha_R_;
  double beta_R_;
  double dt_;
  NewtonStatistics last_newton_;
};

using TimeIntegrator = TimeIntegratorT<ElasticSolver>;
} // namespace tuberflow::fem
