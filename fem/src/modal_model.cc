#include "fem/modal_model.h"

#include "fem/input_error.h"

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/slepc_solver.h>
#include <deal.II/lac/slepc_spectral_transformation.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <petscoptions.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
/// A Dirichlet data pattern is dropped when Gram-Schmidt leaves less than this fraction of its
/// norm: it is (to round-off) a combination of the kept ones (e.g. G_ix X_x on the face X_x = c is
/// c times the translation h_i).
constexpr double dependent_pattern_fraction = 1.0e-8;
/// Affine patterns per Dirichlet boundary id: the 9 entries of G and the 3 of h in u = G X + h.
constexpr unsigned int patterns_per_boundary = 12;
/// SLEPc: relative residual of the eigenpairs and iteration limit.
constexpr double eigen_tolerance = 1.0e-10;
constexpr unsigned int eigen_max_iterations = 1000;

double dot(const std::vector<double>& a, const std::vector<double>& b)
{
  return std::inner_product(a.begin(), a.end(), b.begin(), 0.0);
}
} // namespace

ModalModel::ModalModel(ReplicatedElasticSolver& full, const unsigned int n_modes)
  : full_(full), n_modes_(n_modes)
{
  AssertThrow(full.model() == MaterialModel::linear,
              ExcMessage("the modal model reduces the linear model only"));
  const std::size_t n_free = full.dof_handler().n_dofs() - full.dirichlet_dofs().size();
  require(n_modes >= 1 && n_modes < n_free, "Coupled part/Modes", n_modes,
          "1 .. " + std::to_string(n_free - 1) + " (the free dofs of the part, minus one)");
  build_static_modes();
  build_eigenmodes();
  project_matrices();
}

void ModalModel::build_static_modes()
{
  const std::vector<DirichletDof>& dofs = full_.dirichlet_dofs();
  std::set<types::boundary_id> ids;
  for (const DirichletDof& d : dofs)
    ids.insert(d.boundary_id);
  for (const auto id : ids)
    for (unsigned int p = 0; p < patterns_per_boundary; ++p)
    {
      // u_c(X) = delta_{c i} X_j (p = 3 i + j < 9) or delta_{c i} (p = 9 + i) on boundary `id`.
      std::vector<double> b(dofs.size(), 0.0);
      for (std::size_t j = 0; j < dofs.size(); ++j)
        if (dofs[j].boundary_id == id)
        {
          const unsigned int i = p < 9 ? p / 3 : p - 9;
          if (dofs[j].component == i)
            b[j] = p < 9 ? dofs[j].X[p % 3] : 1.0;
        }
      const double norm_before = std::sqrt(dot(b, b));
      if (norm_before == 0.0)
        continue;
      for (unsigned int pass = 0; pass < 2; ++pass) // Gram-Schmidt twice (Giraud et al. 2005)
        for (const auto& kept : patterns_)
        {
          const double projection = dot(kept, b);
          for (std::size_t j = 0; j < b.size(); ++j)
            b[j] -= projection * kept[j];
        }
      const double norm = std::sqrt(dot(b, b));
      if (norm < dependent_pattern_fraction * norm_before)
        continue;
      for (double& value : b)
        value /= norm;
      patterns_.push_back(b);
    }
  n_static_ = patterns_.size();
  // S_i: K S_i = 0 on the free dofs, S_i = b_i on the Dirichlet dofs (the factorised K of the
  // replicated model).
  const Vector zero = full_.make_vector();
  for (const auto& b : patterns_)
  {
    DirichletValues data;
    for (std::size_t j = 0; j < dofs.size(); ++j)
      data.emplace_hint(data.end(), dofs[j].dof, b[j]);
    Vector S = full_.make_vector();
    full_.solve(0.0, 1.0, zero, data, S);
    basis_.push_back(std::move(S));
  }
}

