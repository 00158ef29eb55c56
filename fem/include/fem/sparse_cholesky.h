#pragma once
// Sparse Cholesky factorisation A = L L^T (P A P^T, fill-reducing permutation P) of a symmetric
// positive definite deal.II SparseMatrix, for solves with one operator many times: factorise once,
// then every solve is two triangular solves (forward L y = P b, backward L^T z = y, x = P^T z).
//
// Library: CHOLMOD (SuiteSparse; Chen, Davis, Hager & Rajamanickam 2008, ACM TOMS 35:22), already
// a dependency of deal.II (it links SuiteSparse for UMFPACK). Why CHOLMOD and not UMFPACK
// (deal.II's SparseDirectUMFPACK): an LU factorisation ignores the symmetry and stores and
// applies L and U, about twice the memory and the triangular-solve work of L L^T; measured on the
// pintle belt in tests/benchmarks/fem_belt.sh. Ordering: CHOLMOD's default (AMD, and METIS nested
// dissection if AMD's fill is large; the better one is kept).
//
// Determinism: the factorisation and the solves are sequential and use the reference BLAS of the
// machine, so the same matrix gives bitwise the same solution on every MPI rank (the replicated
// FEM model relies on this). With a multithreaded BLAS (OpenBLAS) the rounding can depend on the
// thread count; run every rank with the same number of BLAS threads.
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace tuberflow::fem
{
class SparseCholesky
{
public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Symbolic analysis (ordering, elimination tree) and numeric factorisation of the symmetric
  /// matrix A (only its lower triangle is read). If `fixed` is given, the rows and columns i with
  /// fixed[i] are replaced by those of A_ii I (Dirichlet dofs: the factorised operator is then
  /// the free-free block A_ff, block-diagonal with the fixed dofs). Throws std::runtime_error if
  /// the matrix is not positive definite. `same_pattern`: A has the sparsity pattern (and
  /// `fixed`) of the previous factorisation, whose ordering and symbolic factor are then reused.
  void factorise(const dealii::SparseMatrix<double>& A, const std::vector<bool>* fixed = nullptr,
                 bool same_pattern = false);
  bool factorised() const;

  /// x = A^-1 b (x may be b).
  void solve(const dealii::Vector<double>& b, dealii::Vector<double>& x) const;
  /// In place: b <- A^-1 b.
  void solve(dealii::Vector<double>& b) const;
  /// For deal.II algorithms that take an inverse operator (e.g. ArpackSolver): dst = A^-1 src.
  void vmult(dealii::Vector<double>& dst, const dealii::Vector<double>& src) const { solve(src, dst); }

  std::size_t n() const;
  /// Non-zeros of the factor L [-] and the memory of L [bytes] (values and indices).
  std::size_t factor_nonzeros() const;
  std::size_t factor_bytes() const;
  /// Floating-point operations of the last numeric factorisation [-].
  double factorisation_flops() const;

private:
  /// A's upper triangle in CHOLMOD's CSC form (fixed rows and columns dropped), with the map of
  /// every entry of M to its place (Data::slot) for a refactorisation of the same pattern.
  void build_upper_triangle(const dealii::SparseMatrix<double>& M, const std::vector<bool>* fixed);

  struct Data;
  std::unique_ptr<Data> data_;
};
} // namespace tuberflow::fem
