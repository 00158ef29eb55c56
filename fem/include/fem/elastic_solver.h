#pragma once
// Elasticity of a 3D solid on a distributed mesh: mass and stiffness matrices, consistent load
// vectors, the Dirichlet-constrained linear solve of (c_M M + c_K K) u = b, and - for the
// neo-Hookean model - the total-Lagrangian internal force, its consistent tangent and the
// Newton-Raphson solve of c_M M u + c_D K_0 u + c_int f_int(u) = b.
//
// Weak form, small strain (Hughes 1987, "The Finite Element Method", ch. 2 and 7):
//   M_ij = int rho N_i . N_j dV,
//   K_ij = int lambda div(N_i) div(N_j) + 2 mu eps(N_i) : eps(N_j) dV,
//   f_i  = int rho g . N_i dV + int_{Gamma_t} t . N_i dA.
// Total-Lagrangian form, finite strain (Bonet & Wood 2008, ch. 8-9; Wriggers 2008, sec. 4.2):
// all integrals over the reference configuration, F = I + Grad u, P = F S (neo_hookean.h),
//   f_int,i = int P : Grad N_i dV = int S : dE_i dV,   dE_i = sym(F^T Grad N_i),
//   K_T,ij  = int dE_i : CC : dE_j + Grad N_i . (S Grad N_j) dV   (material + geometric part),
// M, g and t as above: the loads are dead loads (fixed direction, per reference area/volume).
// For u -> 0, f_int = K u and K_T = K (K_0 = K, the stiffness at the reference configuration).
//
// Element choice: rubber has nu ~ 0.47 (lambda / mu ~ 16). Trilinear Q1 hexahedra lock
// volumetrically and in bending at this ratio; quadratic Q2 (FE_Q(2)) elements with full Gauss
// quadrature represent the near-isochoric bending modes well enough that locking is negligible
// for nu <= 0.49, in the linear and in the neo-Hookean model (tests/fem). A mixed u-p (or F-bar)
// formulation would only be needed as nu -> 0.5.
#include "fem/linear_solver.h"
#include "fem/material.h"
#include "fem/newton_solver.h"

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
  using vector_type = VectorType; ///< for TimeIntegratorT

  /// `dirichlet_ids`: boundaries whose displacement is prescribed (values given per solve).
  /// `model` applies to all cells; `newton` is used by solve_nonlinear() only.
  ElasticSolver(const dealii::parallel::distributed::Triangulation<3>& triangulation,
                const MaterialTable& materials, unsigned int degree,
                const LinearSolverParameters& solver_parameters,
                const std::set<dealii::types::boundary_id>& dirichlet_ids,
                MaterialModel model = MaterialModel::linear, const NewtonParameters& newton = {});

  /// Distributes dofs and assembles M and K. Throws InputError if a cell's material id has no
  /// material.
  void setup();

  MPI_Comm communicator() const { return triangulation_.get_communicator(); }
  const dealii::DoFHandler<3>& dof_handler() const { return dof_handler_; }
  const dealii::Mapping<3>& mapping() const { return mapping_; }
  const MaterialTable& materials() const { return materials_; }
  MaterialModel model() const { return model_; }
  const NewtonParameters& newton_parameters() const { return newton_; }
  const MatrixType& mass_matrix() const { return mass_; }
  /// dst = M src (the integrators' mass product; ReplicatedElasticSolver's uses its cells).
  void mass_vmult(VectorType& dst, const VectorType& src) const { mass_.vmult(dst, src); }
  /// K (= K_0 of the neo-Hookean model: its tangent at u = 0).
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

  /// Newton-Raphson (newton_solver.h) for R(u) = c_M M u + c_D K_0 u + c_int f_int(u) - b = 0
  /// with u = `dirichlet` on the Dirichlet dofs; the incoming u is the initial guess. The first
  /// correction carries the Dirichlet increment (du = u_D - u on those dofs, spread into the body
  /// by the tangent), later ones what is left of it (nothing unless a step was halved); a
  /// correction that inverts an element is halved. Collective. Throws NewtonError if not converged within Nonlinear solver/Max
  /// iterations or if an element stays inverted (det F <= 0).
  NewtonStatistics solve_nonlinear(double c_M, double c_D, double c_int, const VectorType& b,
                                   const DirichletValues& dirichlet, VectorType& u);

  /// f = f_int(u): K u (linear) or int P : Grad N dV (neo-Hookean); all dofs, u locally owned.
  void internal_force(const VectorType& u, VectorType& f) const;

  /// Stored energy [J]: 1/2 u.K u (linear) or int W(F) dV (neo-Hookean); and 1/2 v.M v [J].
  double strain_energy(const VectorType& u) const;
  double kinetic_energy(const VectorType& v) const;