void ModalModel::build_eigenmodes()
{
  // K_ff phi = omega^2 M_ff phi on the free dofs, the k eigenvalues nearest 0: SLEPc
  // Krylov-Schur (Stewart 2001) with shift-and-invert about 0 (the operator K_ff^-1 M_ff; its
  // largest eigenvalues 1/omega^2 converge first), K_ff factorised by MUMPS (Cholesky).
  const auto& K = full_.stiffness_matrix();
  const auto& M = full_.mass_matrix();
  const types::global_dof_index n = full_.dof_handler().n_dofs();
  std::vector<types::global_dof_index> free_index(n, numbers::invalid_dof_index), free_dofs;
  for (types::global_dof_index i = 0; i < n; ++i)
    if (!full_.is_dirichlet(i))
    {
      free_index[i] = free_dofs.size();
      free_dofs.push_back(i);
    }
  const types::global_dof_index n_free = free_dofs.size();
  DynamicSparsityPattern dsp(n_free);
  for (const auto i : free_dofs)
    for (auto it = K.begin(i); it != K.end(i); ++it)
      if (free_index[it->column()] != numbers::invalid_dof_index)
        dsp.add(free_index[i], free_index[it->column()]);
  SparsityPattern pattern;
  pattern.copy_from(dsp);
  PETScWrappers::SparseMatrix K_ff(pattern), M_ff(pattern);
  for (const auto i : free_dofs)
  {
    for (auto it = K.begin(i); it != K.end(i); ++it)
      if (const auto j = free_index[it->column()]; j != numbers::invalid_dof_index)
        K_ff.set(free_index[i], j, it->value());
    for (auto it = M.begin(i); it != M.end(i); ++it)
      if (const auto j = free_index[it->column()]; j != numbers::invalid_dof_index)
        M_ff.set(free_index[i], j, it->value());
  }
  K_ff.compress(VectorOperation::insert);
  M_ff.compress(VectorOperation::insert);

  // The linear solver of the spectral transformation through PETSc's options database (cleared
  // afterwards, as the AMG options in elastic_solver.cc).
  const std::vector<std::pair<const char*, const char*>> options = {
    {"-st_ksp_type", "preonly"}, {"-st_pc_type", "cholesky"},
    {"-st_pc_factor_mat_solver_type", "mumps"}};
  for (const auto& [key, value] : options)
    PetscOptionsSetValue(nullptr, key, value);
  SolverControl control(eigen_max_iterations, eigen_tolerance);
  SLEPcWrappers::SolverKrylovSchur eigensolver(control, MPI_COMM_SELF);
  SLEPcWrappers::TransformationShiftInvert shift_invert(
    MPI_COMM_SELF, SLEPcWrappers::TransformationShiftInvert::AdditionalData(0.0));
  eigensolver.set_transformation(shift_invert);
  eigensolver.set_problem_type(EPS_GHEP);
  eigensolver.set_which_eigenpairs(EPS_TARGET_MAGNITUDE);
  eigensolver.set_target_eigenvalue(0.0);
  std::vector<PetscScalar> lambda(n_modes_);
  std::vector<PETScWrappers::MPI::Vector> phi(
    n_modes_, PETScWrappers::MPI::Vector(MPI_COMM_SELF, n_free, n_free));
  try
  {
    eigensolver.solve(K_ff, M_ff, lambda, phi, n_modes_);
  }
  catch (const std::exception& e)
  {
    for (const auto& [key, value] : options)
      PetscOptionsClearValue(nullptr, key);
    throw std::runtime_error(std::string("fem: the eigenmodes of the modal model failed: ") +
                             e.what());
  }
  for (const auto& [key, value] : options)
    PetscOptionsClearValue(nullptr, key);

  std::vector<unsigned int> order(n_modes_);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](const unsigned int a, const unsigned int b) { return lambda[a] < lambda[b]; });
  for (const unsigned int m : order)
  {
    Vector mode = full_.make_vector();
    for (types::global_dof_index f = 0; f < n_free; ++f)
      mode[free_dofs[f]] = phi[m](f);
    mode /= std::sqrt(M.matrix_norm_square(mode)); // phi^T M phi = 1
    eigenvalues_.push_back(lambda[m]);
    basis_.push_back(std::move(mode));
  }
}

