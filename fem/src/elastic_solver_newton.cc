// ElasticSolver, neo-Hookean model: total-Lagrangian internal force, consistent tangent, stored
// energy and the Newton-Raphson solve (equations in elastic_solver.h and newton_solver.h).
#include "fem/elastic_solver.h"
#include "fem/cell_kernels.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
/// A correction that inverts an element is halved at most this many times.
constexpr unsigned int max_step_halvings = 8;

constexpr const char* newton_advice =
    "raise Nonlinear solver/Max iterations, use more Nonlinear solver/Load steps (static) or a "
    "smaller Time/Time step";

/// Throws a NewtonError if Newton iterate k has an inverted element (det F <= 0): the initial
/// guess (k = 0), or a correction still inverting after max_step_halvings halvings.
void require_no_inverted_element(const bool valid, const unsigned int k)
{
  if (!valid && k == 0)
    throw NewtonError("fem: the initial guess of Newton has an inverted element (det F <= 0): "
                      "use more Nonlinear solver/Load steps (static) or a smaller Time/Time "
                      "step");
  if (!valid)
    throw NewtonError("fem: Newton iteration " + std::to_string(k) +
                      " reached an inverted element (det F <= 0) even after " +
                      std::to_string(max_step_halvings) + " step halvings; " + newton_advice);
}

/// Prints ||R|| of Newton iterate k and, after the first, the length of the correction that led
/// to it and its step s.
void print_iterate(const ConditionalOStream& out, const unsigned int k, const double residual,
                   const NewtonStatistics& stats)
{
  out << "  Newton " << k << ": ||R|| = " << residual << " N"
      << (k > 0 ? ", ||s du|| = " + std::to_string(stats.increment_norms.back()) +
                      " m, s = " + std::to_string(stats.step_lengths.back())
                : "")
      << std::endl;
}

/// The error of a Newton solve that reached Nonlinear solver/Max iterations: the last ||R|| and
/// ||du|| against what convergence allows (u_norm = ||u||), and the ||R|| history.
NewtonError not_converged(const NewtonParameters& newton, const double residual,
                          const NewtonStatistics& stats, const double u_norm)
{
  std::ostringstream msg;
  msg.precision(3);
  msg << "fem: Newton-Raphson did not converge in Nonlinear solver/Max iterations = "
      << newton.max_iterations << " iterations: ||R|| = " << residual
      << " N (allowed <= " << newton.residual_tolerance * stats.residual_reference
      << " N), last ||du|| = " << stats.increment_norms.back()
      << " m (allowed <= " << newton.increment_tolerance * u_norm << " m); ||R|| history "
      << stats.residual_history() << "; " << newton_advice;
  return NewtonError(msg.str());
}
} // namespace

bool ElasticSolver::assemble_hyperelastic(const double c_M, const double c_D, const double c_int,
                                          const VectorType& u,
                                          const AffineConstraints<double>& force_constraints,
                                          VectorType& force, MatrixType* matrix,
                                          const AffineConstraints<double>* system_constraints,
                                          VectorType* rhs) const
{
  const bool with_matrix = matrix != nullptr;
  Assert(!with_matrix || (system_constraints != nullptr && rhs != nullptr),
         ExcMessage("the Newton system needs its constraints and right-hand side"));
  if (with_matrix)
    *matrix = 0.0;

  const QGauss<3> quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature,
                        update_values | update_gradients | update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_matrix(n, n);
  Vector<double> cell_force(n), cell_rhs(n), u_cell(n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<Tensor<2, 3>> grad_u(quadrature.size());
  HyperelasticScratch scratch;
  const FEValuesExtractors::Vector displacement(0);
  bool valid = true;

  for (const auto& cell : dof_handler_.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    fe_values.reinit(cell);
    fe_values[displacement].get_function_gradients(u, grad_u);
    cell->get_dof_values(u, u_cell);
    valid = hyperelastic_cell(fe_values, materials_.at(cell->material_id()), grad_u, u_cell, c_M,
                              c_D, c_int, cell_force, with_matrix ? &cell_matrix : nullptr,
                              scratch);
    if (!valid)
      break;
    cell->get_dof_indices(dofs);
    force_constraints.distribute_local_to_global(cell_force, dofs, force);
    if (with_matrix)
    {
      cell_rhs.equ(-1.0, cell_force);
      system_constraints->distribute_local_to_global(cell_matrix, cell_rhs, dofs, *matrix, *rhs);
    }
  }
  force.compress(VectorOperation::add);
  if (with_matrix)
  {
    matrix->compress(VectorOperation::add);
    rhs->compress(VectorOperation::add);
  }
  return Utilities::MPI::min(valid ? 1 : 0, communicator()) == 1;
}

double ElasticSolver::hyperelastic_energy(const VectorType& u) const
{
  const QGauss<3> quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature, update_gradients | update_JxW_values);
  std::vector<Tensor<2, 3>> grad_u(quadrature.size());
  const FEValuesExtractors::Vector displacement(0);
  double energy = 0.0;
  for (const auto& cell : dof_handler_.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    fe_values.reinit(cell);
    fe_values[displacement].get_function_gradients(u, grad_u);
    energy += hyperelastic_cell_energy(fe_values, materials_.at(cell->material_id()), grad_u);
  }
  return Utilities::MPI::sum(energy, communicator());
}

