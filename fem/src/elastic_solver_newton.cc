// ElasticSolver, neo-Hookean model: total-Lagrangian internal force, consistent tangent, stored
// energy and the Newton-Raphson solve (equations in elastic_solver.h and newton_solver.h).
#include "fem/elastic_solver.h"
#include "fem/neo_hookean.h"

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
std::string history(const std::vector<double>& values)
{
  std::ostringstream s;
  s.precision(3);
  for (std::size_t k = 0; k < values.size(); ++k)
    s << (k ? ", " : "") << values[k];
  return s.str();
}

/// A correction that inverts an element is halved at most this many times.
constexpr unsigned int max_step_halvings = 8;

constexpr const char* newton_advice =
    "raise Nonlinear solver/Max iterations, use more Nonlinear solver/Load steps (static) or a "
    "smaller Time/Time step";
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
  const bool with_linear = c_M != 0.0 || c_D != 0.0; // c_M M + c_D K_0 part
  if (with_matrix)
    *matrix = 0.0;

  const QGauss<3> quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature,
                        update_values | update_gradients | update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  const unsigned int n_q = quadrature.size();
  FullMatrix<double> cell_matrix(n, n), cell_linear(n, n);
  Vector<double> cell_force(n), cell_rhs(n), u_cell(n), linear_u(n);
  std::vector<types::global_dof_index> dofs(n);
  std::vector<Tensor<2, 3>> grad_u(n_q);
  std::vector<Tensor<2, 3>> grad_N(n);                // Grad N_i (only row c_i is non-zero)
  std::vector<SymmetricTensor<2, 3>> dE(n), CC_dE(n); // sym(F^T Grad N_i), CC : dE_i
  std::vector<SymmetricTensor<2, 3>> eps(n);          // sym(Grad N_i), for K_0
  std::vector<double> N(n);                           // N_i (of component c_i), for M
  std::vector<Tensor<1, 3>> S_grad_N(n);              // S Grad N_i of component c_i
  std::vector<unsigned int> component(n);
  for (unsigned int i = 0; i < n; ++i)
    component[i] = fe_.system_to_component_index(i).first;
  const FEValuesExtractors::Vector displacement(0);
  const Tensor<2, 3> I = unit_symmetric_tensor<3>();
  bool valid = true;
  // J > 0 everywhere: -1 < J - 1 (NeoHookean::volume_change avoids round-off in 1 + H).

  for (const auto& cell : dof_handler_.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    fe_values.reinit(cell);
    fe_values[displacement].get_function_gradients(u, grad_u);
    const Material& m = materials_.at(cell->material_id());
    const NeoHookean law(m);
    const double lambda = m.lambda(), mu = m.mu();
    cell_matrix = 0.0;
    cell_linear = 0.0;
    cell_force = 0.0;
    for (unsigned int q = 0; q < n_q && valid; ++q)
    {
      const Tensor<2, 3>& H = grad_u[q];
      if (!(NeoHookean::volume_change(H) > -1.0))
      {
        valid = false;
        break;
      }
      const Tensor<2, 3> F = I + H;
      const SymmetricTensor<2, 3> S = law.second_piola_kirchhoff(H);
      const double JxW = fe_values.JxW(q);
      SymmetricTensor<4, 3> CC;
      if (with_matrix)
        CC = law.material_tangent(H);
      for (unsigned int i = 0; i < n; ++i)
      {
        grad_N[i] = fe_values[displacement].gradient(i, q);
        dE[i] = symmetrize(transpose(F) * grad_N[i]);
        if (with_matrix)
        {
          CC_dE[i] = CC * dE[i];
          S_grad_N[i] = S * grad_N[i][component[i]];
        }
        if (with_linear)
        {
          eps[i] = symmetrize(grad_N[i]);
          N[i] = fe_values.shape_value(i, q);
        }
        // f_int,i = int S : dE_i dV
        cell_force(i) += c_int * (S * dE[i]) * JxW;
      }
      if (!with_matrix && !with_linear)
        continue;
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int j = 0; j <= i; ++j)
        {
          const bool same_component = component[i] == component[j];
          if (with_matrix)
          {
            // K_T,ij = dE_i : CC : dE_j + delta_{c_i c_j} Grad N_i . S Grad N_j
            double k = dE[i] * CC_dE[j];
            if (same_component)
              k += grad_N[i][component[i]] * S_grad_N[j];
            cell_matrix(i, j) += c_int * k * JxW;
          }
          if (with_linear)
          {
            // c_M rho N_i . N_j + c_D (lambda div N_i div N_j + 2 mu eps(N_i) : eps(N_j))
            double a =
                c_D == 0.0
                    ? 0.0
                    : c_D * (lambda * trace(eps[i]) * trace(eps[j]) + 2.0 * mu * (eps[i] * eps[j]));
            if (same_component)
              a += c_M * m.density * N[i] * N[j];
            cell_linear(i, j) += a * JxW;
          }
        }
    }
    if (!valid)
      break;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < i; ++j)
      {
        cell_matrix(j, i) = cell_matrix(i, j);
        cell_linear(j, i) = cell_linear(i, j);
      }
    cell->get_dof_indices(dofs);
    if (with_linear)
    {
      cell->get_dof_values(u, u_cell);
      cell_linear.vmult(linear_u, u_cell);
      cell_force += linear_u;
    }
    force_constraints.distribute_local_to_global(cell_force, dofs, force);
    if (with_matrix)
    {
      cell_matrix.add(1.0, cell_linear);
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
    const NeoHookean law(materials_.at(cell->material_id()));
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      // An inverted element has no stored energy: NaN on every rank after the sum.
      energy += NeoHookean::volume_change(grad_u[q]) > -1.0
                    ? law.energy_density(grad_u[q]) * fe_values.JxW(q)
                    : std::numeric_limits<double>::quiet_NaN();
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
    if (!valid && k == 0)
      throw NewtonError("fem: the initial guess of Newton has an inverted element (det F <= 0): "
                        "use more Nonlinear solver/Load steps (static) or a smaller Time/Time "
                        "step");
    if (!valid)
      throw NewtonError("fem: Newton iteration " + std::to_string(k) +
                        " reached an inverted element (det F <= 0) even after " +
                        std::to_string(max_step_halvings) + " step halvings; " + newton_advice);
    force -= b_free; // R(u_k) on the free dofs
    rhs += b_free;
    const double residual = force.l2_norm();
    stats.residual_norms.push_back(residual);
    stats.residual_reference = std::max(stats.residual_reference, residual);
    if (!std::isfinite(residual))
      throw NewtonError("fem: Newton residual is not finite (" + history(stats.residual_norms) +
                        "); " + newton_advice);
    const double u_norm = u.l2_norm();
    if (newton_.verbose)
      pcout_ << "  Newton " << k << ": ||R|| = " << residual << " N"
             << (k > 0 ? ", ||s du|| = " + std::to_string(stats.increment_norms.back()) +
                             " m, s = " + std::to_string(stats.step_lengths.back())
                       : "")
             << std::endl;
    if (k > 0 &&
        newton_.converged(residual, stats.residual_reference, stats.increment_norms.back(), u_norm))
      return stats;
    if (k == newton_.max_iterations)
    {
      std::ostringstream msg;
      msg.precision(3);
      msg << "fem: Newton-Raphson did not converge in Nonlinear solver/Max iterations = "
          << newton_.max_iterations << " iterations: ||R|| = " << residual
          << " N (allowed <= " << newton_.residual_tolerance * stats.residual_reference
          << " N), last ||du|| = " << stats.increment_norms.back()
          << " m (allowed <= " << newton_.increment_tolerance * u_norm << " m); ||R|| history "
          << history(stats.residual_norms) << "; " << newton_advice;
      throw NewtonError(msg.str());
    }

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
