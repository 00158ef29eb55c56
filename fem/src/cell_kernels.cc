#include "fem/cell_kernels.h"

#include "fem/neo_hookean.h"

#include <limits>

namespace tuberflow::fem
{
using namespace dealii;

void linear_cell_matrices(const FEValues<3>& fe_values, const Material& m, FullMatrix<double>& mass,
                          FullMatrix<double>& stiffness)
{
  const FiniteElement<3>& fe = fe_values.get_fe();
  const unsigned int n = fe.n_dofs_per_cell();
  const double lambda = m.lambda(), mu = m.mu();
  const FEValuesExtractors::Vector displacement(0);
  std::vector<SymmetricTensor<2, 3>> eps(n);
  std::vector<double> div(n);
  mass.reinit(n, n);
  stiffness.reinit(n, n);
  for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
  {
    const double JxW = fe_values.JxW(q);
    for (unsigned int i = 0; i < n; ++i)
    {
      eps[i] = fe_values[displacement].symmetric_gradient(i, q);
      div[i] = trace(eps[i]);
    }
    for (unsigned int i = 0; i < n; ++i)
    {
      const unsigned int ci = fe.system_to_component_index(i).first;
      for (unsigned int j = 0; j <= i; ++j)
      {
        // lambda div(N_i) div(N_j) + 2 mu eps(N_i) : eps(N_j)
        stiffness(i, j) += (lambda * div[i] * div[j] + 2.0 * mu * (eps[i] * eps[j])) * JxW;
        if (ci == fe.system_to_component_index(j).first)
          mass(i, j) += m.density * fe_values.shape_value(i, q) * fe_values.shape_value(j, q) * JxW;
      }
    }
  }
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < i; ++j)
    {
      stiffness(j, i) = stiffness(i, j);
      mass(j, i) = mass(i, j);
    }
}

namespace
{
/// The tangent in nodal form: A[c][d]_JL = sum_IK F_cI CC_IJKL F_dK + delta_cd S_JL, so that
/// K_T,ij = grad N_i . A[c_i][c_j] grad N_j (Grad N_i = e_{c_i} (x) grad N_i; dE_i : CC : dE_j
/// with dE_i = sym(F^T Grad N_i) and the minor symmetries of CC, plus the geometric term).
void nodal_tangent(const Tensor<2, 3>& F, const SymmetricTensor<4, 3>& CC,
                   const SymmetricTensor<2, 3>& S, Tensor<2, 3> (&A)[3][3])
{
  double C[3][3][3][3]; // CC as a plain array (the symmetric storage's accessors are slow)
  for (unsigned int I = 0; I < 3; ++I)
    for (unsigned int J = 0; J < 3; ++J)
      for (unsigned int K = 0; K < 3; ++K)
        for (unsigned int L = 0; L < 3; ++L)
          C[I][J][K][L] = CC[TableIndices<4>(I, J, K, L)];
  double B[3][3][3][3]; // B_cJKL = sum_I F_cI CC_IJKL
  for (unsigned int c = 0; c < 3; ++c)
    for (unsigned int J = 0; J < 3; ++J)
      for (unsigned int K = 0; K < 3; ++K)
        for (unsigned int L = 0; L < 3; ++L)
          B[c][J][K][L] = F[c][0] * C[0][J][K][L] + F[c][1] * C[1][J][K][L] + F[c][2] * C[2][J][K][L];
  for (unsigned int c = 0; c < 3; ++c)
    for (unsigned int d = 0; d < 3; ++d)
      for (unsigned int J = 0; J < 3; ++J)
        for (unsigned int L = 0; L < 3; ++L)
          A[c][d][J][L] = B[c][J][0][L] * F[d][0] + B[c][J][1][L] * F[d][1] +
                          B[c][J][2][L] * F[d][2] + (c == d ? S[J][L] : 0.0);
}
} // namespace

