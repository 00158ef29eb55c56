#include "fem/replicated_solver.h"

#include "fem/cell_kernels.h"
#include "fem/input_error.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/diagonal_matrix.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
/// A correction that inverts an element is halved at most this many times (as the distributed
/// Newton, elastic_solver_newton.cc).
constexpr unsigned int max_step_halvings = 8;

/// The mass solve (solve_mass): relative residual and iteration limit of CG. M + Jacobi has a
/// condition number of O(10) for Q2 hexahedra, so 1e-13 takes a few dozen iterations.
constexpr double mass_solver_tolerance = 1.0e-13;
constexpr unsigned int mass_solver_max_iterations = 1000;

constexpr const char* newton_advice =
  "raise Nonlinear solver/Max iterations, lower Nonlinear solver/Tangent update contraction "
  "(0 = full Newton) or use a smaller Time/Time step";

/// Adds a correction of length `step` and the residual R_new it left to `stats` (R_ref grows
/// with the largest ||R||); returns ||R_new||, or throws if it is not finite.
double record_correction(const double step, const Vector<double>& du, const Vector<double>& R_new,
                         NewtonStatistics& stats)
{
  ++stats.iterations;
  stats.step_lengths.push_back(step);
  stats.increment_norms.push_back(step * du.l2_norm());
  return stats.add_residual(R_new.l2_norm(), newton_advice);
}

/// The error of a Newton solve that ran out of corrections: its residual history and advice.
NewtonError not_converged(const NewtonParameters& newton, const NewtonStatistics& stats)
{
  std::ostringstream msg;
  msg.precision(3);
  msg << "fem: modified Newton did not converge in Nonlinear solver/Max iterations = "
      << newton.max_iterations << " iterations: ||R|| = " << stats.residual_norms.back()
      << " N (allowed <= " << newton.residual_tolerance * stats.residual_reference
      << " N); ||R|| history " << stats.residual_history() << "; " << newton_advice;
  return NewtonError(msg.str());
}
} // namespace

double SparseRows::weighted_row_sum(const std::vector<double>& weights, const Vector<double>& x) const
{
  double sum = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k)
  {
    double row_value = 0.0;
    for (std::size_t e = start[k]; e < start[k + 1]; ++e)
      row_value += values[e] * x[columns[e]];
    sum += weights[k] * row_value;
  }
  return sum;
}

ReplicatedElasticSolver::ReplicatedElasticSolver(const Triangulation<3>& triangulation,
                                                 const MaterialTable& materials,
                                                 const unsigned int degree,
                                                 const std::set<types::boundary_id>& dirichlet_ids,
                                                 const MaterialModel model,
                                                 const NewtonParameters& newton)
  : triangulation_(triangulation), materials_(materials), dirichlet_ids_(dirichlet_ids),
    model_(model), newton_(newton), fe_(FE_Q<3>(degree), 3), dof_handler_(triangulation)
{
}

void ReplicatedElasticSolver::setup()
{
  force_valid_ = false;
  for (const auto& cell : triangulation_.active_cell_iterators())
    if (materials_.count(cell->material_id()) == 0)
      throw InputError(missing_material_message(cell->material_id()));
  dof_handler_.distribute_dofs(fe_);
  const types::global_dof_index n = dof_handler_.n_dofs();
  DynamicSparsityPattern dsp(n);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp);
  pattern_.copy_from(dsp);
  mass_.reinit(pattern_);
  stiffness_.reinit(pattern_);

  const QGauss<3> quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature,
                        update_values | update_gradients | update_JxW_values);
  const unsigned int n_cell = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_mass(n_cell, n_cell), cell_stiffness(n_cell, n_cell);
  std::vector<types::global_dof_index> dofs(n_cell);
  for (const auto& cell : dof_handler_.active_cell_iterators())
  {
    fe_values.reinit(cell);
    linear_cell_matrices(fe_values, materials_.at(cell->material_id()), cell_mass, cell_stiffness);
    cell->get_dof_indices(dofs);
    mass_.add(dofs, cell_mass);
    stiffness_.add(dofs, cell_stiffness);
  }
  collect_dirichlet_dofs(dirichlet_ids_);
  dirichlet_mass_rows_ = restrict_rows(mass_, false);
  dirichlet_stiffness_rows_ = restrict_rows(stiffness_, false);
  if (model_ != MaterialModel::linear)
  {
    tangent_matrix_.reinit(pattern_);
    reference_.reinit(dof_handler_, mapping_, quadrature);
  }
  operator_c_M_ = operator_c_K_ = -1.0;
  tangent_ = TangentState();
}