AffineConstraints<double> ElasticSolver::correction_constraints(const DirichletValues& dirichlet,
                                                                const VectorType& u) const
{
  AffineConstraints<double> constraints(locally_relevant_);
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints);
  for (const auto& [dof, value] : dirichlet)
    if (locally_relevant_.is_element(dof) && !constraints.is_constrained(dof))
    {
      constraints.add_line(dof);
      constraints.set_inhomogeneity(dof, value - u(dof));
    }
  constraints.close();
  return constraints;
}

NewtonStatistics ElasticSolver::solve_nonlinear(const double c_M, const double c_D,
                                                const double c_int, const VectorType& b,
                                                const DirichletValues& dirichlet, VectorType& u)
{
  AssertThrow(model_ == MaterialModel::neo_hookean,
              ExcMessage("solve_nonlinear() needs Material model/Model = neo-Hookean"));
  NewtonStatistics stats;
  // Load on the free dofs (no hanging nodes: the meshes are refined globally, see solve()).
  VectorType b_free = b;
  constraints_.set_zero(b_free);
  stats.residual_reference = b_free.l2_norm();

  VectorType u_ghosted = make_ghosted_vector();
  VectorType force = make_vector(), rhs = make_vector(), du = make_vector();
  AffineConstraints<double> step_constraints;
  const auto assemble = [&]()
  {
    TimerOutput::Scope scope(timer_, "assemble nonlinear");
    u_ghosted = u;
    // du = u_D - u_k on the Dirichlet dofs: the first correction carries the prescribed motion
    // into the body through the tangent; afterwards (or after a halved one) what is left.
    step_constraints = correction_constraints(dirichlet, u_ghosted);
    force = 0.0;
    rhs = 0.0;
    return assemble_hyperelastic(c_M, c_D, c_int, u_ghosted, constraints_, force, &tangent_,
                                 &step_constraints, &rhs);
  };
  double step = 1.0;
  for (unsigned int k = 0;; ++k)
  {
    bool valid = assemble();
    // Damping: halve a correction that inverted an element (u = u_{k-1} + step du).
    for (unsigned int h = 0; !valid && k > 0 && h < max_step_halvings; ++h)
    {
      step /= 2.0;
      u.add(-step, du);
      stats.step_lengths.back() = step;
      stats.increment_norms.back() = step * du.l2_norm();
      valid = assemble();
    }
    require_no_inverted_element(valid, k);
    force -= b_free; // R(u_k) on the free dofs
    rhs += b_free;
    const double residual = stats.add_residual(force.l2_norm(), newton_advice);
    const double u_norm = u.l2_norm();
    if (newton_.verbose)
      print_iterate(pcout_, k, residual, stats);
    if (k > 0 &&
        newton_.converged(residual, stats.residual_reference, stats.increment_norms.back(), u_norm))
      return stats;
    if (k == newton_.max_iterations)
      throw not_converged(newton_, residual, stats, u_norm);

    // J(u_k) du = -R(u_k)
    attach_rigid_body_modes(tangent_, &u);
    std::unique_ptr<PETScWrappers::PreconditionBase> preconditioner;
    {
      TimerOutput::Scope scope(timer_, "preconditioner nonlinear");
      preconditioner = make_preconditioner(tangent_);
    }
    SolveStatistics linear;
    {
      TimerOutput::Scope scope(timer_, "solve nonlinear");
      du = 0.0;
      linear = solve_linear(tangent_, *preconditioner, rhs, du);
    }
    step_constraints.distribute(du);
    step = 1.0;
    u += du;
    stats.linear_iterations += linear.iterations;
    stats.step_lengths.push_back(step);
    stats.increment_norms.push_back(du.l2_norm());
    ++stats.iterations;
  }
}
} // namespace tuberflow::fem
