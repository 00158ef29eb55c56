#include "fem/neo_hookean.h"

#include <cmath>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
/// C - I = H + H^T + H^T H (twice the Green-Lagrange strain).
SymmetricTensor<2, 3> twice_green_lagrange(const Tensor<2, 3>& H)
{
  return symmetrize(H + transpose(H) + transpose(H) * H);
}

/// ln J from H.
double log_volume_ratio(const Tensor<2, 3>& H)
{
  return std::log1p(NeoHookean::volume_change(H));
}
} // namespace

NeoHookean::NeoHookean(const double lambda, const double mu) : lambda_(lambda), mu_(mu) {}

NeoHookean::NeoHookean(const Material& material) : NeoHookean(material.lambda(), material.mu()) {}

double NeoHookean::volume_change(const Tensor<2, 3>& H)
{
  // det(I + H) = 1 + I_1(H) + I_2(H) + I_3(H) (Cayley-Hamilton).
  const double tr = trace(H);
  return tr + (tr * tr - trace(H * H)) / 2.0 + determinant(H);
}

double NeoHookean::energy_density(const Tensor<2, 3>& H) const
{
  const double ln_J = log_volume_ratio(H);
  return mu_ / 2.0 * trace(twice_green_lagrange(H)) - mu_ * ln_J + lambda_ / 2.0 * ln_J * ln_J;
}

SymmetricTensor<2, 3> NeoHookean::second_piola_kirchhoff(const Tensor<2, 3>& H) const
{
  const SymmetricTensor<2, 3> two_E = twice_green_lagrange(H);
  const SymmetricTensor<2, 3> C_inv = invert(unit_symmetric_tensor<3>() + two_E);
  // mu (I - C^-1) = mu C^-1 (C - I)
  const Tensor<2, 3> C_inv_two_E = Tensor<2, 3>(C_inv) * Tensor<2, 3>(two_E);
  return mu_ * symmetrize(C_inv_two_E) + lambda_ * log_volume_ratio(H) * C_inv;
}

SymmetricTensor<4, 3> NeoHookean::material_tangent(const Tensor<2, 3>& H) const
{
  const double ln_J = log_volume_ratio(H);
  const SymmetricTensor<2, 3> C_inv = invert(unit_symmetric_tensor<3>() + twice_green_lagrange(H));
  SymmetricTensor<4, 3> tangent = lambda_ * outer_product(C_inv, C_inv);
  // 2 (mu - lambda ln J) II, II_ijkl = 1/2 (C^-1_ik C^-1_jl + C^-1_il C^-1_jk); SymmetricTensor<4>
  // stores the minor-symmetric components i <= j, k <= l.
  const double factor = mu_ - lambda_ * ln_J;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = k; l < 3; ++l)
          tangent[i][j][k][l] += factor * (C_inv[i][k] * C_inv[j][l] + C_inv[i][l] * C_inv[j][k]);
  return tangent;
}

SymmetricTensor<2, 3> NeoHookean::cauchy_stress(const Tensor<2, 3>& H) const
{
  // sigma = (mu (b - I) + lambda ln J I) / J, b - I = H + H^T + H H^T
  const double J_minus_1 = volume_change(H);
  const SymmetricTensor<2, 3> b_minus_I = symmetrize(H + transpose(H) + H * transpose(H));
  return (mu_ * b_minus_I + lambda_ * std::log1p(J_minus_1) * unit_symmetric_tensor<3>()) /
         (1.0 + J_minus_1);
}
} // namespace tuberflow::fem
