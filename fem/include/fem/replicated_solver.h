#pragma once
// The replicated serial model of a part: the whole mesh on every MPI rank (a serial
// dealii::Triangulation, dealii::SparseMatrix, dealii::Vector), the same equations as the
// distributed ElasticSolver (elastic_solver.h, the element integrals of cell_kernels.h), but each
// operator is factorised once by a sparse Cholesky (sparse_cholesky.h) and reused:
//   linear model: the step operator A = c_M M + c_K K is constant for a fixed time step, so a
//     time step is two mat-vecs (the Newmark right-hand side) and two triangular solves;
//   neo-Hookean model: modified Newton - the factorised tangent J = c_M M + c_D K_0 + c_int K_T(u*)
//     of an earlier iterate u* is kept across iterations and time steps while successive
//     corrections contract in its energy norm, ||du_{k+1}||_J <= theta_max ||du_k||_J
//     (Nonlinear solver/Tangent update contraction; correction_norm() in newton_solver.h);
//     otherwise it is reassembled and refactorised at the current iterate (and if
//     the tangent was kept from an earlier step, the step restarts once from its initial guess
//     with a tangent there, which is the full-Newton path). Converged
//     by the same test as the distributed Newton (newton_solver.h); a modified Newton iteration
//     converges linearly with the rate ||J^-1 (J - J(u))|| instead of quadratically, which is
//     small when the inertia term c_M M dominates J (small time steps) or the deformation changes
//     little between refactorisations (Dennis & Schnabel 1996, sec. 5.4; Wriggers 2008,
//     sec. 5.1.2).
// Every rank computes the same numbers in the same order without communication: the results are
// bitwise identical on every rank and for any number of ranks (the DEM-FEM coupling relies on it).
// Memory and work grow with the fill of the factor, roughly n^(4/3) for 3D meshes with nested
// dissection: intended for parts up to ~1e5 dofs (fem/README.md); larger parts use ElasticSolver.
//
// Dirichlet conditions: the factorised operators are the free-free blocks A_ff; u = w + u_D with
// A_ff w_f = b_f - A_fD u_D (the lifting uses the stored Dirichlet columns of A).
#include "fem/cell_kernels.h"
#include "fem/linear_solver.h"
#include "fem/material.h"
#include "fem/newton_solver.h"
#include "fem/sparse_cholesky.h"

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <map>
#include <set>
#include <vector>

namespace tuberflow::fem
{
/// Prescribed displacement per Dirichlet dof (the same type as the distributed model's).
using DirichletValues = std::map<dealii::types::global_dof_index, double>;

/// Sparse rows of a matrix restricted to a set of rows (the Dirichlet rows or columns).
struct SparseRows
{
  std::vector<dealii::types::global_dof_index> rows;
  std::vector<std::size_t> start; ///< entries of row k: [start[k], start[k + 1])
  std::vector<dealii::types::global_dof_index> columns;
  std::vector<double> values;

  /// sum_k w_k (A x)_{rows[k]} restricted to these rows.
  double weighted_row_sum(const std::vector<double>& weights, const dealii::Vector<double>& x) const;
};

/// Cost of the factorisations (for the benchmark and FemStepStatistics).
struct FactorisationStatistics
{
  unsigned int count = 0;        ///< numeric factorisations so far [-]
  double seconds = 0.0;          ///< their total wall time (assembly of the operator included) [s]
  std::size_t factor_nonzeros = 0; ///< of the current factor [-]
  std::size_t factor_bytes = 0;    ///< of the current factor [bytes]
};

/// One Dirichlet dof: its component, boundary id and support point X (reference configuration).
struct DirichletDof
{
  dealii::types::global_dof_index dof;
  unsigned int component;
  dealii::types::boundary_id boundary_id;
  dealii::Point<3> X;
};

class ReplicatedElasticSolver
{
public:
  using Vector = dealii::Vector<double>;
  using vector_type = Vector; ///< for TimeIntegratorT
  using Matrix = dealii::SparseMatrix<double>;

  /// `triangulation` is a serial mesh, the same on every rank. Dirichlet dofs are those on the
  /// boundaries `dirichlet_ids` (a dof on two of them belongs to the lower id).
  ReplicatedElasticSolver(const dealii::Triangulation<3>& triangulation,
                          const MaterialTable& materials, unsigned int degree,
                          const std::set<dealii::types::boundary_id>& dirichlet_ids,
                          MaterialModel model = MaterialModel::linear,
                          const NewtonParameters& newton = {});

  /// Distributes dofs, assembles M and K. Throws InputError if a cell's material id has no
  /// material.
  void setup();