void ReplicatedElasticSolver::collect_dirichlet_dofs(const std::set<types::boundary_id>& ids)
{
  const types::global_dof_index n = dof_handler_.n_dofs();
  is_dirichlet_.assign(n, false);
  dirichlet_dofs_.clear();
  std::vector<Point<3>> support_points(n);
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support_points);
  std::vector<types::global_dof_index> face_dofs(fe_.n_dofs_per_face());
  for (const auto id : ids) // ascending: a dof on two boundaries belongs to the lower id
    for (const auto& cell : dof_handler_.active_cell_iterators())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
        {
          cell->face(f)->get_dof_indices(face_dofs);
          for (unsigned int k = 0; k < face_dofs.size(); ++k)
            if (const auto i = face_dofs[k]; !is_dirichlet_[i])
            {
              is_dirichlet_[i] = true;
              dirichlet_dofs_.push_back(
                {i, fe_.face_system_to_component_index(k).first, id, support_points[i]});
            }
        }
  std::sort(dirichlet_dofs_.begin(), dirichlet_dofs_.end(),
            [](const DirichletDof& a, const DirichletDof& b) { return a.dof < b.dof; });
}

SparseRows ReplicatedElasticSolver::restrict_rows(const Matrix& A, const bool free_columns_only) const
{
  SparseRows rows;
  rows.start.push_back(0);
  for (const DirichletDof& d : dirichlet_dofs_)
  {
    rows.rows.push_back(d.dof);
    for (auto it = A.begin(d.dof); it != A.end(d.dof); ++it)
      if (!free_columns_only || !is_dirichlet_[it->column()])
      {
        rows.columns.push_back(it->column());
        rows.values.push_back(it->value());
      }
    rows.start.push_back(rows.columns.size());
  }
  return rows;
}

void ReplicatedElasticSolver::factorise(const Matrix& A, FactorisedOperator& op)
{
  Timer timer;
  // By symmetry, the free-row entries of Dirichlet column j are the free-column entries of row j.
  op.dirichlet_columns = restrict_rows(A, true);
  // Every operator of this model has the pattern of M and K: the analysis of an earlier
  // factorisation of `op` is reused.
  op.cholesky.factorise(A, &is_dirichlet_, op.cholesky.factorised());
  ++factorisation_.count;
  factorisation_.seconds += timer.wall_time();
  factorisation_.factor_nonzeros = op.cholesky.factor_nonzeros();
  factorisation_.factor_bytes = op.cholesky.factor_bytes();
}

void ReplicatedElasticSolver::FactorisedOperator::solve(const Vector& r, const Vector& u_D,
                                                        Vector& w) const
{
  w = r;
  const SparseRows& c = dirichlet_columns;
  for (std::size_t k = 0; k < c.rows.size(); ++k)
  {
    const double value = u_D[c.rows[k]];
    if (value != 0.0)
      for (std::size_t e = c.start[k]; e < c.start[k + 1]; ++e)
        w[c.columns[e]] -= c.values[e] * value; // r_f - A_fD u_D
    w[c.rows[k]] = 0.0;
  }
  cholesky.solve(w);
  for (std::size_t k = 0; k < c.rows.size(); ++k)
    w[c.rows[k]] = u_D[c.rows[k]];
}

