#include "fem/elastic_solver.h"

#include "fem/cell_kernels.h"
#include "fem/input_error.h"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <petscmat.h>
#include <petscpc.h>
#include <petscoptions.h>
#include <petscvec.h>

#include <algorithm>
#include <iostream>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
/// PETSc's smoothed-aggregation AMG (deal.II 9.4 has no wrapper): uses the near-null space
/// attached to the matrix (rigid-body modes), the standard choice for elasticity.
class PreconditionGAMG : public PETScWrappers::PreconditionBase
{
public:
  PreconditionGAMG(const PETScWrappers::MatrixBase& m, const double threshold)
  {
    matrix = static_cast<Mat>(m);
    create_pc();
    PCSetType(pc, PCGAMG);
    const PetscReal thresholds[1] = {threshold};
    PCGAMGSetThreshold(pc, const_cast<PetscReal*>(thresholds), 1);
    PCSetFromOptions(pc);
    PCSetUp(pc);
  }
};
} // namespace

ElasticSolver::ElasticSolver(const parallel::distributed::Triangulation<3>& triangulation,
                             const MaterialTable& materials, const unsigned int degree,
                             const LinearSolverParameters& solver_parameters,
                             const std::set<types::boundary_id>& dirichlet_ids,
                             const MaterialModel model, const NewtonParameters& newton)
  : triangulation_(triangulation), materials_(materials), solver_parameters_(solver_parameters),
    dirichlet_ids_(dirichlet_ids), model_(model), newton_(newton), fe_(FE_Q<3>(degree), 3),
    dof_handler_(triangulation),
    pcout_(std::cout, Utilities::MPI::this_mpi_process(triangulation.get_communicator()) == 0),
    timer_(triangulation.get_communicator(), pcout_, TimerOutput::never, TimerOutput::wall_times)
{
}

void ElasticSolver::setup()
{
  TimerOutput::Scope scope(timer_, "setup");
  // A cell whose material id has no "Material <id>" keys: the same error on every rank.
  int missing = -1;
  for (const auto& cell : triangulation_.active_cell_iterators())
    if (cell->is_locally_owned() && materials_.count(cell->material_id()) == 0)
      missing = std::max(missing, static_cast<int>(cell->material_id()));
  missing = Utilities::MPI::max(missing, communicator());
  if (missing >= 0)
    throw InputError(missing_material_message(static_cast<unsigned int>(missing)));

  dof_handler_.distribute_dofs(fe_);
  locally_owned_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, locally_relevant_);

  constraints_.clear();
  constraints_.reinit(locally_relevant_);
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  for (const auto id : dirichlet_ids_)
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, id,
                                             Functions::ZeroFunction<3>(3), constraints_);
  constraints_.close();

  // keep_constrained_dofs = true: the same pattern holds the unconstrained M and K.
  DynamicSparsityPattern dsp(locally_relevant_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, true);
  SparsityTools::distribute_sparsity_pattern(dsp, locally_owned_, communicator(),
                                             locally_relevant_);
  mass_.reinit(locally_owned_, locally_owned_, dsp, communicator());
  stiffness_.reinit(locally_owned_, locally_owned_, dsp, communicator());
  operator_.reinit(locally_owned_, locally_owned_, dsp, communicator());
  if (model_ != MaterialModel::linear)
    tangent_.reinit(locally_owned_, locally_owned_, dsp, communicator());
  operator_c_M_ = operator_c_K_ = -1.0;
  amg_.reset();
  set_up_nodal_amg();
  assemble_operator(0.0, 1.0);
}

void ElasticSolver::set_up_nodal_amg()
{
  constexpr unsigned int dim = 3;
  // Node-wise numbering: owned range starts at a multiple of 3 and dof i has component i % 3.
  std::array<IndexSet, dim> component_dofs;
  for (unsigned int c = 0; c < dim; ++c)
  {
    ComponentMask mask(dim, false);
    mask.set(c, true);
    component_dofs[c] = DoFTools::extract_dofs(dof_handler_, mask);
  }
  const types::global_dof_index first = locally_owned_.n_elements() > 0 ? *locally_owned_.begin() : 0;
  bool interleaved = locally_owned_.is_contiguous() && first % dim == 0 &&
                     locally_owned_.n_elements() % dim == 0;
  for (const auto i : locally_owned_)
    if (!interleaved || !component_dofs[i % dim].is_element(i))
    {
      interleaved = false;
      break;
    }
  nodal_amg_ = Utilities::MPI::min(interleaved ? 1 : 0, communicator()) == 1;
  if (!nodal_amg_)
    return;

  std::map<types::global_dof_index, Point<dim>> support_points;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support_points);
  support_coordinates_ = make_vector();
  for (const auto i : locally_owned_)
    support_coordinates_[i] = support_points.at(i)[i % dim];
  support_coordinates_.compress(VectorOperation::insert);
  MatSetBlockSize(operator_, dim);
  attach_rigid_body_modes(operator_, nullptr);
  if (model_ != MaterialModel::linear)
    MatSetBlockSize(tangent_, dim);
}

