// The neo-Hookean part linearised about a prestressed state (ReplicatedElasticSolver::
// linearise_about, Coupled part/Dynamics = linearised), on a strap pre-stretched between two
// clamps (the Paper 1 rig's compliant belt in small):
//  - the linearised internal force is the first-order Taylor expansion of the neo-Hookean one:
//    its error is second order in the increment (halving the increment divides it by 4);
//  - the linearised strap under a uniform transverse load sags as a tensioned clamped beam with
//    the prestress of the static state (beam-string theory), and the full neo-Hookean strap as
//    that beam with the tension raised by its own sag: the linearisation drops exactly that.
// And two shortcuts of the replicated model on the same strap: its mass product by the cells'
// cached mass is the assembled matrix's, and the internal force it remembers from its last cell
// loop is the force at that state, never at another.
#include "fem/fem_case.h"
#include "fem/part_geometry.h"
#include "fem/replicated_solver.h"

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

namespace
{
using namespace tuberflow::fem;
using dealii::Point;
using dealii::Tensor;

constexpr double pi = 3.14159265358979323846;

/// The strap: L0 x b x h, Q2, clamped at x = 0 (boundary 0), its end x = L0 (boundary 1) moved
/// by eps L0 along x.
struct Strap
{
  double L0 = 1.0, b = 0.05, h = 0.01; // [m]
  unsigned int cells = 32;
  double E = 1.0e7, nu = 0.3, rho = 1000.0; // [Pa], [-], [kg/m^3]
  double eps = 0.01;                        // pre-stretch [-]
  double L() const { return L0 * (1.0 + eps); }
};

CaseParameters strap_parameters(const Strap& s)
{
  std::ostringstream p;
  p.precision(17);
  p << "subsection Geometry\n  set Part = cantilever\n  subsection Cantilever\n"
    << "    set Length = " << s.L0 << "\n    set Width = " << s.b << "\n    set Height = " << s.h
    << "\n    set Cells along length = " << s.cells << "\n    set Cells across = 1\n  end\nend\n"
    << "subsection Material model\n  set Model = neo-Hookean\nend\n"
    << "subsection Material 0\n  set Young's modulus = " << s.E << "\n  set Poisson's ratio = " << s.nu
    << "\n  set Density = " << s.rho << "\nend\n"
    << "subsection Boundary conditions\n  set Clamped boundary ids = 0\n"
    << "  set Prescribed displacement boundary ids = 1\n  set Prescribed displacement = "
    << s.eps * s.L0 << ", 0, 0\n  set Traction boundary ids =\nend\n"
    << "subsection Nonlinear solver\n  set Residual tolerance = 1e-10\n"
    << "  set Increment tolerance = 1e-10\n  set Max iterations = 30\nend\n"
    << "subsection Output\n  set Monitor point = " << 0.5 * s.L0 << ", 0, 0\nend\n";
  return CaseParameters::parse(p.str(), "strap");
}

/// The strap's model, stretched to its static state u0 (no load) in load steps.
struct StretchedStrap
{
  Strap spec;
  CaseParameters p;
  dealii::Triangulation<3> tria;
  std::unique_ptr<ReplicatedElasticSolver> solver;
  DirichletValues dirichlet;
  dealii::Vector<double> u0;

  explicit StretchedStrap(const Strap& s) : spec(s), p(strap_parameters(s))
  {
    create_part_mesh(p.geometry, tria);
    solver = std::make_unique<ReplicatedElasticSolver>(tria, p.materials.materials, p.degree,
                                                       p.boundary.dirichlet_ids(),
                                                       MaterialModel::neo_hookean, p.newton);
    solver->setup();
    u0 = solver->make_vector();
    const dealii::Vector<double> no_load = solver->make_vector();
    constexpr unsigned int load_steps = 5;
    for (unsigned int k = 1; k <= load_steps; ++k)
    {
      const double stretch = s.eps * s.L0 * k / load_steps;
      dirichlet.clear();
      for (const DirichletDof& d : solver->dirichlet_dofs())
        dirichlet[d.dof] = d.boundary_id == 1 && d.component == 0 ? stretch : 0.0;
      solver->solve_nonlinear(0.0, 0.0, 1.0, no_load, dirichlet, u0);
    }
  }

