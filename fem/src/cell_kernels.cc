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

bool hyperelastic_cell(const FEValues<3>& fe_values, const Material& m,
                       const std::vector<Tensor<2, 3>>& grad_u, const Vector<double>& u_cell,
                       const double c_M, const double c_D, const double c_int,
                       Vector<double>& cell_force, FullMatrix<double>* cell_matrix,
                       HyperelasticScratch& s)
{
  const FiniteElement<3>& fe = fe_values.get_fe();
  const unsigned int n = fe.n_dofs_per_cell();
  const bool with_matrix = cell_matrix != nullptr;
  const bool with_linear = c_M != 0.0 || c_D != 0.0; // c_M M + c_D K_0 part
  if (s.component.size() != n)
  {
    s.grad_N.resize(n);
    s.dE.resize(n);
    s.CC_dE.resize(n);
    s.eps.resize(n);
    s.N.resize(n);
    s.S_grad_N.resize(n);
    s.component.resize(n);
    for (unsigned int i = 0; i < n; ++i)
      s.component[i] = fe.system_to_component_index(i).first;
    s.linear.reinit(n, n);
    s.linear_u.reinit(n);
  }
  const FEValuesExtractors::Vector displacement(0);
  const Tensor<2, 3> I = unit_symmetric_tensor<3>();
  const NeoHookean law(m);
  const double lambda = m.lambda(), mu = m.mu();
  if (with_matrix)
    *cell_matrix = 0.0;
  s.linear = 0.0;
  cell_force = 0.0;
  for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
  {
    const Tensor<2, 3>& H = grad_u[q];
    // J > 0 everywhere: -1 < J - 1 (NeoHookean::volume_change avoids round-off in 1 + H).
    if (!(NeoHookean::volume_change(H) > -1.0))
      return false;
    const Tensor<2, 3> F = I + H;
    const SymmetricTensor<2, 3> S = law.second_piola_kirchhoff(H);
    const double JxW = fe_values.JxW(q);
    if (!with_matrix && !with_linear)
    {
      // Force only: f_int,i = int S : dE_i dV = int P : Grad N_i dV with P = F S, and Grad N_i
      // has the single row c_i (primitive FESystem), so P : Grad N_i = P[c_i] . grad N_i.
      const Tensor<2, 3> P = F * static_cast<Tensor<2, 3>>(S);
      for (unsigned int i = 0; i < n; ++i)
        cell_force(i) += c_int * (P[s.component[i]] * fe_values.shape_grad(i, q)) * JxW;
      continue;
    }
    SymmetricTensor<4, 3> CC;
    if (with_matrix)
      CC = law.material_tangent(H);
    for (unsigned int i = 0; i < n; ++i)
    {
      s.grad_N[i] = fe_values[displacement].gradient(i, q);
      s.dE[i] = symmetrize(transpose(F) * s.grad_N[i]);
      if (with_matrix)
      {
        s.CC_dE[i] = CC * s.dE[i];
        s.S_grad_N[i] = S * s.grad_N[i][s.component[i]];
      }
      if (with_linear)
      {
        s.eps[i] = symmetrize(s.grad_N[i]);
        s.N[i] = fe_values.shape_value(i, q);
      }
      // f_int,i = int S : dE_i dV
      cell_force(i) += c_int * (S * s.dE[i]) * JxW;
    }
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j <= i; ++j)
      {
        const bool same_component = s.component[i] == s.component[j];
        if (with_matrix)
        {
          // K_T,ij = dE_i : CC : dE_j + delta_{c_i c_j} Grad N_i . S Grad N_j
          double k = s.dE[i] * s.CC_dE[j];
          if (same_component)
            k += s.grad_N[i][s.component[i]] * s.S_grad_N[j];
          (*cell_matrix)(i, j) += c_int * k * JxW;
        }
        if (with_linear)
        {
          // c_M rho N_i . N_j + c_D (lambda div N_i div N_j + 2 mu eps(N_i) : eps(N_j))
          double a = c_D == 0.0 ? 0.0
                                : c_D * (lambda * trace(s.eps[i]) * trace(s.eps[j]) +
                                         2.0 * mu * (s.eps[i] * s.eps[j]));
          if (same_component)
            a += c_M * m.density * s.N[i] * s.N[j];
          s.linear(i, j) += a * JxW;
        }
      }
  }
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < i; ++j)
    {
      if (with_matrix)
        (*cell_matrix)(j, i) = (*cell_matrix)(i, j);
      s.linear(j, i) = s.linear(i, j);
    }
  if (with_linear)
  {
    s.linear.vmult(s.linear_u, u_cell);
    cell_force += s.linear_u;
  }
  if (with_matrix)
    cell_matrix->add(1.0, s.linear);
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
