#pragma once
// Reduced linear model of a part (Craig & Bampton 1968, AIAA J. 6:1313, with the clamped
// boundaries moving rigidly): the displacement is sought in the span of m static modes and k
// eigenmodes,
//   u = T z = S g + Phi q,   T = [S Phi],
//   S   : static responses K S_i = 0 (free dofs) to the Dirichlet data patterns b_i - the affine
//         fields u(X) = G X + h per Dirichlet boundary id (12 per id, dependent ones dropped,
//         orthonormalised on the Dirichlet dofs), so every clamp, prescribed translation, hub
//         rotation or rigid motion of the clamps is represented exactly: g_i = b_i . u_D;
//   Phi : the k lowest eigenmodes K phi = omega^2 M phi of the part with all Dirichlet dofs fixed
//         (SLEPc Krylov-Schur, shift-and-invert about 0 with a MUMPS factorisation).
// The equations of motion are projected (Galerkin): M_r = T^T M T, K_r = T^T K T, f_r = T^T f,
// and the same time integrator (time_integrator.h) advances z with g prescribed: the reduced
// model is the full model's scheme restricted to span(T). Since K S_i vanishes on the free dofs
// and Phi on the Dirichlet dofs, S^T K Phi = 0: the static and modal parts couple only through the
// mass, P = Phi^T M S. Error: modal truncation - the load's part orthogonal to the k modes is
// lost; smooth, slow loads are represented well, concentrated or fast ones less
// (tests/coupling_fem states the error against the full model). A step costs O((m + k)^2) plus
// the surface maps, O((m + k) n_surface), independent of the mesh size.
//
// Interface as the other models for TimeIntegratorT (solve, mass_matrix, ...) on reduced vectors
// z; the "Dirichlet values" of solve() are the prescribed coordinates g (indices 0 .. m-1), see
// reduced_dirichlet(). Deterministic and serial: bitwise the same on every rank.
#include "fem/linear_solver.h"
#include "fem/newton_solver.h"
#include "fem/replicated_solver.h"

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/vector.h>

#include <memory>
#include <vector>

namespace tuberflow::fem
{
class ModalModel
{
public:
  using Vector = dealii::Vector<double>;
  using vector_type = Vector; ///< for TimeIntegratorT
  using Matrix = dealii::FullMatrix<double>;

  /// Builds the basis of the linear `full` model (set up) with `n_modes` eigenmodes. Throws
  /// InputError if n_modes exceeds the free dofs, std::runtime_error if SLEPc fails.
  ModalModel(ReplicatedElasticSolver& full, unsigned int n_modes);

  unsigned int n_static() const { return n_static_; } ///< m
  unsigned int n_modes() const { return n_modes_; }   ///< k
  unsigned int size() const { return n_static_ + n_modes_; }
  /// omega_i^2 of the eigenmodes, ascending [1/s^2].
  const std::vector<double>& eigenvalues() const { return eigenvalues_; }
  const ReplicatedElasticSolver& full() const { return full_; }

  Vector make_vector() const { return Vector(size()); }
  MaterialModel model() const { return MaterialModel::linear; }
  const Matrix& mass_matrix() const { return mass_; }      ///< M_r = T^T M T
  void mass_vmult(Vector& dst, const Vector& src) const { mass_.vmult(dst, src); } ///< M_r src
  const Matrix& stiffness_matrix() const { return stiffness_; } ///< K_r = T^T K T
  void internal_force(const Vector& z, Vector& f) const { stiffness_.vmult(f, z); }
  /// (c_M M_r + c_K K_r) z = b with z_i = dirichlet[i] for the static coordinates i < m.
  SolveStatistics solve(double c_M, double c_K, const Vector& b, const DirichletValues& dirichlet,
                        Vector& z);
  /// Not available (the modal model is linear): throws std::logic_error.
  NewtonStatistics solve_nonlinear(double, double, double, const Vector&, const DirichletValues&,
                                   Vector&);
  double strain_energy(const Vector& z) const { return 0.5 * stiffness_.matrix_norm_square(z); }
  double kinetic_energy(const Vector& z_dot) const { return 0.5 * mass_.matrix_norm_square(z_dot); }

  /// g_i = b_i . u_D: the static coordinates of Dirichlet values of the full model (exact for
  /// affine data per boundary id).
  DirichletValues reduced_dirichlet(const DirichletValues& full_values) const;
  /// u = T z (full dofs) and f_r = T^T f.
  void expand(const Vector& z, Vector& u) const;
  void project(const Vector& f, Vector& f_r) const;
  /// The rows of T at the given dofs: R (dofs.size() x size()), x_dofs = R z.
  Matrix rows(const std::vector<dealii::types::global_dof_index>& dofs) const;

private:
  void build_static_modes();
  void build_eigenmodes();
  void project_matrices();

  ReplicatedElasticSolver& full_;
  unsigned int n_modes_;
  unsigned int n_static_ = 0;
  std::vector<Vector> basis_;                    ///< columns of T (full dofs)
  std::vector<std::vector<double>> patterns_;    ///< b_i on the Dirichlet dofs (orthonormal)
  std::vector<double> eigenvalues_;
  Matrix mass_, stiffness_;
  double factor_c_M_ = -1.0, factor_c_K_ = -1.0;
  std::unique_ptr<dealii::LAPACKFullMatrix<double>> factor_; ///< Cholesky of A_qq
};
} // namespace tuberflow::fem