  /// The z displacement of the dof nearest to mid-span on the strap's axis (y = z = 0).
  double mid_span_z(const dealii::Vector<double>& u) const
  {
    std::vector<Point<3>> X(solver->dof_handler().n_dofs());
    dealii::DoFTools::map_dofs_to_support_points(solver->mapping(), solver->dof_handler(), X);
    const Point<3> mid(0.5 * spec.L0, 0.0, 0.0);
    std::size_t best = 0;
    for (std::size_t i = 2; i < X.size(); i += 3) // z components (dofs numbered x, y, z per node)
      if (X[i].distance(mid) < X[best].distance(mid))
        best = i;
    EXPECT_LT(X[best].distance(mid), 1e-12) << "a Q2 node at mid-span";
    return u[best];
  }
};

/// ||f|| over the free dofs.
double free_norm(const ReplicatedElasticSolver& solver, const dealii::Vector<double>& f)
{
  double s = 0.0;
  for (unsigned int i = 0; i < f.size(); ++i)
    if (!solver.is_dirichlet(i))
      s += f[i] * f[i];
  return std::sqrt(s);
}

/// Axial force T = A0 tau_1 / l1 of the compressible neo-Hookean strip,
/// W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2, in uniaxial stretch l1 (lateral stretch t
/// from tau_2 = mu (t^2 - 1) + lambda ln J = 0, J = l1 t^2); also gives t.
double neo_hookean_tension(const Strap& s, double l1, double& t)
{
  const double mu = s.E / (2.0 * (1.0 + s.nu));
  const double lambda = s.E * s.nu / ((1.0 + s.nu) * (1.0 - 2.0 * s.nu));
  double lo = 0.5, hi = 1.0;
  for (int k = 0; k < 200; ++k) // bisection
  {
    t = 0.5 * (lo + hi);
    (mu * (t * t - 1.0) + lambda * std::log(l1 * t * t) > 0.0 ? hi : lo) = t;
  }
  const double tau1 = mu * (l1 * l1 - 1.0) + lambda * std::log(l1 * t * t);
  return s.b * s.h * tau1 / l1;
}

/// Mid-span deflection of a clamped-clamped beam of bending stiffness EI under tension T and a
/// uniform load q per length (Timoshenko & Gere 1961, "Theory of Elastic Stability", sec. 1.11;
/// k = sqrt(T / EI)): d = q L^2 / (8 T) - q L / (2 T k) tanh(k L / 4).
double beam_string_sag(double q, double L, double T, double EI)
{
  const double k = std::sqrt(T / EI);
  return q * L * L / (8.0 * T) - q * L / (2.0 * T * k) * std::tanh(k * L / 4.0);
}

/// The same beam with the tension raised by its own sag (the strap lengthens by 8/3 d^2 / L for
/// a parabolic shape), solved by fixed point.
double sag_with_stretching(const Strap& s, double q)
{
  double d = 0.0;
  for (int k = 0; k < 100; ++k)
  {
    double t = 1.0;
    const double T = neo_hookean_tension(s, (s.L() / s.L0) * (1.0 + 8.0 / 3.0 * std::pow(d / s.L(), 2)), t);
    const double EI = s.E * (s.b * t) * std::pow(s.h * t, 3) / 12.0;
    d = beam_string_sag(q, s.L(), T, EI);
  }
  return d;
}

TEST(Linearised, InternalForceIsTheTaylorExpansionToSecondOrder)
{
  // Increment: a transverse half sine of amplitude a (zero at both clamps) plus an axial quarter
  // of it; the error of the expansion must fall by 4 (2nd order) when a halves, within 10 %.
  constexpr double order_tolerance = 0.1;
  StretchedStrap s(Strap{});
  const ReplicatedElasticSolver& solver = *s.solver;
  std::vector<Point<3>> X(solver.dof_handler().n_dofs());
  dealii::DoFTools::map_dofs_to_support_points(solver.mapping(), solver.dof_handler(), X);
  dealii::Vector<double> w = solver.make_vector();
  for (std::size_t i = 0; i < X.size(); ++i)
    if (!solver.is_dirichlet(i))
      w[i] = (i % 3 == 2 ? 1.0 : i % 3 == 0 ? 0.25 : 0.0) * std::sin(pi * X[i][0] / s.spec.L0);

  const std::array<double, 3> amplitudes{{0.02, 0.01, 0.005}}; // [m]
  std::array<dealii::Vector<double>, 3> f_full;
  dealii::Vector<double> f0 = solver.make_vector();
  solver.internal_force(s.u0, f0);
  for (std::size_t k = 0; k < amplitudes.size(); ++k)
  {
    dealii::Vector<double> u = s.u0;
    u.add(amplitudes[k], w);
    solver.internal_force(u, f_full[k]);
  }
  s.solver->linearise_about(s.u0);
  ASSERT_TRUE(solver.linearised());
  std::array<double, 3> error{};
  for (std::size_t k = 0; k < amplitudes.size(); ++k)
  {
    dealii::Vector<double> u = s.u0, f_lin = solver.make_vector();
    u.add(amplitudes[k], w);
    solver.internal_force(u, f_lin);
    dealii::Vector<double> change = f_full[k];
    change -= f0;
    f_lin -= f_full[k];
    error[k] = free_norm(solver, f_lin) / free_norm(solver, change);
    std::cout << "linearised: a = " << amplitudes[k] << " m, |f_lin - f_int| / |f_int - f_0| = "
              << error[k] << std::endl;
  }
  // relative error ~ a: halving a halves the relative error (the absolute error quarters)
  for (std::size_t k = 1; k < amplitudes.size(); ++k)
    EXPECT_NEAR(error[k - 1] / error[k], 2.0, 2.0 * order_tolerance);
  EXPECT_LT(error.back(), 0.05);
  // a linearised state is its own expansion point: f(u0) = f_int(u0)
  dealii::Vector<double> f_at_u0 = solver.make_vector();
  solver.internal_force(s.u0, f_at_u0);
  f_at_u0 -= f0;
  EXPECT_LT(free_norm(solver, f_at_u0), 1e-12 * free_norm(solver, f0) + 1e-12);
}

TEST(Linearised, StrapSagsAsTheBeamStringOfItsPrestress)
{
  // A body load of twice the weight, q = rho A0 g per reference length (q L0 / L per current
  // length), normal to the strap. Linearised model against beam-string theory with the static
  // state's tension; the full neo-Hookean model against the same theory with the sag's own
  // stretching: both within 1 % (Q2, 64 cells resolve the clamps' boundary layer 1/k = 29 mm).
  // The two theories differ by ~10 % here: the test tells the two models apart.
  constexpr double tolerance = 0.01;
  Strap spec;
  spec.cells = 64;
  constexpr double g = 2.0 * 9.81; // [m/s^2]
  const double q = spec.rho * spec.b * spec.h * g * spec.L0 / spec.L();

  double t = 1.0;
  const double T0 = neo_hookean_tension(spec, spec.L() / spec.L0, t);
  const double EI0 = spec.E * (spec.b * t) * std::pow(spec.h * t, 3) / 12.0;
  const double d_linear = beam_string_sag(q, spec.L(), T0, EI0);
  const double d_stretching = sag_with_stretching(spec, q);

  StretchedStrap full(spec), lin(spec);
  Tensor<1, 3> gravity;
  gravity[2] = -g;
  dealii::Vector<double> f = full.solver->make_vector();
  full.solver->assemble_load(gravity, {}, Tensor<1, 3>(), f);
  dealii::Vector<double> u_full = full.u0, u_lin = lin.u0;
  constexpr unsigned int load_steps = 4;
  for (unsigned int k = 1; k <= load_steps; ++k)
  {
    dealii::Vector<double> f_k = f;
    f_k *= static_cast<double>(k) / load_steps;
    full.solver->solve_nonlinear(0.0, 0.0, 1.0, f_k, full.dirichlet, u_full);
  }
  lin.solver->linearise_about(lin.u0);
  const NewtonStatistics stats = lin.solver->solve_nonlinear(0.0, 0.0, 1.0, f, lin.dirichlet, u_lin);
  EXPECT_EQ(stats.iterations, 1u) << "the linearised model is one solve";

  const double s_full = -full.mid_span_z(u_full), s_lin = -lin.mid_span_z(u_lin);
  std::cout << "sag: T0 = " << T0 << " N; linearised " << 1e3 * s_lin << " mm (theory "
            << 1e3 * d_linear << "), neo-Hookean " << 1e3 * s_full << " mm (theory with stretching "
            << 1e3 * d_stretching << ")" << std::endl;
  EXPECT_NEAR(s_lin / d_linear, 1.0, tolerance);
  EXPECT_NEAR(s_full / d_stretching, 1.0, tolerance);
  EXPECT_GT(d_linear / d_stretching - 1.0, 3.0 * tolerance) << "the theories must differ";
}
} // namespace

