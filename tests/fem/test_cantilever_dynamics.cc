// Cantilever dynamics: first bending frequency (<= 2 % vs Euler-Bernoulli), energy conservation
// of undamped Newmark (<= 1e-6 relative drift), dissipation of generalised-alpha and Rayleigh.
#include "fem/frequency_estimate.h"
#include "fem/time_integrator.h"
#include "fem_test_utils.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace tuberflow::fem::testing
{
namespace
{
/// Slender beam (L/h = 20) so that shear and rotary inertia change f1 by < 0.2 %.
CantileverSpec slender_beam()
{
  CantileverSpec s;
  s.width = s.height = 0.05;
  s.cells_along = 20;
  return s;
}

/// Free vibration after releasing the static tip load: initial state u_0 = static deflection.
struct FreeVibration
{
  FreeVibration(const CantileverSpec& spec, const GeneralizedAlphaCoefficients& c, double dt,
                double rayleigh_alpha = 0.0)
    : model(cantilever_prm(spec), MPI_COMM_WORLD),
      integrator(*model.solver, c, rayleigh_alpha, 0.0, dt),
      state{model.solver->make_vector(), model.solver->make_vector(), model.solver->make_vector(),
            0.0},
      zero(model.solver->make_vector())
  {
    VectorType f = model.solver->make_vector();
    const auto& bc = model.parameters.boundary;
    model.solver->assemble_load(bc.gravity, bc.traction_ids, bc.traction, f);
    model.solver->solve(0.0, 1.0, f, model.dirichlet_values(0.0), state.u);
    integrator.initialize(state, zero);
  }

  void step() { integrator.advance(state, zero, zero, model.dirichlet_values(state.time)); }

  Model model;
  TimeIntegrator integrator;
  DynamicState state;
  VectorType zero;
};

double period(const CantileverSpec& spec) { return 1.0 / euler_bernoulli_first_frequency(spec); }
} // namespace

TEST(CantileverDynamics, FirstBendingFrequencyMatchesEulerBernoulli)
{
  constexpr double tolerance = 0.02;           // f1 within 2 %
  constexpr unsigned int steps_per_period = 50; // Newmark period error (w dt)^2 / 12 ~ 1e-3
  constexpr unsigned int n_periods = 3;
  const CantileverSpec spec = slender_beam();
  const double f_theory = euler_bernoulli_first_frequency(spec);
  const std::string time_section =
    "subsection Time\n  set Scheme = newmark\n  set Time step = " +
    std::to_string(period(spec) / steps_per_period) +
    "\n  set End time = " + std::to_string(n_periods * period(spec)) +
    "\n  set Start from static solution = true\n  set Release loads = true\nend\n";
  const CaseSummary s =
    run_case(CaseParameters::parse(cantilever_prm(spec, time_section)), MPI_COMM_WORLD, "");
  std::cout << "f1: FE " << s.first_frequency << " Hz, Euler-Bernoulli " << f_theory
            << " Hz, rel. error " << s.first_frequency / f_theory - 1.0 << std::endl;
  EXPECT_NEAR(s.first_frequency / f_theory, 1.0, tolerance);
}

TEST(CantileverDynamics, UndampedNewmarkConservesEnergy)
{
  constexpr double tolerance = 1.0e-6; // relative energy drift
  constexpr unsigned int steps_per_period = 20;
  constexpr unsigned int n_steps = 60;
  const CantileverSpec spec;
  FreeVibration run(spec, GeneralizedAlphaCoefficients::newmark_average_acceleration(),
                    period(spec) / steps_per_period);
  const double E0 = run.integrator.energy(run.state);
  ASSERT_GT(E0, 0.0);
  double max_drift = 0.0;
  for (unsigned int n = 0; n < n_steps; ++n)
  {
    run.step();
    max_drift = std::max(max_drift, std::abs(run.integrator.energy(run.state) / E0 - 1.0));
  }
  std::cout << "Newmark max relative energy drift over " << n_steps << " steps: " << max_drift
            << std::endl;
  EXPECT_LT(max_drift, tolerance);
}

TEST(CantileverDynamics, GeneralizedAlphaDampsOnlyUnresolvedModes)
{
  // Chung & Hulbert (1993): rho_inf < 1 damps modes with omega dt >> 1, while a well-resolved
  // mode (here mode 1, 20 steps per period) loses little: the energy after 2 periods (measured 0.957 E0) lies between
  // that of the first mode alone and the initial energy. Newmark (rho_inf = 1 limit) keeps it all.
  constexpr double rho_inf = 0.5;
  constexpr unsigned int steps_per_period = 20;
  constexpr unsigned int n_steps = 2 * steps_per_period;
  constexpr double max_first_mode_loss = 0.1; // measured loss 4.3 %
  const CantileverSpec spec;
  FreeVibration run(spec, GeneralizedAlphaCoefficients::chung_hulbert(rho_inf),
                    period(spec) / steps_per_period);
  const double E0 = run.integrator.energy(run.state);
  for (unsigned int n = 0; n < n_steps; ++n)
    run.step();
  const double ratio = run.integrator.energy(run.state) / E0;
  std::cout << "generalised-alpha rho_inf = 0.5: E/E0 after 2 periods = " << ratio << std::endl;
  EXPECT_LT(ratio, 1.0 - 1.0e-4);
  EXPECT_GT(ratio, 1.0 - max_first_mode_loss);
}

TEST(GeneralizedAlpha, ChungHulbertCoefficients)
{
  // rho_inf = 1: alpha_m = alpha_f = 1/2, gamma = 1/2, beta = 1/4 (non-dissipative member).
  const auto c1 = GeneralizedAlphaCoefficients::chung_hulbert(1.0);
  EXPECT_DOUBLE_EQ(c1.alpha_m, 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(c1.alpha_f, 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(c1.gamma, 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(c1.beta, 1.0 / 4.0);
  // rho_inf = 0: alpha_m = -1, alpha_f = 0, gamma = 3/2, beta = 1 (asymptotic annihilation).
  const auto c0 = GeneralizedAlphaCoefficients::chung_hulbert(0.0);
  EXPECT_DOUBLE_EQ(c0.alpha_m, -1.0);
  EXPECT_DOUBLE_EQ(c0.alpha_f, 0.0);
  EXPECT_DOUBLE_EQ(c0.gamma, 3.0 / 2.0);
  EXPECT_DOUBLE_EQ(c0.beta, 1.0);
}

TEST(CantileverDynamics, RayleighMassDampingDecaysLikeTheory)
{
  // C = alpha_R M: modal damping ratio zeta = alpha_R / (2 omega); energy ~ exp(-alpha_R t).
  constexpr double tolerance = 0.05;
  constexpr unsigned int steps_per_period = 40;
  constexpr unsigned int n_periods = 2;
  const CantileverSpec spec;
  const double T = period(spec);
  const double alpha_R = 0.1 / T; // zeta ~ 0.8 %
  FreeVibration run(spec, GeneralizedAlphaCoefficients::newmark_average_acceleration(),
                    T / steps_per_period, alpha_R);
  const double E0 = run.integrator.energy(run.state);
  for (unsigned int n = 0; n < steps_per_period * n_periods; ++n)
    run.step();
  // Compare after whole periods of the FE beam (its f1 is within 1 % of the theory's).
  const double ratio = run.integrator.energy(run.state) / E0;
  const double expected = std::exp(-alpha_R * run.state.time);
  std::cout << "Rayleigh: E/E0 = " << ratio << ", exp(-alpha t) = " << expected << std::endl;
  EXPECT_NEAR(ratio / expected, 1.0, tolerance);
}

TEST(FrequencyEstimate, PureSine)
{
  constexpr double f = 3.0, dt = 1.0e-3;
  std::vector<double> t, y;
  for (unsigned int k = 0; k < 2000; ++k)
  {
    t.push_back(k * dt);
    y.push_back(0.5 + std::cos(2.0 * M_PI * f * k * dt));
  }
  EXPECT_NEAR(frequency_from_crossings(t, y), f, 1.0e-4 * f);
}
} // namespace tuberflow::fem::testing