ReplicatedElasticSolver::Vector
ReplicatedElasticSolver::dirichlet_vector(const DirichletValues& dirichlet) const
{
  Vector u_D = make_vector();
  for (const auto& [dof, value] : dirichlet)
    u_D[dof] = value;
  return u_D;
}

void ReplicatedElasticSolver::assemble_load(const Tensor<1, 3>& gravity,
                                            const std::vector<types::boundary_id>& traction_ids,
                                            const Tensor<1, 3>& traction, Vector& f) const
{
  f.reinit(dof_handler_.n_dofs());
  const QGauss<3> quadrature(fe_.degree + 1);
  const QGauss<2> face_quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature, update_values | update_JxW_values);
  FEFaceValues<3> fe_face_values(mapping_, fe_, face_quadrature, update_values | update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  Vector cell_f(n);
  std::vector<types::global_dof_index> dofs(n);
  const std::set<types::boundary_id> loaded(traction_ids.begin(), traction_ids.end());
  for (const auto& cell : dof_handler_.active_cell_iterators())
  {
    cell_f = 0.0;
    add_cell_load(cell, fe_values, fe_face_values, materials_.at(cell->material_id()).density,
                  gravity, loaded, traction, cell_f);
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < n; ++i)
      f[dofs[i]] += cell_f[i];
  }
}

SolveStatistics ReplicatedElasticSolver::solve(const double c_M, const double c_K, const Vector& b,
                                               const DirichletValues& dirichlet, Vector& u)
{
  SolveStatistics stats;
  const Vector u_D = dirichlet_vector(dirichlet);
  if (c_K == 0.0)
    return solve_mass(c_M, b, u_D, u);
  if (c_M != operator_c_M_ || c_K != operator_c_K_)
  {
    Timer timer;
    Matrix A(pattern_);
    A.copy_from(mass_);
    A *= c_M;
    A.add(c_K, stiffness_);
    factorisation_.seconds += timer.wall_time();
    factorise(A, operator_);
    operator_c_M_ = c_M;
    operator_c_K_ = c_K;
  }
  operator_.solve(b, u_D, u);
  stats.iterations = 1; // one direct solve
  return stats;
}

SolveStatistics ReplicatedElasticSolver::solve_mass(const double c_M, const Vector& b,
                                                    const Vector& u_D, Vector& u) const
{
  // c_M M u = b, used once (the initial acceleration): CG with the diagonal of M as
  // preconditioner (M is spectrally equivalent to its diagonal; Wathen 1987) instead of a second
  // factorisation. u = w + u_D, c_M M_ff w_f = b_f - c_M M_fD u_D.
  Vector r = b, Mu_D = make_vector();
  mass_.vmult(Mu_D, u_D);
  r.add(-c_M, Mu_D);
  for (const DirichletDof& d : dirichlet_dofs_)
    r[d.dof] = 0.0;
  SolveStatistics stats;
  u = 0.0;
  const double r_norm = r.l2_norm();
  if (r_norm > 0.0)
  {
    // The operator: c_M M on the free dofs, identity on the Dirichlet dofs (r and w are 0 there).
    struct FreeMass
    {
      const Matrix& M;
      const std::vector<DirichletDof>& fixed;
      double c;
      void vmult(Vector& dst, const Vector& src) const
      {
        Vector s = src;
        for (const DirichletDof& d : fixed)
          s[d.dof] = 0.0;
        M.vmult(dst, s);
        dst *= c;
        for (const DirichletDof& d : fixed)
          dst[d.dof] = src[d.dof];
      }
    } op{mass_, dirichlet_dofs_, c_M};
    Vector diagonal_inverse = make_vector();
    for (types::global_dof_index i = 0; i < diagonal_inverse.size(); ++i)
      diagonal_inverse[i] = is_dirichlet_[i] ? 1.0 : 1.0 / (c_M * mass_.diag_element(i));
    const DiagonalMatrix<Vector> jacobi(diagonal_inverse);
    SolverControl control(mass_solver_max_iterations, mass_solver_tolerance * r_norm);
    SolverCG<Vector> cg(control);
    cg.solve(op, u, r, jacobi);
    stats.iterations = control.last_step();
    stats.residual = control.last_value();
  }
  u += u_D;
  return stats;
}