TEST(ReplicatedModel, CellMassProductIsTheAssembledMatrix)
{
  // mass_vmult (rho m (x) I per cell) against the CSR product of the assembled consistent mass,
  // and the kinetic energy against 1/2 v.M v: 1e-12 relative (round-off), at a random v.
  StretchedStrap s(Strap{});
  const ReplicatedElasticSolver& solver = *s.solver;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  dealii::Vector<double> v = solver.make_vector(), by_cells = solver.make_vector(),
                         by_matrix = solver.make_vector();
  for (double& x : v)
    x = uniform(rng); // [m/s]
  solver.mass_vmult(by_cells, v);
  solver.mass_matrix().vmult(by_matrix, v);
  const double scale = by_matrix.linfty_norm();
  by_cells -= by_matrix;
  EXPECT_LT(by_cells.linfty_norm(), 1e-12 * scale);
  const double T = 0.5 * solver.mass_matrix().matrix_scalar_product(v, v);
  EXPECT_NEAR(solver.kinetic_energy(v), T, 1e-12 * T);
}

TEST(ReplicatedModel, RememberedInternalForceBelongsToItsState)
{
  // internal_force() at the state of the last cell loop returns the remembered force. A state
  // one dof and delta = 1 nm away must get its own force: at that dof it differs by
  // K_T,ii delta, at least half of K_0,ii delta at the 1 % pre-stretch (round-off: 1e-14 of the
  // 50 N tension, far below); a state evaluated again after another gets the same bits.
  StretchedStrap s(Strap{});
  const ReplicatedElasticSolver& solver = *s.solver;
  std::size_t free_dof = 0;
  while (solver.is_dirichlet(free_dof))
    ++free_dof;
  dealii::Vector<double> u_a = s.u0, u_b = s.u0;
  constexpr double delta = 1e-9; // [m]
  u_b[free_dof] += delta;
  dealii::Vector<double> f_a = solver.make_vector(), f_b = solver.make_vector(),
                         f_a_again = solver.make_vector(), f_b_again = solver.make_vector();
  solver.internal_force(u_a, f_a);
  solver.internal_force(u_b, f_b);
  EXPECT_GT(std::abs(f_b[free_dof] - f_a[free_dof]),
            0.5 * solver.stiffness_matrix().diag_element(free_dof) * delta);
  solver.internal_force(u_a, f_a_again);
  solver.internal_force(u_a, f_a_again); // from memory
  solver.internal_force(u_b, f_b_again);
  for (unsigned int i = 0; i < f_a.size(); ++i)
  {
    ASSERT_EQ(f_a[i], f_a_again[i]) << "dof " << i;
    ASSERT_EQ(f_b[i], f_b_again[i]) << "dof " << i;
  }
}