void ElasticSolver::attach_rigid_body_modes(MatrixType& A, const VectorType* u) const
{
  if (!nodal_amg_)
    return;
  constexpr unsigned int dim = 3;
  // Translations and rotations about the current configuration x = X + u: for the tangent of a
  // rotated body the rotations about the reference configuration are no longer near-null.
  VectorType x = support_coordinates_;
  if (u != nullptr)
    x += *u;
  Vec coordinates;
  VecDuplicate(static_cast<const Vec&>(x), &coordinates);
  VecCopy(static_cast<const Vec&>(x), coordinates);
  VecSetBlockSize(coordinates, dim);
  MatNullSpace rigid_body_modes;
  MatNullSpaceCreateRigidBody(coordinates, &rigid_body_modes);
  MatSetNearNullSpace(A, rigid_body_modes);
  MatNullSpaceDestroy(&rigid_body_modes);
  VecDestroy(&coordinates);
}

VectorType ElasticSolver::make_vector() const
{
  return VectorType(locally_owned_, communicator());
}

VectorType ElasticSolver::make_ghosted_vector() const
{
  return VectorType(locally_owned_, locally_relevant_, communicator());
}

void ElasticSolver::assemble_operator(const double c_M, const double c_K)
{
  TimerOutput::Scope scope(timer_, "assemble");
  const bool assemble_mk = operator_c_M_ < 0.0; // M, K assembled once per setup()
  if (assemble_mk)
  {
    mass_ = 0.0;
    stiffness_ = 0.0;
  }
  operator_ = 0.0;

  const QGauss<3> quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature,
                        update_values | update_gradients | update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  FullMatrix<double> cell_mass(n, n), cell_stiffness(n, n), cell_operator(n, n);
  std::vector<types::global_dof_index> dofs(n);
  const AffineConstraints<double> no_constraints;

  for (const auto& cell : dof_handler_.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    fe_values.reinit(cell);
    linear_cell_matrices(fe_values, materials_.at(cell->material_id()), cell_mass, cell_stiffness);
    cell_operator.equ(c_M, cell_mass, c_K, cell_stiffness);
    cell->get_dof_indices(dofs);
    if (assemble_mk)
    {
      no_constraints.distribute_local_to_global(cell_mass, dofs, mass_);
      no_constraints.distribute_local_to_global(cell_stiffness, dofs, stiffness_);
    }
    constraints_.distribute_local_to_global(cell_operator, dofs, operator_);
  }
  if (assemble_mk)
  {
    mass_.compress(VectorOperation::add);
    stiffness_.compress(VectorOperation::add);
  }
  operator_.compress(VectorOperation::add);
  operator_c_M_ = c_M;
  operator_c_K_ = c_K;
  amg_ = make_preconditioner(operator_);
}

std::unique_ptr<PETScWrappers::PreconditionBase>
ElasticSolver::make_preconditioner(const MatrixType& A) const
{
  if (solver_parameters_.preconditioner == PreconditionerType::gamg)
    return std::make_unique<PreconditionGAMG>(A, solver_parameters_.gamg_threshold);
  PETScWrappers::PreconditionBoomerAMG::AdditionalData amg_data;
  amg_data.symmetric_operator = true;
  amg_data.strong_threshold = solver_parameters_.amg_strong_threshold;
  // hypre options through PETSc's options database (read by PCSetFromOptions inside
  // initialize(), cleared afterwards): PMIS coarsening with extended+i interpolation truncated to
  // 4 entries per row keeps the operator complexity of the dense Q2 stencils low (hypre manual,
  // recommended for 3D); nodal coarsening and interpolation of the rigid-body modes for
  // elasticity when the dofs are numbered node by node.
  std::vector<std::pair<const char*, const char*>> options = {
    {"-pc_hypre_boomeramg_coarsen_type", "PMIS"},
    {"-pc_hypre_boomeramg_interp_type", "ext+i"},
    {"-pc_hypre_boomeramg_P_max", "4"}};
  if (nodal_amg_)
  {
    options.emplace_back("-pc_hypre_boomeramg_nodal_coarsen", "6");
    options.emplace_back("-pc_hypre_boomeramg_vec_interp_variant", "2");
  }
  for (const auto& [key, value] : options)
    PetscOptionsSetValue(nullptr, key, value);
  auto boomer_amg = std::make_unique<PETScWrappers::PreconditionBoomerAMG>();
  boomer_amg->initialize(A, amg_data);
  for (const auto& [key, value] : options)
    PetscOptionsClearValue(nullptr, key);
  return boomer_amg;
}