bool ReplicatedElasticSolver::assemble_internal_force(const Vector& u, Vector& f,
                                                      const double c_int, const double c_M) const
{
  if (linearised_) // c_int (f_int(u_0) + K_T(u_0) (u - u_0)) + c_M M u
  {
    Vector du = u;
    du -= linear_u0_;
    f.reinit(dof_handler_.n_dofs());
    linear_tangent_.vmult(f, du);
    f += linear_f0_;
    f *= c_int;
    if (c_M != 0.0)
    {
      mass_.vmult(du, u);
      f.add(c_M, du);
    }
    return true;
  }
  f.reinit(dof_handler_.n_dofs());
  force_valid_ = false;
  force_.reinit(dof_handler_.n_dofs());
  const unsigned int n = reference_.dofs_per_cell;
  // (the cell loop allocates nothing else)
  std::vector<double> u_cell(n), cell_force(n), cell_inertia(n);
  for (std::size_t cell = 0; cell < reference_.n_cells(); ++cell)
  {
    const types::global_dof_index* dofs = &reference_.dofs[cell * n];
    for (unsigned int i = 0; i < n; ++i)
      u_cell[i] = u[dofs[i]];
    const Material& material = materials_.at(reference_.material[cell]);
    if (!hyperelastic_cell_force(reference_, cell, material, u_cell.data(), 1.0, cell_force.data()))
      return false;
    std::fill(cell_inertia.begin(), cell_inertia.end(), 0.0);
    if (c_M != 0.0)
      add_cell_inertia(reference_, cell, c_M, material.density, u_cell.data(), cell_inertia.data());
    for (unsigned int i = 0; i < n; ++i)
    {
      force_[dofs[i]] += cell_force[i];
      f[dofs[i]] += c_int * cell_force[i] + cell_inertia[i];
    }
  }
  force_u_ = u;
  force_valid_ = true;
  return true;
}

void ReplicatedElasticSolver::mass_vmult(Vector& dst, const Vector& src) const
{
  if (model_ == MaterialModel::linear) // no cached cell data
  {
    mass_.vmult(dst, src);
    return;
  }
  dst.reinit(dof_handler_.n_dofs());
  const unsigned int n = reference_.dofs_per_cell;
  std::vector<double> src_cell(n), dst_cell(n);
  for (std::size_t cell = 0; cell < reference_.n_cells(); ++cell)
  {
    const types::global_dof_index* dofs = &reference_.dofs[cell * n];
    for (unsigned int i = 0; i < n; ++i)
      src_cell[i] = src[dofs[i]];
    std::fill(dst_cell.begin(), dst_cell.end(), 0.0);
    add_cell_inertia(reference_, cell, 1.0, materials_.at(reference_.material[cell]).density,
                     src_cell.data(), dst_cell.data());
    for (unsigned int i = 0; i < n; ++i)
      dst[dofs[i]] += dst_cell[i];
  }
}

