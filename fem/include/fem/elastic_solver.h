#pragma once
// Small-strain linear elasticity of a 3D solid on a distributed mesh: mass and stiffness matrices,
// consistent load vectors and the Dirichlet-constrained solve of (c_M M + c_K K) u = b.
//
// Weak form (Hughes 1987, "The Finite Element Method", ch. 2 and 7):
//   M_ij = int rho N_i . N_j dV,
//   K_ij = int lambda div(N_i) div(N_j) + 2 mu eps(N_i) : eps(N_j) dV,
//   f_i  = int rho g . N_i dV + int_{Gamma_t} t . N_i dA.
//
// Element choice: rubber has nu ~ 0.47 (lambda / mu ~ 16). Trilinear Q1 hexahedra lock
// volumetrically and in bending at this ratio; quadratic Q2 (FE_Q(2)) elements with full Gauss
// quadrature represent the near-isochoric bending modes well enough that locking is negligible
// for nu <= 0.49. A mixed u-p formulation would only be needed as nu -> 0.5.
#include "fem/linear_solver.h"
#include "fem/material.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>

#include <map>
#include <memory>
#include <set>
#include <vector>

namespace tuberflow::fem
{
using VectorType = dealii::PETScWrappers::MPI::Vector;
using MatrixType = dealii::PETScWrappers::MPI::SparseMatrix;
using DirichletValues = std::map<dealii::types::global_dof_index, double>;

class ElasticSolver
{
public:
  /// `dirichlet_ids`: boundaries whose displacement is prescribed (values given per solve).
  ElasticSolver(const dealii::parallel::distributed::Triangulation<3>& triangulation,
                const MaterialTable& materials, unsigned int degree,
                const LinearSolverParameters& solver_parameters,
                const std::set<dealii::types::boundary_id>& dirichlet_ids);

  /// Distributes dofs and assembles M and K. Throws InputError if a cell's material id has no
  /// material.
  void setup();

  MPI_Comm communicator() const { return triangulation_.get_communicator(); }
  const dealii::DoFHandler<3>& dof_handler() const { return dof_handler_; }
  const dealii::Mapping<3>& mapping() const { return mapping_; }
  const MaterialTable& materials() const { return materials_; }
  const MatrixType& mass_matrix() const { return mass_; }
  const MatrixType& stiffness_matrix() const { return stiffness_; }
  dealii::TimerOutput& timer() { return timer_; }

  /// A zero vector with locally owned entries only / with ghost entries for evaluation.
  VectorType make_vector() const;
  VectorType make_ghosted_vector() const;

  /// f = int rho g . N dV + int_{Gamma_t} t . N dA over the given traction boundaries.
  void assemble_load(const dealii::Tensor<1, 3>& gravity,
                     const std::vector<dealii::types::boundary_id>& traction_ids,
                     const dealii::Tensor<1, 3>& traction, VectorType& f) const;

  /// Solves (c_M M + c_K K) u = b with u = `dirichlet` on the Dirichlet dofs. The incoming u is
  /// the initial guess of CG (stopping at ||r|| <= tol ||b_condensed||). The operator and its AMG
  /// preconditioner are rebuilt only when (c_M, c_K) change.
  SolveStatistics solve(double c_M, double c_K, const VectorType& b, const DirichletValues& dirichlet,
                        VectorType& u);

  /// 1/2 u.K u [J] and 1/2 v.M v [J].
  double strain_energy(const VectorType& u) const;
  double kinetic_energy(const VectorType& v) const;

private:
  void assemble_operator(double c_M, double c_K);
  /// If the dofs are numbered node by node (x, y, z), gives hypre the block size 3 and the six
  /// rigid-body modes as near-null space (nodal coarsening + vector interpolation for elasticity).
  void set_up_nodal_amg();

  const dealii::parallel::distributed::Triangulation<3>& triangulation_;
  MaterialTable materials_;
  LinearSolverParameters solver_parameters_;
  std::set<dealii::types::boundary_id> dirichlet_ids_;
  dealii::FESystem<3> fe_;
  dealii::MappingQ1<3> mapping_;
  dealii::DoFHandler<3> dof_handler_;
  dealii::IndexSet locally_owned_;
  dealii::IndexSet locally_relevant_;
  dealii::AffineConstraints<double> constraints_; ///< homogeneous Dirichlet + hanging nodes
  MatrixType mass_;
  MatrixType stiffness_;
  MatrixType operator_; ///< c_M M + c_K K with constrained rows/columns eliminated
  double operator_c_M_ = -1.0;
  double operator_c_K_ = -1.0;
  bool nodal_amg_ = false;
  std::unique_ptr<dealii::PETScWrappers::PreconditionBase> amg_;
  dealii::ConditionalOStream pcout_;
  dealii::TimerOutput timer_;
};
} // namespace tuberflow::fem
