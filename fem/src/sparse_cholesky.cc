#include "fem/sparse_cholesky.h"

#include <cholmod.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tuberflow::fem
{
struct SparseCholesky::Data
{
  cholmod_common common;
  cholmod_sparse* A = nullptr;   ///< upper triangle in CSC, kept for a refactorisation
  /// For every entry of the deal.II matrix in its iteration order (row by row), its place in
  /// A's values, or -1 if A does not hold it (upper part, a fixed row or column): a
  /// refactorisation of the same pattern only copies the values through it.
  std::vector<std::ptrdiff_t> slot;
  cholmod_factor* L = nullptr;
  cholmod_dense* X = nullptr;    ///< solve2 workspaces, reused between solves
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;
  std::size_t n = 0;
  double flops = 0.0;

  Data()
  {
    cholmod_l_start(&common);
    // Simplicial LL' (row by row), not supernodal (dense BLAS blocks), for every matrix: the
    // replicated model's parts are thin and small, their supernodes tiny, and the simplicial
    // factorisation measured faster on every bundled part (a full-Newton step, fem_part_bench:
    // Paper 1 strap, 999 dofs, 4.0 -> 3.5 ms; the strap refined to 10,875 dofs, 114 -> 98 ms;
    // Paper 2 blade, 1,377 dofs, 32 -> 24 ms; coupling belt, 6,471 dofs, the same). LL', the
    // kind of factor the supernodal one was; a non-positive pivot stops it with
    // CHOLMOD_NOT_POSDEF (tests/fem/test_sparse_cholesky.cc).
    common.supernodal = CHOLMOD_SIMPLICIAL;
    common.final_ll = 1;
  }
  ~Data()
  {
    cholmod_l_free_dense(&X, &common);
    cholmod_l_free_dense(&Y, &common);
    cholmod_l_free_dense(&E, &common);
    cholmod_l_free_factor(&L, &common);
    cholmod_l_free_sparse(&A, &common);
    cholmod_l_finish(&common);
  }

  void check(const std::string& what) const
  {
    if (common.status == CHOLMOD_NOT_POSDEF)
      throw std::runtime_error("fem::SparseCholesky: the matrix is not positive definite (" + what +
                               ", column " + std::to_string(L != nullptr ? L->minor : 0) + ")");
    if (common.status < CHOLMOD_OK)
      throw std::runtime_error("fem::SparseCholesky: CHOLMOD " + what + " failed with status " +
                               std::to_string(common.status));
  }
};

SparseCholesky::SparseCholesky() : data_(std::make_unique<Data>()) {}
SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::factorised() const { return data_->L != nullptr && data_->common.status == CHOLMOD_OK; }
std::size_t SparseCholesky::n() const { return data_->n; }

namespace
{
/// The values of M into A through `slot` (Data::slot): the same pattern as when it was built.
void refill_values(const dealii::SparseMatrix<double>& M, const std::vector<std::ptrdiff_t>& slot,
                   double* x)
{
  std::size_t o = 0;
  for (std::size_t i = 0; i < M.m(); ++i)
    for (auto it = M.begin(i); it != M.end(i); ++it, ++o)
      if (slot[o] >= 0)
        x[slot[o]] = it->value();
}
} // namespace

void SparseCholesky::factorise(const dealii::SparseMatrix<double>& M, const std::vector<bool>* fixed,
                               const bool same_pattern)
{
  Data& d = *data_;
  const std::size_t n = M.m();
  const bool reuse = same_pattern && d.L != nullptr && d.A != nullptr && d.n == n &&
                     d.slot.size() == M.n_nonzero_elements();
  if (reuse)
    refill_values(M, d.slot, static_cast<double*>(d.A->x));
  else
  {
    build_upper_triangle(M, fixed);
    d.L = cholmod_l_analyze(d.A, &d.common);
    d.check("analysis");
  }
  cholmod_l_factorize(d.A, d.L, &d.common);
  d.check("factorisation");
  d.flops = d.common.fl;
}

void SparseCholesky::build_upper_triangle(const dealii::SparseMatrix<double>& M,
                                          const std::vector<bool>* fixed)
{
  Data& d = *data_;
  const std::size_t n = M.m();
  const auto kept = [&](const std::size_t i, const std::size_t j) {
    return fixed == nullptr || (!(*fixed)[i] && !(*fixed)[j]);
  };
  // Column i of the upper triangle (CSC) = the entries j <= i of CSR row i (M is symmetric).
  // deal.II stores the diagonal first in each row, the rest ascending: the diagonal goes last so
  // that the row indices of every column are sorted, as CHOLMOD's `sorted` flag states.
  std::size_t nnz = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (auto it = M.begin(i); it != M.end(i); ++it)
      nnz += it->column() < i && kept(i, it->column()) ? 1 : 0;
  nnz += n;
  cholmod_l_free_factor(&d.L, &d.common);
  cholmod_l_free_sparse(&d.A, &d.common);
  d.A = cholmod_l_allocate_sparse(n, n, nnz, /*sorted*/ 1, /*packed*/ 1, /*stype: upper*/ 1,
                                  CHOLMOD_REAL, &d.common);
  d.check("allocation");
  d.n = n;
  d.slot.assign(M.n_nonzero_elements(), -1);
  auto* p = static_cast<SuiteSparse_long*>(d.A->p);
  auto* row = static_cast<SuiteSparse_long*>(d.A->i);
  auto* x = static_cast<double*>(d.A->x);
  std::size_t k = 0, o = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    p[i] = k;
    std::ptrdiff_t diagonal = -1;
    for (auto it = M.begin(i); it != M.end(i); ++it, ++o)
      if (it->column() < i && kept(i, it->column()))
      {
        row[k] = it->column();
        x[k] = it->value();
        d.slot[o] = static_cast<std::ptrdiff_t>(k++);
      }
      else if (it->column() == i)
        diagonal = static_cast<std::ptrdiff_t>(o);
    if (diagonal < 0)
      throw std::logic_error("fem::SparseCholesky: row " + std::to_string(i) +
                             " lacks its diagonal entry");
    row[k] = i;
    d.slot[diagonal] = static_cast<std::ptrdiff_t>(k);
    x[k++] = M.diag_element(i);
  }
  p[n] = k;
}