private:
  void assemble_operator(double c_M, double c_K);
  /// BoomerAMG or GAMG (Linear solver/Preconditioner) for the assembled matrix `A`.
  std::unique_ptr<dealii::PETScWrappers::PreconditionBase>
  make_preconditioner(const MatrixType& A) const;
  /// Rigid-body modes of the configuration x = X + u (u = nullptr: X) as near-null space of `A`.
  void attach_rigid_body_modes(MatrixType& A, const VectorType* u) const;
  /// CG on A w = r (w: initial guess in, solution out; stops at ||r - A w|| <= tol ||r||).
  SolveStatistics solve_linear(const MatrixType& A,
                               const dealii::PETScWrappers::PreconditionBase& preconditioner,
                               const VectorType& r, VectorType& w) const;
  /// Cell loop of the neo-Hookean model at `u` (ghosted). Adds
  ///   force = c_M M u + c_D K_0 u + c_int f_int(u)
  /// distributed with `force_constraints`; if `matrix` is given, also the Newton system:
  ///   matrix = c_M M + c_D K_0 + c_int K_T(u),  rhs = -force,  condensed with
  /// `system_constraints` (inhomogeneous ones move the Dirichlet increment into rhs).
  /// Returns false on all ranks if det F <= 0 at a quadrature point of any rank. Collective.
  bool assemble_hyperelastic(double c_M, double c_D, double c_int, const VectorType& u,
                             const dealii::AffineConstraints<double>& force_constraints,
                             VectorType& force, MatrixType* matrix = nullptr,
                             const dealii::AffineConstraints<double>* system_constraints = nullptr,
                             VectorType* rhs = nullptr) const;
  /// Hanging-node constraints plus du = u_D - u on the Dirichlet dofs (u ghosted).
  dealii::AffineConstraints<double> correction_constraints(const DirichletValues& dirichlet,
                                                           const VectorType& u) const;
  /// int W(F) dV (neo-Hookean), u ghosted.
  double hyperelastic_energy(const VectorType& u) const;
  /// If the dofs are numbered node by node (x, y, z), gives hypre the block size 3 and the six
  /// rigid-body modes as near-null space (nodal coarsening + vector interpolation for elasticity).
  void set_up_nodal_amg();

  const dealii::parallel::distributed::Triangulation<3>& triangulation_;
  MaterialTable materials_;
  LinearSolverParameters solver_parameters_;
  std::set<dealii::types::boundary_id> dirichlet_ids_;
  MaterialModel model_;
  NewtonParameters newton_;
  dealii::FESystem<3> fe_;
  dealii::MappingQ1<3> mapping_;
  dealii::DoFHandler<3> dof_handler_;
  dealii::IndexSet locally_owned_;
  dealii::IndexSet locally_relevant_;
  dealii::AffineConstraints<double> constraints_; ///< homogeneous Dirichlet + hanging nodes
  MatrixType mass_;
  MatrixType stiffness_;
  MatrixType operator_; ///< c_M M + c_K K with constrained rows/columns eliminated
  MatrixType tangent_;  ///< Newton matrix c_M M + c_D K_0 + c_int K_T(u) (neo-Hookean only)
  VectorType support_coordinates_; ///< dof i: coordinate i % 3 of its node (nodal AMG only)
  double operator_c_M_ = -1.0;
  double operator_c_K_ = -1.0;
  bool nodal_amg_ = false;
  std::unique_ptr<dealii::PETScWrappers::PreconditionBase> amg_;
  dealii::ConditionalOStream pcout_;
  dealii::TimerOutput timer_;
};
} // namespace tuberflow::fem