bool ReplicatedElasticSolver::assemble_tangent(const Vector& u)
{
  if (linearised_)
  {
    tangent_matrix_.copy_from(linear_tangent_);
    return true;
  }
  tangent_matrix_ = 0.0;
  const QGauss<3> quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature, update_gradients | update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  Vector cell_force(n), u_cell(n);
  FullMatrix<double> cell_matrix(n, n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<Tensor<2, 3>> grad_u(quadrature.size());
  HyperelasticScratch scratch;
  const FEValuesExtractors::Vector displacement(0);
  for (const auto& cell : dof_handler_.active_cell_iterators())
  {
    fe_values.reinit(cell);
    fe_values[displacement].get_function_gradients(u, grad_u);
    if (!hyperelastic_cell(fe_values, materials_.at(cell->material_id()), grad_u, u_cell, 0.0, 0.0,
                           1.0, cell_force, &cell_matrix, scratch))
      return false;
    cell->get_dof_indices(dofs);
    tangent_matrix_.add(dofs, cell_matrix);
  }
  return true;
}

bool ReplicatedElasticSolver::residual(const double c_M, const double c_D, const double c_int,
                                       const Vector& b, const Vector& u, Vector& R) const
{
  if (!assemble_internal_force(u, R, c_int, c_M))
    return false;
  if (c_D != 0.0)
  {
    Vector tmp = make_vector();
    stiffness_.vmult(tmp, u);
    R.add(c_D, tmp);
  }
  R -= b;
  for (const DirichletDof& d : dirichlet_dofs_)
    R[d.dof] = 0.0;
  return true;
}

void ReplicatedElasticSolver::refactorise_tangent(const double c_M, const double c_D,
                                                  const double c_int, const Vector& u)
{
  Timer timer;
  if (!assemble_tangent(u))
    throw NewtonError("fem: the tangent is requested at a state with an inverted element "
                      "(det F <= 0); " + std::string(newton_advice));
  // J = c_M M + c_D K_0 + c_int K_T(u)
  tangent_matrix_ *= c_int;
  tangent_matrix_.add(c_M, mass_);
  tangent_matrix_.add(c_D, stiffness_);
  factorisation_.seconds += timer.wall_time();
  try
  {
    factorise(tangent_matrix_, tangent_operator_);
  }
  catch (const std::runtime_error& e)
  {
    throw NewtonError(std::string(e.what()) + ": the Newton tangent is indefinite (past a limit "
                      "point, or too large a step); " + newton_advice);
  }
  tangent_.u = u;
  tangent_.c_M = c_M;
  tangent_.c_D = c_D;
  tangent_.c_int = c_int;
  tangent_.version = ++next_tangent_version_;
}

void ReplicatedElasticSolver::linearise_about(const Vector& u0)
{
  AssertThrow(model_ == MaterialModel::neo_hookean,
              ExcMessage("linearise_about() needs Material model/Model = neo-Hookean"));
  linearised_ = false;
  if (!assemble_internal_force(u0, linear_f0_) || !assemble_tangent(u0))
    throw NewtonError("fem: the state to linearise about has an inverted element (det F <= 0)");
  linear_w0_ = strain_energy(u0);
  if (linear_tangent_.empty()) // storage once; a re-linearisation only copies the values
    linear_tangent_.reinit(pattern_);
  linear_tangent_.copy_from(tangent_matrix_);
  linear_u0_ = u0;
  linear_g0_ = linear_f0_;
  Vector t = make_vector();
  linear_tangent_.vmult(t, u0);
  linear_g0_ -= t;
  linearised_ = true;
  ++linearisation_version_;
  tangent_ = TangentState(); // the next solve factorises J with K_T(u_0)
}

void ReplicatedElasticSolver::restore_linearisation(const Vector& u0, const unsigned long long version)
{
  if (version == linearisation_version_)
    return;
  linearise_about(u0);
  linearisation_version_ = version;
}

NewtonStatistics ReplicatedElasticSolver::solve_linearised(const double c_M, const double c_D,
                                                           const double c_int, const Vector& b,
                                                           const Vector& u_D, Vector& u)
{
  // c_M M u + c_D K_0 u + c_int (f_0 + K_T0 (u - u_0)) = b  <=>  J u = b - c_int g_0,
  // g_0 = f_0 - K_T0 u_0: one solve with the factorised J, no residual needed.
  if (tangent_.version == 0 || tangent_.c_M != c_M || tangent_.c_D != c_D || tangent_.c_int != c_int)
    refactorise_tangent(c_M, c_D, c_int, u);
  linear_rhs_ = b; // work vectors kept between steps (no allocation per step)
  linear_rhs_.add(-c_int, linear_g0_);
  tangent_operator_.solve(linear_rhs_, u_D, linear_solution_);
  double increment = 0.0;
  for (unsigned int i = 0; i < u.size(); ++i)
    increment += (linear_solution_[i] - u[i]) * (linear_solution_[i] - u[i]);
  u.swap(linear_solution_);
  NewtonStatistics stats;
  stats.iterations = 1;
  stats.step_lengths.push_back(1.0);
  stats.increment_norms.push_back(std::sqrt(increment));
  return stats;
}

void ReplicatedElasticSolver::restore_tangent(const TangentState& state)
{
  if (state.version == tangent_.version)
    return;
  if (state.version == 0) // no tangent yet
  {
    tangent_ = state;
    return;
  }
  refactorise_tangent(state.c_M, state.c_D, state.c_int, state.u);
  tangent_.version = state.version; // the very same factor (deterministic refactorisation)
}

void ReplicatedElasticSolver::newton_correction(const Vector& R, const Vector& u_D, const Vector& u,
                                                Vector& du) const
{
  // J du = -R on the free dofs, du = u_D - u on the Dirichlet dofs.
  Vector minus_R = R, du_D = make_vector();
  minus_R *= -1.0;
  for (const DirichletDof& d : dirichlet_dofs_)
    du_D[d.dof] = u_D[d.dof] - u[d.dof];
  tangent_operator_.solve(minus_R, du_D, du);
}

double ReplicatedElasticSolver::apply_correction(const double c_M, const double c_D,
                                                 const double c_int, const Vector& b,
                                                 const Vector& du, const unsigned int k, Vector& u,
                                                 Vector& R_new) const
{
  // u = u_k + s du; a correction that inverts an element is halved.
  double step = 1.0;
  u += du;
  bool valid = residual(c_M, c_D, c_int, b, u, R_new);
  for (unsigned int h = 0; !valid && h < max_step_halvings; ++h)
  {
    step /= 2.0;
    u.add(-step, du);
    valid = residual(c_M, c_D, c_int, b, u, R_new);
  }
  if (!valid)
    throw NewtonError("fem: modified Newton iteration " + std::to_string(k) +
                      " reached an inverted element (det F <= 0) even after " +
                      std::to_string(max_step_halvings) + " step halvings; " + newton_advice);
  return step;
}

NewtonStatistics ReplicatedElasticSolver::solve_nonlinear(const double c_M, const double c_D,
                                                          const double c_int, const Vector& b,
                                                          const DirichletValues& dirichlet,
                                                          Vector& u)
{
  AssertThrow(model_ == MaterialModel::neo_hookean,
              ExcMessage("solve_nonlinear() needs Material model/Model = neo-Hookean"));
  if (linearised_)
    return solve_linearised(c_M, c_D, c_int, b, dirichlet_vector(dirichlet), u);
  NewtonStatistics stats;
  Vector b_free = b;
  for (const DirichletDof& d : dirichlet_dofs_)
    b_free[d.dof] = 0.0;
  const Vector u_D = dirichlet_vector(dirichlet), u_start = u;
  Vector R = make_vector(), R_new = make_vector(), du = make_vector();
  // The contraction monitor (newton_solver.h, correction_norm()): the J-norm of the last
  // correction and the version of the tangent J it was computed with (0: none to compare with,
  // e.g. the first correction of a start, which carries the Dirichlet increment).
  double last_norm = 0.0;
  unsigned long long last_version = 0;
  bool first_of_start = true;
  const auto start = [&]() { // from the initial guess, R_ref = max(||b||, ||R(u_start)||)
    u = u_start;
    if (!residual(c_M, c_D, c_int, b, u, R))
      throw NewtonError("fem: the initial guess of Newton has an inverted element (det F <= 0): "
                        "use a smaller Time/Time step");
    stats.residual_norms.push_back(R.l2_norm());
    stats.residual_reference = std::max(b_free.l2_norm(), stats.residual_norms.back());
    last_version = 0;
    first_of_start = true;
  };
  start();
  const double theta_max = newton_.tangent_update_contraction;
  bool restarted = false, tangent_of_this_step = false;
  const auto refactorise_here = [&]()
  {
    refactorise_tangent(c_M, c_D, c_int, u);
    tangent_of_this_step = true;
  };
  for (unsigned int k = 0;; ++k)
  {
    if (k == newton_.max_iterations)
      throw not_converged(newton_, stats);
    // Full Newton (theta_max = 0): a new tangent at every iterate, the first too.
    if (theta_max == 0.0 || tangent_.version == 0 || tangent_.c_M != c_M || tangent_.c_D != c_D ||
        tangent_.c_int != c_int)
      refactorise_here();
    newton_correction(R, u_D, u, du);
    double norm = correction_norm(du, R);
    // Poor contraction, ||du_k||_J > theta_max ||du_{k-1}||_J with one kept J: the kept tangent
    // is too far from J(u). One kept from an earlier step may have led to a poor iterate: the
    // step restarts from its initial guess with a tangent there (the full-Newton path), once; a
    // tangent of this step is refactorised here and the correction recomputed.
    if (last_version == tangent_.version && norm > theta_max * last_norm)
    {
      if (!tangent_of_this_step && !restarted)
      {
        restarted = true;
        start();
        refactorise_here();
        continue;
      }
      refactorise_here();
      newton_correction(R, u_D, u, du);
      norm = correction_norm(du, R);
    }
    const double step = apply_correction(c_M, c_D, c_int, b, du, k, u, R_new);
    const double res_new = record_correction(step, du, R_new, stats);
    if (newton_.converged(res_new, stats.residual_reference, stats.increment_norms.back(),
                          u.l2_norm()))
      return stats;
    // The next correction is compared with this one, unless this one carried the Dirichlet
    // increment (the first of a start) or was damped.
    last_version = first_of_start || step != 1.0 ? 0 : tangent_.version;
    last_norm = norm;
    first_of_start = false;
    R.swap(R_new);
  }
}

void ReplicatedElasticSolver::internal_force(const Vector& u, Vector& f) const
{
  if (model_ == MaterialModel::linear)
  {
    stiffness_.vmult(f, u);
    return;
  }
  if (!linearised_ && force_valid_ && force_u_.size() == u.size() &&
      std::equal(u.begin(), u.end(), force_u_.begin()))
  {
    f = force_; // the very numbers the cell loop would give at this u
    return;
  }
  if (!assemble_internal_force(u, f))
    throw NewtonError("fem: internal force requested for an inverted element (det F <= 0)");
}

double ReplicatedElasticSolver::strain_energy(const Vector& u) const
{
  if (model_ == MaterialModel::linear)
    return 0.5 * stiffness_.matrix_scalar_product(u, u);
  if (linearised_) // W(u_0) + f_0.du + 1/2 du.K_T(u_0) du
  {
    Vector du = u;
    du -= linear_u0_;
    return linear_w0_ + linear_f0_ * du + 0.5 * linear_tangent_.matrix_scalar_product(du, du);
  }
  const unsigned int n = reference_.dofs_per_cell;
  std::vector<double> u_cell(n);
  double energy = 0.0;
  for (std::size_t cell = 0; cell < reference_.n_cells(); ++cell)
  {
    for (unsigned int i = 0; i < n; ++i)
      u_cell[i] = u[reference_.dofs[cell * n + i]];
    energy += hyperelastic_cell_energy(reference_, cell, materials_.at(reference_.material[cell]),
                                       u_cell.data());
  }
  return energy;
}

double ReplicatedElasticSolver::kinetic_energy(const Vector& v) const
{
  Vector Mv = make_vector();
  mass_vmult(Mv, v);
  return 0.5 * (v * Mv);
}
} // namespace tuberflow::fem