  const dealii::DoFHandler<3>& dof_handler() const { return dof_handler_; }
  const dealii::Mapping<3>& mapping() const { return mapping_; }
  const MaterialTable& materials() const { return materials_; }
  MaterialModel model() const { return model_; }
  const NewtonParameters& newton_parameters() const { return newton_; }
  const Matrix& mass_matrix() const { return mass_; }
  /// dst = M src: neo-Hookean by the cells' cached mass (add_cell_inertia(), a third of the
  /// work of the assembled matrix, which also stores the zero couplings between components);
  /// linear by the matrix.
  void mass_vmult(Vector& dst, const Vector& src) const;
  const Matrix& stiffness_matrix() const { return stiffness_; } ///< K = K_0
  const std::vector<DirichletDof>& dirichlet_dofs() const { return dirichlet_dofs_; }
  bool is_dirichlet(dealii::types::global_dof_index i) const { return is_dirichlet_[i]; }
  /// Rows of M and K at the Dirichlet dofs (for the support reaction).
  const SparseRows& dirichlet_mass_rows() const { return dirichlet_mass_rows_; }
  const SparseRows& dirichlet_stiffness_rows() const { return dirichlet_stiffness_rows_; }
  const FactorisationStatistics& factorisation_statistics() const { return factorisation_; }

  Vector make_vector() const { return Vector(dof_handler_.n_dofs()); }

  /// f = int rho g . N dV + int_{Gamma_t} t . N dA (as ElasticSolver::assemble_load).
  void assemble_load(const dealii::Tensor<1, 3>& gravity,
                     const std::vector<dealii::types::boundary_id>& traction_ids,
                     const dealii::Tensor<1, 3>& traction, Vector& f) const;

  /// (c_M M + c_K K) u = b with u = `dirichlet` on the Dirichlet dofs (missing ones: 0). The
  /// operator is factorised when (c_M, c_K) change, else the factor is reused; c_K = 0 (the
  /// initial acceleration) is solved by CG with Jacobi instead.
  SolveStatistics solve(double c_M, double c_K, const Vector& b, const DirichletValues& dirichlet,
                        Vector& u);

  /// Modified Newton for c_M M u + c_D K_0 u + c_int f_int(u) = b, u = `dirichlet` on the
  /// Dirichlet dofs, from the incoming u (see the file comment). Throws NewtonError as
  /// ElasticSolver::solve_nonlinear.
  NewtonStatistics solve_nonlinear(double c_M, double c_D, double c_int, const Vector& b,
                                   const DirichletValues& dirichlet, Vector& u);

  /// f = f_int(u) on all dofs: K u (linear) or int P : Grad N dV (neo-Hookean). The
  /// neo-Hookean force of the last residual is remembered: at the same u (bit for bit, e.g. the
  /// converged state, whose f_int the next step's right-hand side needs) it is not recomputed.
  void internal_force(const Vector& u, Vector& f) const;
  /// 1/2 u.K u (linear) or int W(F) dV (neo-Hookean) [J]; 1/2 v.M v [J].
  double strain_energy(const Vector& u) const;
  double kinetic_energy(const Vector& v) const;

  /// The neo-Hookean tangent in use: the iterate it was assembled at and its coefficients, so
  /// that a saved state can restore the very same factor (bitwise reproducible continuation).
  struct TangentState
  {
    Vector u;
    double c_M = -1.0, c_D = -1.0, c_int = -1.0;
    unsigned long long version = 0; ///< increases with every refactorisation
  };
  const TangentState& tangent_state() const { return tangent_; }
  /// Refactorises the tangent at `state` unless it is the current one.
  void restore_tangent(const TangentState& state);

