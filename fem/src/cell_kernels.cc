#include "fem/cell_kernels.h"

#include "fem/neo_hookean.h"

#include <algorithm>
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

void ReferenceCellData::reinit(const DoFHandler<3>& dof_handler, const Mapping<3>& mapping,
                               const Quadrature<3>& quadrature)
{
  const FiniteElement<3>& fe = dof_handler.get_fe();
  n_q = quadrature.size();
  dofs_per_cell = fe.n_dofs_per_cell();
  n_base = dofs_per_cell / 3;
  component.resize(dofs_per_cell);
  base.resize(dofs_per_cell);
  std::vector<unsigned int> dof_of_base(n_base); // a cell dof of component 0 for each a
  for (unsigned int i = 0; i < dofs_per_cell; ++i)
  {
    const auto [c, a] = fe.system_to_component_index(i);
    component[i] = c;
    base[i] = a;
    if (c == 0)
      dof_of_base[a] = i;
  }
  const std::size_t cells = dof_handler.get_triangulation().n_active_cells();
  JxW.assign(cells * n_q, 0.0);
  grad.assign(cells * n_q * n_base * 3, 0.0);
  mass.assign(cells * n_base * n_base, 0.0);
  dofs.resize(cells * dofs_per_cell);
  material.resize(cells);
  FEValues<3> fe_values(mapping, fe, quadrature,
                        update_values | update_gradients | update_JxW_values);
  std::vector<types::global_dof_index> cell_dofs(dofs_per_cell);
  std::size_t k = 0;
  for (const auto& cell : dof_handler.active_cell_iterators())
  {
    fe_values.reinit(cell);
    cell->get_dof_indices(cell_dofs);
    std::copy(cell_dofs.begin(), cell_dofs.end(), dofs.begin() + k * dofs_per_cell);
    material[k] = cell->material_id();
    for (unsigned int q = 0; q < n_q; ++q)
    {
      JxW[k * n_q + q] = fe_values.JxW(q);
      for (unsigned int a = 0; a < n_base; ++a)
      {
        const Tensor<1, 3> g = fe_values.shape_grad(dof_of_base[a], q);
        for (unsigned int J = 0; J < 3; ++J)
          grad[((k * n_q + q) * n_base + a) * 3 + J] = g[J];
        const double N_a = fe_values.shape_value(dof_of_base[a], q) * fe_values.JxW(q);
        for (unsigned int b = 0; b < n_base; ++b)
          mass[(k * n_base + a) * n_base + b] += N_a * fe_values.shape_value(dof_of_base[b], q);
      }
    }
    ++k;
  }
}

namespace
{
/// The cell's dof values by base function: u_node[a][c] = u_cell[i] for the dof i of (a, c).
void gather_nodes(const ReferenceCellData& d, const double* u_cell, double (*u_node)[3])
{
  for (unsigned int i = 0; i < d.dofs_per_cell; ++i)
    u_node[d.base[i]][d.component[i]] = u_cell[i];
}

/// H = Grad u = sum_a u_a (x) Grad N_a at quadrature point q of `cell`.
Tensor<2, 3> displacement_gradient(const ReferenceCellData& d, const std::size_t cell,
                                   const unsigned int q, const double (*u_node)[3])
{
  const double* g = &d.grad[(cell * d.n_q + q) * d.n_base * 3];
  double H[3][3] = {};
  for (unsigned int a = 0; a < d.n_base; ++a, g += 3)
    for (unsigned int c = 0; c < 3; ++c)
      for (unsigned int J = 0; J < 3; ++J)
        H[c][J] += u_node[a][c] * g[J];
  Tensor<2, 3> T;
  for (unsigned int c = 0; c < 3; ++c)
    for (unsigned int J = 0; J < 3; ++J)
      T[c][J] = H[c][J];
  return T;
}

/// Upper bound of the scalar base functions per cell: (p + 1)^3 for the largest degree p = 4
/// that Discretisation/Polynomial degree allows (fem_case.cc; Q2: 27).
constexpr unsigned int max_base = 125;
} // namespace