void SparseCholesky::solve(const dealii::Vector<double>& b, dealii::Vector<double>& x) const
{
  Data& d = *data_;
  if (!factorised())
    throw std::logic_error("fem::SparseCholesky::solve() before factorise()");
  cholmod_dense B;
  B.nrow = d.n;
  B.ncol = 1;
  B.nzmax = d.n;
  B.d = d.n;
  B.x = const_cast<double*>(b.begin());
  B.z = nullptr;
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_l_solve2(CHOLMOD_A, d.L, &B, nullptr, &d.X, nullptr, &d.Y, &d.E, &d.common);
  d.check("solve");
  if (x.size() != d.n)
    x.reinit(d.n, true);
  const auto* solution = static_cast<const double*>(d.X->x);
  std::copy(solution, solution + d.n, x.begin());
}

void SparseCholesky::solve(dealii::Vector<double>& b) const
{
  solve(b, b); // solve2 reads B before it writes its own workspace X
}

std::size_t SparseCholesky::factor_nonzeros() const
{
  const cholmod_factor* L = data_->L;
  if (L == nullptr)
    return 0;
  return L->is_super ? L->xsize : L->nzmax;
}

std::size_t SparseCholesky::factor_bytes() const
{
  const cholmod_factor* L = data_->L;
  if (L == nullptr)
    return 0;
  // values + row indices (simplicial) or values + supernode index lists (supernodal)
  return factor_nonzeros() * sizeof(double) +
         (L->is_super ? L->ssize : L->nzmax) * sizeof(SuiteSparse_long);
}

double SparseCholesky::factorisation_flops() const { return data_->flops; }
} // namespace tuberflow::fem