  /// Neo-Hookean model only: from now on the internal force is its first-order expansion about
  /// the state u_0 (a prestressed static equilibrium),
  ///   f_int(u) ~ f_int(u_0) + K_T(u_0) (u - u_0),
  /// with K_T(u_0) its consistent tangent (material and geometric - prestress - stiffness), and
  /// the stored energy W(u_0) + f_int(u_0).du + 1/2 du.K_T(u_0) du, du = u - u_0: small
  /// vibrations about u_0 (Bathe 2014, "Finite Element Procedures", sec. 6.3 and 9.1; Wriggers
  /// 2008, sec. 4.2). The equations are linear, so the step matrix J = c_M M + c_D K_0 +
  /// c_int K_T(u_0) is factorised once for a fixed time step and solve_nonlinear() is one exact
  /// correction: a step costs mat-vecs and two triangular solves instead of Newton iterations
  /// with a cell loop each. Valid while the motion about u_0 is small against the part's size
  /// and the Dirichlet data keep their values of u_0 (coupling/README.md, "Linearised
  /// dynamics"). Throws NewtonError if u_0 has an inverted element.
  /// Called again (Coupled part/Relinearisation distance), it moves the expansion point to the
  /// current state: a piecewise linearisation that follows the slow change of the prestress.
  void linearise_about(const Vector& u0);
  bool linearised() const { return linearised_; }
  const Vector& linearisation_point() const { return linear_u0_; }
  /// Increases with every linearise_about() (a saved state restores its expansion point).
  unsigned long long linearisation_version() const { return linearisation_version_; }
  /// linearise_about(u0) unless `version` is the current one; the version is then `version`.
  void restore_linearisation(const Vector& u0, unsigned long long version);

private:
  /// A_ff factorised, with the free-row entries of A's Dirichlet columns for the lifting.
  struct FactorisedOperator
  {
    SparseCholesky cholesky;
    SparseRows dirichlet_columns; ///< rows = Dirichlet dofs j; entries (i, A_ij), i free
    /// w = A_ff^-1 (r_f - A_fD u_D) on the free dofs, w = u_D on the Dirichlet dofs; r's
    /// Dirichlet entries are ignored. `w` must not alias r or u_D.
    void solve(const Vector& r, const Vector& u_D, Vector& w) const;
  };
  void factorise(const Matrix& A, FactorisedOperator& op);
  /// c_M M u = b (u = u_D on the Dirichlet dofs) by Jacobi-preconditioned CG (the initial
  /// acceleration; not worth a factorisation).
  SolveStatistics solve_mass(double c_M, const Vector& b, const Vector& u_D, Vector& u) const;
  /// f = c_int f_int(u) + c_M M u (all dofs) by the cell loop (the inertia from the cells'
  /// cached mass, add_cell_inertia()); false if det F <= 0 anywhere.
  bool assemble_internal_force(const Vector& u, Vector& f, double c_int = 1.0,
                               double c_M = 0.0) const;
  /// K_T(u) (unconstrained) into `tangent_matrix_`; false if det F <= 0 anywhere.
  bool assemble_tangent(const Vector& u);
  /// Residual R = c_M M u + c_D K u + c_int f_int(u) - b on the free dofs (0 on Dirichlet dofs);
  /// false if an element is inverted.
  bool residual(double c_M, double c_D, double c_int, const Vector& b, const Vector& u,
                Vector& R) const;
  void refactorise_tangent(double c_M, double c_D, double c_int, const Vector& u);
  /// The correction of solve_nonlinear() at u with the factorised tangent: J du = -R on the free
  /// dofs, du = u_D - u on the Dirichlet dofs.
  void newton_correction(const Vector& R, const Vector& u_D, const Vector& u, Vector& du) const;
  /// u += s du and R_new = R(u), s = 1 halved (at most 8 times) while an element is inverted;
  /// returns s (k: the iteration, for the message).
  double apply_correction(double c_M, double c_D, double c_int, const Vector& b, const Vector& du,
                          unsigned int k, Vector& u, Vector& R_new) const;
  /// solve_nonlinear() of the linearised model: one solve with the factorised step matrix.
  NewtonStatistics solve_linearised(double c_M, double c_D, double c_int, const Vector& b,
                                    const Vector& u_D, Vector& u);
  Vector dirichlet_vector(const DirichletValues& dirichlet) const;
  void collect_dirichlet_dofs(const std::set<dealii::types::boundary_id>& ids);
  SparseRows restrict_rows(const Matrix& A, bool free_columns_only) const;

  const dealii::Triangulation<3>& triangulation_;
  MaterialTable materials_;
  std::set<dealii::types::boundary_id> dirichlet_ids_;
  MaterialModel model_;
  NewtonParameters newton_;
  dealii::FESystem<3> fe_;
  dealii::MappingQ1<3> mapping_;
  dealii::DoFHandler<3> dof_handler_;
  dealii::SparsityPattern pattern_;
  Matrix mass_, stiffness_;
  Matrix tangent_matrix_; ///< neo-Hookean: K_T, then the Newton matrix (reused storage)
  ReferenceCellData reference_; ///< neo-Hookean: the cells' quadrature data (force, energy)
  /// The f_int of assemble_internal_force()'s last cell loop and the u it was evaluated at
  /// (internal_force() reuses it at that u); force_valid_ false until the first loop.
  mutable Vector force_u_, force_;
  mutable bool force_valid_ = false;
  std::vector<DirichletDof> dirichlet_dofs_;
  std::vector<bool> is_dirichlet_;
  SparseRows dirichlet_mass_rows_, dirichlet_stiffness_rows_;
  FactorisedOperator operator_; ///< linear: c_M M + c_K K at (operator_c_M_, operator_c_K_)
  double operator_c_M_ = -1.0, operator_c_K_ = -1.0;
  FactorisedOperator tangent_operator_;
  TangentState tangent_;
  /// linearise_about(): u_0, f_int(u_0), W(u_0) and K_T(u_0) (unconstrained).
  bool linearised_ = false;
  Vector linear_u0_, linear_f0_, linear_g0_; ///< g_0 = f_0 - K_T(u_0) u_0
  Vector linear_rhs_, linear_solution_;      ///< solve_linearised's work vectors
  double linear_w0_ = 0.0;
  Matrix linear_tangent_;
  unsigned long long linearisation_version_ = 0;
  unsigned long long next_tangent_version_ = 0; ///< every factorisation gets a new version
  FactorisationStatistics factorisation_;
};
} // namespace tuberflow::fem
