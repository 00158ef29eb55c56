// Neo-Hookean (total-Lagrangian) model: the constitutive law against its own derivatives, the
// small-load limit against the linear model (<= 1e-3), homogeneous uniaxial stretch 1.3 against
// the analytic neo-Hookean relation (<= 1 %), frame indifference under a 90 degree hub rotation,
// a large-deflection cantilever against the elastica (Bisshopp & Drucker 1945), quadratic
// convergence of Newton, and the error raised at the iteration limit.
#include "fem/neo_hookean.h"
#include "fem/point_locator.h"
#include "fem/time_integrator.h"
#include "fem_test_utils.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/fe/fe_values.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <sstream>

namespace tuberflow::fem::testing
{
using dealii::Point;
using dealii::SymmetricTensor;
using dealii::Tensor;

namespace
{
constexpr double rubber_poisson_ratio = 0.47;

const std::string neo_hookean = "subsection Material model\n  set Model = neo-Hookean\nend\n";

std::string newton(const unsigned int load_steps, const double tolerance = 1.0e-10,
                   const unsigned int max_iterations = 20, double increment_tolerance = 0.0)
{
  std::ostringstream s;
  s << "subsection Nonlinear solver\n  set Load steps = " << load_steps
    << "\n  set Residual tolerance = " << tolerance << "\n  set Increment tolerance = "
    << (increment_tolerance > 0.0 ? increment_tolerance : tolerance)
    << "\n  set Max iterations = " << max_iterations << "\nend\n";
  return s.str();
}

/// Hooke tensor lambda I (x) I + 2 mu II.
SymmetricTensor<4, 3> hooke(const double lambda, const double mu)
{
  const SymmetricTensor<2, 3> I = dealii::unit_symmetric_tensor<3>();
  return lambda * dealii::outer_product(I, I) + 2.0 * mu * dealii::identity_tensor<3>();
}

/// A general displacement gradient H = F - I: stretch, shear and rotation mixed, det F = 1.19.
Tensor<2, 3> test_displacement_gradient()
{
  return Tensor<2, 3>({{0.2, 0.1, -0.05}, {0.15, -0.1, 0.2}, {-0.1, 0.05, 0.1}});
}

/// Composite Simpson rule of f on [0, 1] with n (even) intervals.
double simpson(const std::function<double(double)>& f, const unsigned int n = 2000)
{
  const double h = 1.0 / n;
  double sum = f(0.0) + f(1.0);
  for (unsigned int k = 1; k < n; ++k)
    sum += (k % 2 == 1 ? 4.0 : 2.0) * f(k * h);
  return sum * h / 3.0;
}

/// Root of a monotone g on [a, b] by bisection to round-off.
double bisect(const std::function<double(double)>& g, double a, double b)
{
  const bool increasing = g(b) > g(a);
  for (unsigned int k = 0; k < 200; ++k)
  {
    const double m = (a + b) / 2.0;
    ((g(m) > 0.0) == increasing ? b : a) = m;
  }
  return (a + b) / 2.0;
}

/// Elastica of a cantilever under a tip load of fixed direction (Bisshopp & Drucker 1945,
/// Q. Appl. Math. 3:272): with theta the slope, EI theta'' = -P cos(theta), theta(0) = 0,
/// theta'(L) = 0, so EI/2 theta'^2 = P (sin(theta_0) - sin(theta)) and, substituting
/// sin(theta) = s0 (1 - t^2) (s0 = sin(theta_0), the tip slope),
///   L sqrt(2P/EI) = int_0^1 2 sqrt(s0) / c(t) dt,  c(t) = sqrt(1 - s0^2 (1 - t^2)^2),
///   delta_v sqrt(2P/EI) = int_0^1 2 s0^(3/2) (1 - t^2) / c(t) dt,
///   x_tip sqrt(2P/EI) = 2 sqrt(s0).
/// Returns (delta_h, delta_v) / L for alpha = P L^2 / EI; -> (0, alpha/3) as alpha -> 0.
std::array<double, 2> elastica_tip(const double alpha)
{
  const auto c = [](const double s0, const double t)
  { return std::sqrt(1.0 - s0 * s0 * (1.0 - t * t) * (1.0 - t * t)); };
  const double root_2alpha = std::sqrt(2.0 * alpha);
  const double s0 = bisect(
      [&](const double s) {
        return simpson([&](const double t) { return 2.0 * std::sqrt(s) / c(s, t); }) - root_2alpha;
      },
      1.0e-12, 1.0 - 1.0e-12);
  const double delta_v =
      simpson([&](const double t) { return 2.0 * std::pow(s0, 1.5) * (1.0 - t * t) / c(s0, t); }) /
      root_2alpha;
  const double x_tip = 2.0 * std::sqrt(s0) / root_2alpha;
  return {{1.0 - x_tip, delta_v}};
}

/// Static solve of a Model (load steps and predictors as in run_case), returning the last
/// Newton history.
NewtonStatistics solve_static(Model& model, VectorType& u)
{
  const auto& bc = model.parameters.boundary;
  VectorType f = model.solver->make_vector();
  model.solver->assemble_load(bc.gravity, bc.traction_ids, bc.traction, f);
  NewtonStatistics last;
  fem::solve_static(*model.solver, model.dirichlet, f, model.parameters.time.end_time, u, &last);
  return last;
}

std::vector<Tensor<1, 3>> values_at(const Model& model, const VectorType& u,
                                    const std::vector<Point<3>>& points)
{
  VectorType ghosted = model.solver->make_ghosted_vector();
  ghosted = u;
  return PointLocator(*model.solver).values(ghosted, points);
}

/// max over quadrature points of |sigma| (Frobenius) of the neo-Hookean Cauchy stress [Pa].
double max_cauchy_stress(const Model& model, const VectorType& u)
{
  VectorType ghosted = model.solver->make_ghosted_vector();
  ghosted = u;
  const ElasticSolver& solver = *model.solver;
  const dealii::QGauss<3> quadrature(solver.dof_handler().get_fe().degree + 1);
  dealii::FEValues<3> fe_values(solver.mapping(), solver.dof_handler().get_fe(), quadrature,
                                dealii::update_gradients);
  std::vector<Tensor<2, 3>> grad_u(quadrature.size());
  double max_stress = 0.0;
  for (const auto& cell : solver.dof_handler().active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fe_values.reinit(cell);
      fe_values[dealii::FEValuesExtractors::Vector(0)].get_function_gradients(ghosted, grad_u);
      const NeoHookean law(solver.materials().at(cell->material_id()));
      for (const auto& G : grad_u)
        max_stress = std::max(max_stress, law.cauchy_stress(G).norm());
    }
  return dealii::Utilities::MPI::max(max_stress, MPI_COMM_WORLD);
}
} // namespace

TEST(NeoHookeanLaw, ReducesToHookeAtTheReferenceConfiguration)
{
  const Material m; // rubber defaults, nu = 0.47
  const NeoHookean law(m);
  const Tensor<2, 3> zero;
  EXPECT_LT(law.second_piola_kirchhoff(zero).norm(), 1.0e-12 * m.mu());
  EXPECT_LT((law.material_tangent(zero) - hooke(m.lambda(), m.mu())).norm(),
            1.0e-12 * hooke(m.lambda(), m.mu()).norm());
  EXPECT_NEAR(law.energy_density(zero), 0.0, 1.0e-12 * m.mu());
  // J - 1 without cancellation: H = 1e-9 diag(1, 1, -2) + 1e-3 skew is nearly isochoric,
  // J - 1 = 1e-6 ... exactly I_1 + I_2 + I_3 of H.
  const Tensor<2, 3> H({{1.0e-9, 1.0e-3, 0.0}, {-1.0e-3, 1.0e-9, 0.0}, {0.0, 0.0, -2.0e-9}});
  const double expected =
      dealii::determinant(H) + (std::pow(dealii::trace(H), 2) - dealii::trace(H * H)) / 2.0;
  EXPECT_NEAR(NeoHookean::volume_change(H), expected, 1.0e-12 * std::abs(expected));
}

TEST(NeoHookeanLaw, StressAndTangentAreTheDerivativesOfTheEnergy)
{
  // Central differences along a direction dF, h = 1e-6: error O(h^2) ~ 1e-12 relative plus
  // round-off ~ 1e-16 / h; tolerance 1e-7 relative.
  constexpr double h = 1.0e-6, tolerance = 1.0e-7;
  const NeoHookean law(2.0e6, 1.0e6);
  const Tensor<2, 3> H = test_displacement_gradient();
  const Tensor<2, 3> F = Tensor<2, 3>(dealii::unit_symmetric_tensor<3>()) + H;
  const Tensor<2, 3> dF({{0.3, -0.2, 0.1}, {0.05, 0.4, -0.3}, {0.2, 0.1, -0.1}});
  // dW = S : dE, dE = sym(F^T dF)
  const SymmetricTensor<2, 3> dE = dealii::symmetrize(dealii::transpose(F) * dF);
  const double dW = (law.energy_density(H + h * dF) - law.energy_density(H - h * dF)) / (2.0 * h);
  EXPECT_NEAR(dW, law.second_piola_kirchhoff(H) * dE,
              tolerance * std::abs(law.second_piola_kirchhoff(H) * dE));
  // dS = CC : dE
  const SymmetricTensor<2, 3> dS =
      (law.second_piola_kirchhoff(H + h * dF) - law.second_piola_kirchhoff(H - h * dF)) / (2.0 * h);
  const SymmetricTensor<2, 3> expected = law.material_tangent(H) * dE;
  EXPECT_LT((dS - expected).norm(), tolerance * expected.norm());
  // sigma = F S F^T / J, and J from H
  EXPECT_NEAR(1.0 + NeoHookean::volume_change(H), dealii::determinant(F), 1.0e-14);
  const Tensor<2, 3> sigma = F * Tensor<2, 3>(law.second_piola_kirchhoff(H)) *
                             dealii::transpose(F) / dealii::determinant(F);
  EXPECT_LT((Tensor<2, 3>(law.cauchy_stress(H)) - sigma).norm(), 1.0e-12 * sigma.norm());
}

TEST(NeoHookeanLaw, RigidRotationIsStressFree)
{
  // Frame indifference: F = R (90 degrees about z, then 30 degrees about x) gives S = 0, W = 0.
  const double c = std::cos(M_PI / 6.0), s = std::sin(M_PI / 6.0);
  const Tensor<2, 3> Rz({{0.0, -1.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}});
  const Tensor<2, 3> Rx({{1.0, 0.0, 0.0}, {0.0, c, -s}, {0.0, s, c}});
  const Tensor<2, 3> H = Rx * Rz - Tensor<2, 3>(dealii::unit_symmetric_tensor<3>());
  const Material m;
  const NeoHookean law(m);
  EXPECT_LT(law.cauchy_stress(H).norm(), 1.0e-12 * m.mu());
  EXPECT_NEAR(law.energy_density(H), 0.0, 1.0e-12 * m.mu());
}

TEST(Hyperelastic, SmallLoadLimitEqualsLinearSolution)
{
  // Tip load 1e-3 N on the rubber cantilever (nu = 0.47): tip deflection/L ~ 1e-5, so the
  // geometric nonlinearity changes the result by O(1e-5); tolerance 1e-3 relative.
  constexpr double tolerance = 1.0e-3;
  CantileverSpec spec;
  spec.poisson_ratio = rubber_poisson_ratio;
  spec.tip_force = -1.0e-3;
  const CaseSummary linear =
      run_case(CaseParameters::parse(cantilever_prm(spec)), MPI_COMM_WORLD, "");
  const CaseSummary nonlinear = run_case(
      CaseParameters::parse(cantilever_prm(spec, neo_hookean + newton(1))), MPI_COMM_WORLD, "");
  const double difference = (nonlinear.monitor_displacement - linear.monitor_displacement).norm() /
                            linear.monitor_displacement.norm();
  std::cout << "small load: |u_neo - u_lin| / |u_lin| = " << difference << ", "
            << nonlinear.newton_iterations_total << " Newton iterations" << std::endl;
  EXPECT_LT(difference, tolerance);
  EXPECT_NEAR(nonlinear.energy_final / linear.energy_final, 1.0, tolerance);
  EXPECT_EQ(nonlinear.material_model, "neo-Hookean");
  EXPECT_GE(nonlinear.newton_iterations_total, 1u);
}

TEST(Hyperelastic, SmallAmplitudeDynamicsEqualsLinearSolution)
{
  // Generalised-alpha with Rayleigh damping, 10 steps of T1/10 under a suddenly applied tiny tip
  // load: the neo-Hookean step (averaged internal forces, K_0 damping) must reduce to the
  // linear step. Tolerance 1e-3 relative on the final tip displacement.
  constexpr double tolerance = 1.0e-3;
  CantileverSpec spec;
  spec.poisson_ratio = rubber_poisson_ratio;
  spec.tip_force = -1.0e-3;
  const double T1 = 1.0 / euler_bernoulli_first_frequency(spec);
  std::ostringstream time;
  time << "subsection Time\n  set Scheme = generalized alpha\n  set Time step = " << T1 / 10.0
       << "\n  set End time = " << T1 << "\n  set Rayleigh mass coefficient = 0.1"
       << "\n  set Rayleigh stiffness coefficient = 1e-3\nend\n";
  const CaseSummary linear =
      run_case(CaseParameters::parse(cantilever_prm(spec, time.str())), MPI_COMM_WORLD, "");
  const CaseSummary nonlinear =
      run_case(CaseParameters::parse(cantilever_prm(spec, time.str() + neo_hookean + newton(1))),
               MPI_COMM_WORLD, "");
  const double difference = (nonlinear.monitor_displacement - linear.monitor_displacement).norm() /
                            linear.monitor_displacement.norm();
  std::cout << "small-amplitude dynamics: |u_neo - u_lin| / |u_lin| = " << difference << ", "
            << nonlinear.newton_iterations_total << " Newton iterations in " << nonlinear.n_steps
            << " steps" << std::endl;
  EXPECT_LT(difference, tolerance);
  EXPECT_LE(nonlinear.newton_iterations_max, 3u);
}

TEST(Hyperelastic, UniaxialStretchMatchesAnalyticNeoHookean)
{
  // Bar 1 x 0.1 x 0.1 m (nu = 0.47), clamped at x = 0, nominal traction P on the free end face
  // (a dead load = first Piola-Kirchhoff stress P_11). Away from the clamp (x in [0.4, 0.6],
  // 4 widths from it) the state is homogeneous uniaxial stress: F = diag(l, t, t) with
  //   sigma_22 = 0:  mu (t^2 - 1) + lambda ln J = 0,  J = l t^2,
  //   P_11 = (mu (l^2 - 1) + lambda ln J) / l          (neo_hookean.h with F, S diagonal).
  // P is chosen for l = 1.3; the test measures l and t from the FE displacements and compares
  // P with P_11(l_measured) within 1 % (and l, t with the analytic values within 1 %). The linear
  // model (l = 1 + P/E) must miss by more than 1 %.
  constexpr double tolerance = 0.01;
  constexpr double target_stretch = 1.3;
  CantileverSpec spec;
  spec.poisson_ratio = rubber_poisson_ratio;
  const Material m{spec.youngs_modulus, spec.poisson_ratio, spec.density};
  const double lambda = m.lambda(), mu = m.mu();
  const auto lateral_stretch = [&](const double l)
  {
    return bisect([&](const double t) { return mu * (t * t - 1.0) + lambda * std::log(l * t * t); },
                  0.5, 1.0);
  };
  const auto nominal_stress = [&](const double l)
  {
    const double t = lateral_stretch(l);
    return (mu * (l * l - 1.0) + lambda * std::log(l * t * t)) / l;
  };
  const double P = nominal_stress(target_stretch);
  std::ostringstream load;
  load.precision(17);
  load << "subsection Boundary conditions\n  set Traction = " << P << ", 0, 0\nend\n";

  const double x0 = 0.4, x1 = 0.6, half_width = spec.width / 2.0;
  const std::vector<Point<3>> points = {Point<3>(x0, 0, 0), Point<3>(x1, 0, 0),
                                        Point<3>((x0 + x1) / 2.0, half_width, 0)};
  const auto measure = [&](const std::string& extra)
  {
    Model model(cantilever_prm(spec, load.str() + extra), MPI_COMM_WORLD);
    VectorType u = model.solver->make_vector();
    if (model.solver->model() == MaterialModel::linear)
    {
      VectorType f = model.solver->make_vector();
      const auto& bc = model.parameters.boundary;
      model.solver->assemble_load(bc.gravity, bc.traction_ids, bc.traction, f);
      model.solver->solve(0.0, 1.0, f, model.dirichlet_values(0.0), u);
    }
    else
      solve_static(model, u);
    const auto v = values_at(model, u, points);
    return std::array<double, 2>{
        {1.0 + (v[1][0] - v[0][0]) / (x1 - x0), 1.0 + v[2][1] / half_width}};
  };
  const auto [l, t] = measure(neo_hookean + newton(3));
  const auto [l_linear, t_linear] = measure("");
  const double stress_error = std::abs(nominal_stress(l) / P - 1.0);
  std::cout << "uniaxial: P = " << P << " Pa; stretch FE " << l << " (analytic " << target_stretch
            << "), lateral FE " << t << " (analytic " << lateral_stretch(target_stretch)
            << "); |P_analytic(l_FE)/P - 1| = " << stress_error << "; linear model stretch "
            << l_linear
            << ", |P_analytic(l_lin)/P - 1| = " << std::abs(nominal_stress(l_linear) / P - 1.0)
            << std::endl;
  EXPECT_LT(stress_error, tolerance);
  EXPECT_NEAR(l / target_stretch, 1.0, tolerance);
  EXPECT_NEAR(t / lateral_stretch(target_stretch), 1.0, tolerance);
  EXPECT_GT(std::abs(nominal_stress(l_linear) / P - 1.0), tolerance);
}

TEST(Hyperelastic, RigidHubRotationIsStressFree)
{
  // The blade root follows a 90 degree hub rotation about y, no loads: the exact solution is the
  // rigid rotation. Neo-Hookean: tip displacement = (R - I) X_tip within 1e-6 relative and
  // Cauchy stresses <= 1e-6 mu. The linear model's strain (cos(theta) - 1) I is not zero: its tip
  // misses the rotated position by more than 10 % of |(R - I) X_tip|.
  constexpr double position_tolerance = 1.0e-6, stress_tolerance = 1.0e-6;
  constexpr double linear_error_min = 0.1;
  const double theta = M_PI / 2.0, omega = 1.0;
  const Point<3> tip(0.2, 0.0, 0.0);
  std::ostringstream prm;
  prm.precision(17);
  prm << "subsection Geometry\n set Part = blade\n subsection Blade\n  set Element size = 0.02\n"
      << "  set Hub radius = 0.05\n  set Length = 0.15\n  set Width = 0.1\n  set Thickness = 0.01\n"
      << " end\nend\n" << "subsection Material 0\n set Young's modulus = 5e6\n set Poisson's ratio = 0.47\n set Density = 1100\nend\n"
      << "subsection Boundary conditions\n set Clamped boundary ids =\n"
      << " set Hub boundary ids = 0\n set Hub angular velocity = " << omega
      << "\nend\nsubsection Time\n set End time = " << theta / omega
      << "\nend\nsubsection Linear solver\n set Relative tolerance = 1e-12\nend\n"
      << "subsection Output\n set Monitor point = " << tip[0] << ", 0, 0\nend\n";
  HubRotation hub(Point<3>(), Tensor<1, 3>({0.0, 1.0, 0.0}), omega, 0.0);
  hub.set_time(theta / omega);
  dealii::Vector<double> rigid_values(3);
  hub.vector_value(tip, rigid_values);
  const Tensor<1, 3> rigid({rigid_values[0], rigid_values[1], rigid_values[2]});

  // One load step: the static predictor turns the blade with the hub (fem_case.h), Newton then
  // only has to confirm that the turned configuration carries no internal force.
  Model model(prm.str() + neo_hookean + newton(1), MPI_COMM_WORLD);
  VectorType u = model.solver->make_vector();
  const NewtonStatistics stats = solve_static(model, u);
  const double error = (values_at(model, u, {tip})[0] - rigid).norm() / rigid.norm();
  const double mu = model.parameters.materials.materials.at(0).mu();
  const double stress = max_cauchy_stress(model, u);
  const CaseSummary linear = run_case(CaseParameters::parse(prm.str()), MPI_COMM_WORLD, "");
  const double linear_error = (linear.monitor_displacement - rigid).norm() / rigid.norm();
  std::cout << "90 deg hub rotation: neo-Hookean tip error " << error << ", max |sigma|/mu "
            << stress / mu << " (" << stats.iterations << " Newton iteration(s), ||R|| "
            << stats.residual_norms.back() << " N); linear tip error " << linear_error << std::endl;
  EXPECT_LT(error, position_tolerance);
  EXPECT_LT(stress, stress_tolerance * mu);
  EXPECT_GT(linear_error, linear_error_min);
}

TEST(Hyperelastic, LargeDeflectionCantileverMatchesElastica)
{
  // Slender rubber beam (L/h = 20, nu = 0.47, Q2 on 20 x 1 x 1 cells) under a dead tip load with
  // alpha = P L^2 / (E I) = 2: elastica tip deflection delta_v = 0.49 L (linear theory: 0.67 L).
  // Tolerance 3 % of delta_v: shear and the clamped root face (restrained Poisson contraction)
  // make the 3D beam ~1-2 % stiffer than beam theory (see test_cantilever_static.cc); volumetric
  // locking at nu = 0.47 would show as a much stiffer beam. CG + GAMG: BoomerAMG needs ~500
  // CG iterations per solve on this slender nu = 0.47 beam (also in the linear model), GAMG ~125.
  constexpr double tolerance = 0.03;
  constexpr double alpha = 2.0;
  CantileverSpec spec;
  spec.poisson_ratio = rubber_poisson_ratio;
  spec.width = spec.height = 0.05;
  spec.cells_along = 20;
  const double EI = spec.youngs_modulus * spec.width * std::pow(spec.height, 3) / 12.0;
  spec.tip_force = -alpha * EI / (spec.length * spec.length);
  const auto [dh, dv] = elastica_tip(alpha);
  dealii::Timer timer;
  const CaseSummary s = run_case(CaseParameters::parse(cantilever_prm(
                                     spec, neo_hookean + newton(4, 1.0e-8) +
                                               "subsection Linear solver\n  set Preconditioner = "
                                               "gamg\nend\n")),
                                 MPI_COMM_WORLD, "");
  const double fe_dv = -s.monitor_displacement[2] / spec.length;
  const double fe_dh = -s.monitor_displacement[0] / spec.length;
  std::cout << "elastica alpha = 2: tip (dh, dv)/L FE (" << fe_dh << ", " << fe_dv
            << "), elastica (" << dh << ", " << dv << "), rel. error dv " << fe_dv / dv - 1.0
            << ", dh " << fe_dh / dh - 1.0 << "; " << s.newton_iterations_total
            << " Newton iterations in 4 load steps, " << timer.wall_time() << " s" << std::endl;
  EXPECT_NEAR(fe_dv / dv, 1.0, tolerance);
  EXPECT_NEAR(fe_dh / dh, 1.0, 2.0 * tolerance); // the smaller, second-order component
  EXPECT_GT(alpha / 3.0 / dv - 1.0, 0.3);        // linear theory is far off: the case is nonlinear
}

TEST(Hyperelastic, NewtonConvergesQuadratically)
{
  // Rubber cantilever, tip load alpha = P L^2 / (E I) = 0.5 (tip deflection 0.15 L) in one load
  // step from u = 0; residual tolerance 1e-8, increment tolerance 1e-6. Newton with the
  // consistent tangent: <= 8 corrections, and in the last ones above round-off the residual
  // e_k = ||R_k|| / R_ref is squared each time: the order
  //   p = ln(e_{k+1} / e_k) / ln(e_k / e_{k-1}) >= 1.8   (1 = linear convergence, 2 = quadratic).
  // Round-off: residuals below 1e-12 R_ref (100 x the measured floor ~1e-14 R_ref) are left
  // out of the estimate. Measured: p = 4.9; with the geometric stiffness left out of the tangent
  // (an inconsistent tangent) the last order falls to 0.8 and the test fails.
  constexpr unsigned int max_iterations = 8;
  constexpr double min_order = 1.8;
  constexpr double round_off_floor = 1.0e-12;
  CantileverSpec spec;
  spec.poisson_ratio = rubber_poisson_ratio;
  const double EI = spec.youngs_modulus * spec.width * std::pow(spec.height, 3) / 12.0;
  spec.tip_force = -0.5 * EI / (spec.length * spec.length);
  Model model(cantilever_prm(spec, neo_hookean + newton(1, 1.0e-8, 20, 1.0e-6)), MPI_COMM_WORLD);
  VectorType u = model.solver->make_vector();
  const NewtonStatistics stats = solve_static(model, u);
  std::vector<double> e;
  for (const double r : stats.residual_norms)
    e.push_back(r / stats.residual_reference);
  std::cout << "Newton: " << stats.iterations << " iterations, e_k =";
  for (const double x : e)
    std::cout << " " << x;
  std::cout << ", tip deflection " << values_at(model, u, {Point<3>(spec.length, 0, 0)})[0][2]
            << " m" << std::endl;
  EXPECT_LE(stats.iterations, max_iterations);
  std::vector<double> above;
  for (const double x : e)
    if (x > round_off_floor)
      above.push_back(x);
  ASSERT_GE(above.size(), 3u) << "too few iterations above round-off to measure an order";
  const std::size_t k = above.size() - 2;
  const double order = std::log(above[k + 1] / above[k]) / std::log(above[k] / above[k - 1]);
  std::cout << "Newton: last residual ratios " << above[k] / above[k - 1] << ", "
            << above[k + 1] / above[k] << ": order p = " << order << std::endl;
  EXPECT_GE(order, min_order);
}

TEST(Hyperelastic, IterationLimitRaisesNewtonError)
{
  // Same moderate load with Max iterations = 2: Newton cannot meet 1e-10 and must say so,
  // naming the key to change (NewtonError is a runtime_error: exit code 1, not an input error).
  CantileverSpec spec;
  spec.poisson_ratio = rubber_poisson_ratio;
  const double EI = spec.youngs_modulus * spec.width * std::pow(spec.height, 3) / 12.0;
  spec.tip_force = -0.5 * EI / (spec.length * spec.length);
  const CaseParameters p =
      CaseParameters::parse(cantilever_prm(spec, neo_hookean + newton(1, 1.0e-10, 2)));
  try
  {
    run_case(p, MPI_COMM_WORLD, "");
    ADD_FAILURE() << "no NewtonError thrown";
  }
  catch (const NewtonError& e)
  {
    const std::string msg = e.what();
    std::cout << "NewtonError: " << msg << std::endl;
    EXPECT_NE(msg.find("did not converge"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Nonlinear solver/Max iterations = 2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Load steps"), std::string::npos) << msg;
    EXPECT_FALSE(dynamic_cast<const std::invalid_argument*>(&e));
  }
}
} // namespace tuberflow::fem::testing