void ModalModel::project_matrices()
{
  const unsigned int n_z = size();
  mass_.reinit(n_z, n_z);
  stiffness_.reinit(n_z, n_z);
  Vector Mt = full_.make_vector(), Kt = full_.make_vector();
  for (unsigned int j = 0; j < n_z; ++j)
  {
    full_.mass_matrix().vmult(Mt, basis_[j]);
    full_.stiffness_matrix().vmult(Kt, basis_[j]);
    for (unsigned int i = 0; i <= j; ++i)
    {
      mass_(i, j) = mass_(j, i) = basis_[i] * Mt;
      stiffness_(i, j) = stiffness_(j, i) = basis_[i] * Kt;
    }
  }
}

SolveStatistics ModalModel::solve(const double c_M, const double c_K, const Vector& b,
                                  const DirichletValues& dirichlet, Vector& z)
{
  const unsigned int m = n_static_, k = n_modes_;
  // A = c_M M_r + c_K K_r; A_qq z_q = b_q - A_qg g, z_g = g.
  const auto A = [&](const unsigned int i, const unsigned int j) {
    return c_M * mass_(i, j) + c_K * stiffness_(i, j);
  };
  if (c_M != factor_c_M_ || c_K != factor_c_K_)
  {
    factor_ = std::make_unique<LAPACKFullMatrix<double>>(k, k);
    for (unsigned int i = 0; i < k; ++i)
      for (unsigned int j = 0; j < k; ++j)
        (*factor_)(i, j) = A(m + i, m + j);
    factor_->compute_cholesky_factorization();
    factor_c_M_ = c_M;
    factor_c_K_ = c_K;
  }
  Vector g(m);
  for (const auto& [i, value] : dirichlet)
    g[i] = value;
  Vector rhs(k);
  for (unsigned int i = 0; i < k; ++i)
  {
    double r = b[m + i];
    for (unsigned int j = 0; j < m; ++j)
      r -= A(m + i, j) * g[j];
    rhs[i] = r;
  }
  factor_->solve(rhs);
  for (unsigned int j = 0; j < m; ++j)
    z[j] = g[j];
  for (unsigned int i = 0; i < k; ++i)
    z[m + i] = rhs[i];
  SolveStatistics stats;
  stats.iterations = 1;
  return stats;
}

NewtonStatistics ModalModel::solve_nonlinear(double, double, double, const Vector&,
                                             const DirichletValues&, Vector&)
{
  throw std::logic_error("fem: the modal model is linear (no Newton solve)");
}

DirichletValues ModalModel::reduced_dirichlet(const DirichletValues& full_values) const
{
  const std::vector<DirichletDof>& dofs = full_.dirichlet_dofs();
  std::vector<double> u_D(dofs.size(), 0.0);
  for (std::size_t j = 0; j < dofs.size(); ++j)
    if (const auto it = full_values.find(dofs[j].dof); it != full_values.end())
      u_D[j] = it->second;
  DirichletValues g;
  for (unsigned int i = 0; i < n_static_; ++i)
    g.emplace_hint(g.end(), i, dot(patterns_[i], u_D));
  return g;
}

void ModalModel::expand(const Vector& z, Vector& u) const
{
  u.reinit(full_.dof_handler().n_dofs());
  for (unsigned int c = 0; c < size(); ++c)
    u.add(z[c], basis_[c]);
}

void ModalModel::project(const Vector& f, Vector& f_r) const
{
  f_r.reinit(size());
  for (unsigned int c = 0; c < size(); ++c)
    f_r[c] = basis_[c] * f;
}

ModalModel::Matrix ModalModel::rows(const std::vector<types::global_dof_index>& dofs) const
{
  Matrix R(dofs.size(), size());
  for (std::size_t r = 0; r < dofs.size(); ++r)
    for (unsigned int c = 0; c < size(); ++c)
      R(r, c) = basis_[c][dofs[r]];
  return R;
}
} // namespace tuberflow::fem