namespace
{
/// Sizes the scratch arrays for a cell of n dofs (once per element type).
void size_scratch(const FiniteElement<3>& fe, HyperelasticScratch& s)
{
  const unsigned int n = fe.n_dofs_per_cell();
  if (s.component.size() == n)
    return;
  s.g.resize(n);
  for (auto& h_c : s.h)
    for (auto& h_cJ : h_c)
      h_cJ.resize(n);
  s.eps.resize(n);
  s.N.resize(n);
  s.component.resize(n);
  for (unsigned int i = 0; i < n; ++i)
    s.component[i] = fe.system_to_component_index(i).first;
  s.linear.reinit(n, n);
  s.linear_u.reinit(n);
}

/// Adds quadrature point q's share of c_int f_int,e: f_int,i = int S : dE_i dV = int P : Grad N_i
/// dV with P = F S, and Grad N_i has the single row c_i (primitive FESystem): P : Grad N_i =
/// P[c_i] . grad N_i. Keeps grad N_i in s.g for the tangent.
void add_internal_force(const FEValues<3>& fe_values, const unsigned int q, const Tensor<2, 3>& P,
                        const double c_int, HyperelasticScratch& s, Vector<double>& cell_force)
{
  const double JxW = fe_values.JxW(q);
  for (unsigned int i = 0; i < s.component.size(); ++i)
  {
    const Tensor<1, 3> g = fe_values.shape_grad(i, q);
    const Tensor<1, 3>& P_c = P[s.component[i]];
    s.g[i] = {{g[0], g[1], g[2]}};
    cell_force(i) += c_int * (P_c[0] * g[0] + P_c[1] * g[1] + P_c[2] * g[2]) * JxW;
  }
}

/// Adds w K_T at one quadrature point to the lower triangle of the cell matrix:
/// K_T,ij = grad N_i . A[c_i][c_j] grad N_j with h[c][J][j] = (A[c][c_j] grad N_j)_J (plain
/// arrays, contiguous in j: this double loop is the cost of the tangent).
void add_tangent(const Tensor<2, 3> (&A)[3][3], const double w, HyperelasticScratch& s,
                 FullMatrix<double>& cell_matrix)
{
  const unsigned int n = s.component.size();
  for (unsigned int j = 0; j < n; ++j)
    for (unsigned int c = 0; c < 3; ++c)
    {
      const Tensor<2, 3>& a = A[c][s.component[j]];
      const auto& g = s.g[j];
      for (unsigned int J = 0; J < 3; ++J)
        s.h[c][J][j] = a[J][0] * g[0] + a[J][1] * g[1] + a[J][2] * g[2];
    }
  for (unsigned int i = 0; i < n; ++i)
  {
    const auto& g = s.g[i];
    const unsigned int c_i = s.component[i];
    double* __restrict row = &cell_matrix(i, 0);
    const double* __restrict h0 = s.h[c_i][0].data();
    const double* __restrict h1 = s.h[c_i][1].data();
    const double* __restrict h2 = s.h[c_i][2].data();
    for (unsigned int j = 0; j <= i; ++j)
      row[j] += w * (g[0] * h0[j] + g[1] * h1[j] + g[2] * h2[j]);
  }
}

/// Adds quadrature point q's share of c_M M_e + c_D K_0,e to the lower triangle of s.linear:
/// c_M rho N_i . N_j + c_D (lambda div N_i div N_j + 2 mu eps(N_i) : eps(N_j)).
void add_linear_part(const FEValues<3>& fe_values, const unsigned int q, const Material& m,
                     const double c_M, const double c_D, HyperelasticScratch& s)
{
  const unsigned int n = s.component.size();
  const double lambda = m.lambda(), mu = m.mu(), JxW = fe_values.JxW(q);
  const FEValuesExtractors::Vector displacement(0);
  for (unsigned int i = 0; i < n; ++i)
  {
    s.eps[i] = fe_values[displacement].symmetric_gradient(i, q);
    s.N[i] = fe_values.shape_value(i, q);
  }
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j <= i; ++j)
    {
      double a = c_D == 0.0 ? 0.0
                            : c_D * (lambda * trace(s.eps[i]) * trace(s.eps[j]) +
                                     2.0 * mu * (s.eps[i] * s.eps[j]));
      if (s.component[i] == s.component[j])
        a += c_M * m.density * s.N[i] * s.N[j];
      s.linear(i, j) += a * JxW;
    }
}
} // namespace

bool hyperelastic_cell(const FEValues<3>& fe_values, const Material& m,
                       const std::vector<Tensor<2, 3>>& grad_u, const Vector<double>& u_cell,
                       const double c_M, const double c_D, const double c_int,
                       Vector<double>& cell_force, FullMatrix<double>* cell_matrix,
                       HyperelasticScratch& s)
{
  const unsigned int n = fe_values.get_fe().n_dofs_per_cell();
  const bool with_matrix = cell_matrix != nullptr;
  const bool with_linear = c_M != 0.0 || c_D != 0.0; // c_M M + c_D K_0 part
  size_scratch(fe_values.get_fe(), s);
  const Tensor<2, 3> I = unit_symmetric_tensor<3>();
  const NeoHookean law(m);
  if (with_matrix)
    *cell_matrix = 0.0;
  if (with_linear)
    s.linear = 0.0;
  cell_force = 0.0;
  Tensor<2, 3> A[3][3];
  for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
  {
    const Tensor<2, 3>& H = grad_u[q];
    // J > 0 everywhere: -1 < J - 1 (NeoHookean::volume_change avoids round-off in 1 + H).
    if (!(NeoHookean::volume_change(H) > -1.0))
      return false;
    const Tensor<2, 3> F = I + H;
    const SymmetricTensor<2, 3> S = law.second_piola_kirchhoff(H);
    const double JxW = fe_values.JxW(q);
    add_internal_force(fe_values, q, F * static_cast<Tensor<2, 3>>(S), c_int, s, cell_force);
    if (with_matrix)
    {
      nodal_tangent(F, law.material_tangent(H), S, A);
      add_tangent(A, c_int * JxW, s, *cell_matrix);
    }
    if (with_linear)
      add_linear_part(fe_values, q, m, c_M, c_D, s);
  }
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < i; ++j)
    {
      if (with_matrix)
        (*cell_matrix)(j, i) = (*cell_matrix)(i, j);
      if (with_linear)
        s.linear(j, i) = s.linear(i, j);
    }
  if (with_linear)
  {
    s.linear.vmult(s.linear_u, u_cell);
    cell_force += s.linear_u;
    if (with_matrix)
      cell_matrix->add(1.0, s.linear);
  }
  return true;
}

double hyperelastic_cell_energy(const FEValues<3>& fe_values, const Material& material,
                                const std::vector<Tensor<2, 3>>& grad_u)
{
  const NeoHookean law(material);
  double energy = 0.0;
  for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
    // An inverted element has no stored energy: NaN on every rank after the sum.
    energy += NeoHookean::volume_change(grad_u[q]) > -1.0
                ? law.energy_density(grad_u[q]) * fe_values.JxW(q)
                : std::numeric_limits<double>::quiet_NaN();
  return energy;
}
} // namespace tuberflow::fem