SolveStatistics ElasticSolver::solve_linear(const MatrixType& A,
                                            const PETScWrappers::PreconditionBase& preconditioner,
                                            const VectorType& r, VectorType& w) const
{
  SolveStatistics stats;
  const double r_norm = r.l2_norm();
  if (r_norm == 0.0)
  {
    w = 0.0;
    return stats;
  }
  SolverControl control(solver_parameters_.max_iterations,
                        solver_parameters_.relative_tolerance * r_norm);
  SolverCG<VectorType> cg(control);
  cg.solve(A, w, r, preconditioner);
  stats.iterations = control.last_step();
  stats.residual = control.last_value();
  return stats;
}

void ElasticSolver::assemble_load(const Tensor<1, 3>& gravity,
                                  const std::vector<types::boundary_id>& traction_ids,
                                  const Tensor<1, 3>& traction, VectorType& f) const
{
  f = 0.0;
  const QGauss<3> quadrature(fe_.degree + 1);
  const QGauss<2> face_quadrature(fe_.degree + 1);
  FEValues<3> fe_values(mapping_, fe_, quadrature, update_values | update_JxW_values);
  FEFaceValues<3> fe_face_values(mapping_, fe_, face_quadrature, update_values | update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  Vector<double> cell_f(n);
  std::vector<types::global_dof_index> dofs(n);
  const std::set<types::boundary_id> loaded(traction_ids.begin(), traction_ids.end());
  const AffineConstraints<double> no_constraints;

  for (const auto& cell : dof_handler_.active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    cell_f = 0.0;
    add_cell_load(cell, fe_values, fe_face_values, materials_.at(cell->material_id()).density,
                  gravity, loaded, traction, cell_f);
    cell->get_dof_indices(dofs);
    no_constraints.distribute_local_to_global(cell_f, dofs, f);
  }
  f.compress(VectorOperation::add);
}

SolveStatistics ElasticSolver::solve(const double c_M, const double c_K, const VectorType& b,
                                     const DirichletValues& dirichlet, VectorType& u)
{
  if (c_M != operator_c_M_ || c_K != operator_c_K_)
    assemble_operator(c_M, c_K);
  TimerOutput::Scope scope(timer_, "solve");

  // u = w + u_D: u_D carries the Dirichlet values, w solves the condensed system
  // A w = b - (c_M M + c_K K) u_D with w = 0 on the Dirichlet dofs.
  VectorType u_D = make_vector();
  for (const auto& [dof, value] : dirichlet)
    if (locally_owned_.is_element(dof))
      u_D[dof] = value;
  u_D.compress(VectorOperation::insert);

  VectorType r = make_vector();
  VectorType tmp = make_vector();
  r = b;
  if (c_M != 0.0)
  {
    mass_.vmult(tmp, u_D);
    r.add(-c_M, tmp);
  }
  if (c_K != 0.0)
  {
    stiffness_.vmult(tmp, u_D);
    r.add(-c_K, tmp);
  }
  constraints_.set_zero(r);

  // Initial guess: the incoming u (e.g. a predictor) with the Dirichlet entries removed.
  VectorType w = make_vector();
  w = u;
  constraints_.set_zero(w);
  const SolveStatistics stats = solve_linear(operator_, *amg_, r, w);
  constraints_.distribute(w);
  u = w;
  u += u_D;
  return stats;
}

void ElasticSolver::internal_force(const VectorType& u, VectorType& f) const
{
  if (model_ == MaterialModel::linear)
  {
    stiffness_.vmult(f, u);
    return;
  }
  VectorType u_ghosted = make_ghosted_vector();
  u_ghosted = u;
  f = 0.0;
  const AffineConstraints<double> no_constraints; // all dofs, like K u
  if (!assemble_hyperelastic(0.0, 0.0, 1.0, u_ghosted, no_constraints, f))
    throw NewtonError("fem: internal force requested for an inverted element (det F <= 0)");
}

double ElasticSolver::strain_energy(const VectorType& u) const
{
  if (model_ == MaterialModel::linear)
    return 0.5 * stiffness_.matrix_scalar_product(u, u);
  VectorType u_ghosted = make_ghosted_vector();
  u_ghosted = u;
  return hyperelastic_energy(u_ghosted);
}

double ElasticSolver::kinetic_energy(const VectorType& v) const
{
  return 0.5 * mass_.matrix_scalar_product(v, v);
}
} // namespace tuberflow::fem
