#include "fem/time_integrator.h"

#include "fem/input_error.h"
#include "fem/modal_model.h"
#include "fem/replicated_solver.h"

namespace tuberflow::fem
{
using dealii::ParameterHandler;

void TimeParameters::declare_parameters(ParameterHandler& prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Time");
  prm.declare_entry("Scheme", "static", Selection("static|newmark|generalized alpha"),
                    "static solve, Newmark average acceleration, or Chung-Hulbert "
                    "generalised-alpha");
  // No defaults: required where they are used (TimeParameters::require_for_case; a coupled part
  // may take its time step from the coupling instead).
  prm.declare_entry("Time step", "", Anything(),
                    "Time step dt [s], > 0; required by the dynamic schemes of `tuberflow fem` "
                    "and by a coupled part unless the coupling sets it");
  prm.declare_entry("End time", "", Anything(),
                    "End of the simulated interval [s], >= 0; required by `tuberflow fem` for a "
                    "dynamic scheme, and for the static scheme (the time at which the loads are "
                    "evaluated) when the boundary conditions depend on time (Ramp time > 0 or a "
                    "hub angular velocity)");
  prm.declare_entry("Spectral radius at infinity", "0.8", Double(0.0, 1.0),
                    "rho_inf of generalised-alpha [-]: 1 = no numerical damping, 0 = maximal");
  prm.declare_entry("Rayleigh mass coefficient", "0", Double(0.0),
                    "alpha_R in C = alpha_R M + beta_R K [1/s]");
  prm.declare_entry("Rayleigh stiffness coefficient", "0", Double(0.0),
                    "beta_R in C = alpha_R M + beta_R K [s]");
  prm.declare_entry("Start from static solution", "false", Bool(),
                    "Initial displacement = static solution under the loads at t = 0");
  prm.declare_entry("Release loads", "false", Bool(),
                    "Remove all loads for t > 0 (free vibration after release)");
  prm.leave_subsection();
}

void TimeParameters::parse_parameters(ParameterHandler& prm)
{
  prm.enter_subsection("Time");
  const std::string s = prm.get("Scheme");
  scheme = s == "static"    ? TimeScheme::static_solve
           : s == "newmark" ? TimeScheme::newmark
                            : TimeScheme::generalized_alpha;
  time_step = optional_number(prm.get("Time step"), "Time/Time step", "a number > 0 s");
  end_time = optional_number(prm.get("End time"), "Time/End time", "a number >= 0 s");
  rho_infinity = prm.get_double("Spectral radius at infinity");
  rayleigh_alpha = prm.get_double("Rayleigh mass coefficient");
  rayleigh_beta = prm.get_double("Rayleigh stiffness coefficient");
  start_from_static = prm.get_bool("Start from static solution");
  release_loads = prm.get_bool("Release loads");
  prm.leave_subsection();
  if (is_set(time_step))
    require(time_step > 0.0, "Time/Time step", time_step, "> 0 s");
  if (is_set(end_time))
    require(end_time >= 0.0, "Time/End time", end_time, ">= 0 s");
}

void TimeParameters::require_for_case(const bool time_dependent_loads) const
{
  const bool dynamic = scheme != TimeScheme::static_solve;
  const std::string why = dynamic ? "(Time/Scheme = " + scheme_name() + ")"
                                  : "(Time/Scheme = static with time-dependent boundary "
                                    "conditions: the loads are evaluated at the end time)";
  if (dynamic && !is_set(time_step))
    throw InputError("Time/Time step is not set; it is required " + why + ", > 0 s");
  if ((dynamic || time_dependent_loads) && !is_set(end_time))
    throw InputError("Time/End time is not set; it is required " + why + ", >= 0 s");
}

std::string TimeParameters::scheme_name() const
{
  switch (scheme)
  {
  case TimeScheme::static_solve:
    return "static";
  case TimeScheme::newmark:
    return "newmark";
  case TimeScheme::generalized_alpha:
    return "generalized alpha";
  }
  return "";
}

GeneralizedAlphaCoefficients GeneralizedAlphaCoefficients::newmark_average_acceleration()
{
  return GeneralizedAlphaCoefficients{0.0, 0.0, 1.0 / 4.0, 1.0 / 2.0};
}

GeneralizedAlphaCoefficients GeneralizedAlphaCoefficients::chung_hulbert(const double rho_inf)
{
  GeneralizedAlphaCoefficients c;
  c.alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
  c.alpha_f = rho_inf / (rho_inf + 1.0);
  c.gamma = 1.0 / 2.0 - c.alpha_m + c.alpha_f;
  const double s = 1.0 - c.alpha_m + c.alpha_f;
  c.beta = 1.0 / 4.0 * s * s;
  return c;
}

template <typename Solver>
TimeIntegratorT<Solver>::TimeIntegratorT(Solver& solver,
                                         const GeneralizedAlphaCoefficients& coefficients,
                                         const double rayleigh_alpha, const double rayleigh_beta,
                                         const double time_step)
  : solver_(solver), c_(coefficients), alpha_R_(rayleigh_alpha), beta_R_(rayleigh_beta),
    dt_(time_step)
{
}

template <typename Solver>
SolveStatistics TimeIntegratorT<Solver>::initialize(State& state, const Vector& f_0)
{
  // b = f_0 - f_int(u_0) - C v_0, C = alpha_R M + beta_R K_0 (f_int(u) = K u if linear)
  Vector b = solver_.make_vector(), tmp = solver_.make_vector();
  b = f_0;
  solver_.internal_force(state.u, tmp);
  b.add(-1.0, tmp);
  if (alpha_R_ != 0.0)
  {
    solver_.mass_matrix().vmult(tmp, state.v);
    b.add(-alpha_R_, tmp);
  }
  if (beta_R_ != 0.0)
  {
    solver_.stiffness_matrix().vmult(tmp, state.v);
    b.add(-beta_R_, tmp);
  }
  state.a = 0.0;
  return solver_.solve(1.0, 0.0, b, {}, state.a);
}

namespace
{
/// The right-hand side of a step's equation for u_{n+1} (the parts of a_{n+1}, v_{n+1}
/// independent of u_{n+1}: a_star, v_star; Rayleigh damping alpha_R, beta_R).
template <typename Solver, typename Vector>
Vector step_rhs(Solver& solver, const GeneralizedAlphaCoefficients& c, const double alpha_R,
                const double beta_R, const DynamicStateT<Vector>& state, const Vector& a_star,
                const Vector& v_star, const Vector& f_n, const Vector& f_np1)
{
  const double am = c.alpha_m, af = c.alpha_f;
  // rhs = f_{n+1-af} - M [ (1-am) a* + am a_n + alpha_R v~ ] - K [ af u_n + beta_R v~ ],
  // with v~ = (1-af) v* + af v_n the u_{n+1}-independent part of v_{n+1-af};
  // neo-Hookean: K af u_n -> af f_int(u_n), K beta_R v~ -> K_0 beta_R v~.
  Vector v_tilde = solver.make_vector();
  v_tilde.equ(1.0 - af, v_star);
  v_tilde.add(af, state.v);

  Vector m_arg = solver.make_vector(), k_arg = solver.make_vector();
  m_arg.equ(1.0 - am, a_star);
  m_arg.add(am, state.a, alpha_R, v_tilde);
  const bool linear = solver.model() == MaterialModel::linear;
  if (linear)
  {
    k_arg.equ(af, state.u);
    k_arg.add(beta_R, v_tilde);
  }
  else
    k_arg.equ(beta_R, v_tilde);

  Vector rhs = solver.make_vector(), tmp = solver.make_vector();
  rhs.equ(1.0 - af, f_np1);
  rhs.add(af, f_n);
  solver.mass_vmult(tmp, m_arg);
  rhs.add(-1.0, tmp);
  if (beta_R != 0.0 || (linear && af != 0.0)) // else k_arg = 0 (e.g. undamped Newmark)
  {
    solver.stiffness_matrix().vmult(tmp, k_arg);
    rhs.add(-1.0, tmp);
  }
  if (!linear && af != 0.0)
  {
    solver.internal_force(state.u, tmp);
    rhs.add(-af, tmp);
  }
  return rhs;
}
} // namespace

template <typename Solver>
SolveStatistics TimeIntegratorT<Solver>::advance(State& state, const Vector& f_n,
                                                 const Vector& f_np1,
                                                 const DirichletValues& dirichlet)
{
  const double am = c_.alpha_m, af = c_.alpha_f, beta = c_.beta, gamma = c_.gamma;
  const double c0 = 1.0 / (beta * dt_ * dt_);
  const double c1 = 1.0 / (beta * dt_);
  const double c2 = 1.0 / (2.0 * beta) - 1.0;
  const double cv = gamma / (beta * dt_); // d v_{n+1} / d u_{n+1}

  // Parts of a_{n+1}, v_{n+1} independent of u_{n+1}:
  //   a* = -c0 u_n - c1 v_n - c2 a_n,  v* = v_n + dt (1 - gamma) a_n + dt gamma a*.
  Vector a_star = solver_.make_vector(), v_star = solver_.make_vector();
  a_star.equ(-c0, state.u);
  a_star.add(-c1, state.v, -c2, state.a);
  v_star = state.v;
  v_star.add(dt_ * (1.0 - gamma), state.a, dt_ * gamma, a_star);

  const Vector rhs = step_rhs(solver_, c_, alpha_R_, beta_R_, state, a_star, v_star, f_n, f_np1);
  const bool linear = solver_.model() == MaterialModel::linear;

  // Initial guess of the solver: u_n + dt v_n + dt^2 / 2 a_n (linear: CG start only). Newton
  // linearises about its guess and needs a physical one: u_n itself (v_n, a_n carry the rough
  // high-frequency content of large steps, e.g. after a load release, and extrapolating them
  // can invert elements or leave Newton's basin).
  if (linear)
    state.u.add(dt_, state.v, dt_ * dt_ / 2.0, state.a);

  const double c_M = (1.0 - am) * c0 + (1.0 - af) * cv * alpha_R_;
  const double c_D = (1.0 - af) * cv * beta_R_; // Rayleigh part of the K coefficient
  SolveStatistics stats;
  if (linear)
    stats = solver_.solve(c_M, (1.0 - af) + c_D, rhs, dirichlet, state.u);
  else
  {
    // c_M M u + c_D K_0 u + (1 - af) f_int(u) = rhs, by Newton from the predictor.
    try
    {
      last_newton_ = solver_.solve_nonlinear(c_M, c_D, 1.0 - af, rhs, dirichlet, state.u);
    }
    catch (const NewtonError& e)
    {
      throw NewtonError(std::string(e.what()) + " (time step to t = " +
                        std::to_string(state.time + dt_) + " s)");
    }
    stats.iterations = last_newton_.linear_iterations;
    stats.newton_iterations = last_newton_.iterations;
  }

  // a_{n+1} = a* + c0 u_{n+1},  v_{n+1} = v* + dt gamma c0 u_{n+1}
  state.a = a_star;
  state.a.add(c0, state.u);
  state.v = v_star;
  state.v.add(dt_ * gamma * c0, state.u);
  state.time += dt_;
  return stats;
}

template <typename Solver>
double TimeIntegratorT<Solver>::energy(const State& state) const
{
  // Linear: 1/2 u.K u; neo-Hookean: int W(F) dV (solver_.strain_energy dispatches).
  return solver_.kinetic_energy(state.v) + solver_.strain_energy(state.u);
}
template class TimeIntegratorT<ElasticSolver>;
template class TimeIntegratorT<ReplicatedElasticSolver>;
template class TimeIntegratorT<ModalModel>;
} // namespace tuberflow::fem