bool hyperelastic_cell_force(const ReferenceCellData& d, const std::size_t cell,
                             const Material& material, const double* u_cell, const double c_int,
                             double* f_cell)
{
  AssertThrow(d.n_base <= max_base, ExcMessage("hyperelastic_cell_force: degree above 4"));
  const NeoHookean law(material);
  const Tensor<2, 3> I = unit_symmetric_tensor<3>();
  double u_node[max_base][3], f_node[max_base][3] = {};
  gather_nodes(d, u_cell, u_node);
  for (unsigned int q = 0; q < d.n_q; ++q)
  {
    const Tensor<2, 3> H = displacement_gradient(d, cell, q, u_node);
    // J > 0 everywhere: -1 < J - 1 (NeoHookean::volume_change avoids round-off in 1 + H).
    if (!(NeoHookean::volume_change(H) > -1.0))
      return false;
    const Tensor<2, 3> P_t = c_int * d.JxW[cell * d.n_q + q] *
                             ((I + H) * static_cast<Tensor<2, 3>>(law.second_piola_kirchhoff(H)));
    double P[3][3];
    for (unsigned int c = 0; c < 3; ++c)
      for (unsigned int J = 0; J < 3; ++J)
        P[c][J] = P_t[c][J];
    // f_a,c += P[c] . Grad N_a
    const double* g = &d.grad[(cell * d.n_q + q) * d.n_base * 3];
    for (unsigned int a = 0; a < d.n_base; ++a, g += 3)
      for (unsigned int c = 0; c < 3; ++c)
        f_node[a][c] += P[c][0] * g[0] + P[c][1] * g[1] + P[c][2] * g[2];
  }
  for (unsigned int i = 0; i < d.dofs_per_cell; ++i)
    f_cell[i] = f_node[d.base[i]][d.component[i]];
  return true;
}

void add_cell_inertia(const ReferenceCellData& d, const std::size_t cell, const double c_M,
                      const double density, const double* u_cell, double* f_cell)
{
  AssertThrow(d.n_base <= max_base, ExcMessage("add_cell_inertia: degree above 4"));
  double u_node[max_base][3], m_u[max_base][3];
  gather_nodes(d, u_cell, u_node);
  const double* m = &d.mass[cell * d.n_base * d.n_base];
  for (unsigned int a = 0; a < d.n_base; ++a) // (m u)_a for the three components in one pass
  {
    const double* m_a = m + a * d.n_base;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (unsigned int b = 0; b < d.n_base; ++b)
      s0 += m_a[b] * u_node[b][0], s1 += m_a[b] * u_node[b][1], s2 += m_a[b] * u_node[b][2];
    m_u[a][0] = s0, m_u[a][1] = s1, m_u[a][2] = s2;
  }
  for (unsigned int i = 0; i < d.dofs_per_cell; ++i)
    f_cell[i] += c_M * density * m_u[d.base[i]][d.component[i]];
}

double hyperelastic_cell_energy(const ReferenceCellData& d, const std::size_t cell,
                                const Material& material, const double* u_cell)
{
  AssertThrow(d.n_base <= max_base, ExcMessage("hyperelastic_cell_energy: degree above 4"));
  const NeoHookean law(material);
  double u_node[max_base][3];
  gather_nodes(d, u_cell, u_node);
  double energy = 0.0;
  for (unsigned int q = 0; q < d.n_q; ++q)
  {
    const Tensor<2, 3> H = displacement_gradient(d, cell, q, u_node);
    // An inverted element has no stored energy: NaN on every rank after the sum.
    energy += NeoHookean::volume_change(H) > -1.0 ? law.energy_density(H) * d.JxW[cell * d.n_q + q]
                                                  : std::numeric_limits<double>::quiet_NaN();
  }
  return energy;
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
