#pragma once
// Compressible neo-Hookean solid, the finite-strain model of rubber in total-Lagrangian form
// (Bonet & Wood 2008, "Nonlinear Continuum Mechanics for Finite Element Analysis", 2nd ed.,
// sec. 6.4.3, eqs. 6.27-6.30; Ogden 1984, sec. 4.3):
//   W(C) = mu/2 (tr C - 3) - mu ln J + lambda/2 (ln J)^2,   C = F^T F, J = det F,
//   S    = 2 dW/dC = mu (I - C^-1) + lambda ln J C^-1                       (2nd Piola-Kirchhoff),
//   CC   = 4 d^2W/dC dC = lambda C^-1 (x) C^-1 + 2 (mu - lambda ln J) II,
//          II_IJKL = 1/2 (C^-1_IK C^-1_JL + C^-1_IL C^-1_JK)                 (dS = CC : dE),
//   sigma = 1/J F S F^T = mu/J (b - I) + lambda ln J / J I,  b = F F^T            (Cauchy),
// with the Lame constants lambda, mu of the small-strain material: at F = I, S = 0 and
// CC = lambda I (x) I + 2 mu II(I), i.e. Hooke's law, so the model agrees with the linear one for
// small displacement gradients.
//
// Why neo-Hookean rather than St. Venant-Kirchhoff (S = lambda tr(E) I + 2 mu E) for rubber:
// SVK softens without bound in compression - its nominal uniaxial stress has a maximum at the
// stretch 1/sqrt(3) and falls to zero as the stretch -> 0, so a blade hit by a tuber could be
// crushed to zero volume at finite energy and the tangent loses definiteness. The neo-Hookean
// energy tends to infinity as J -> 0 (through -mu ln J + lambda/2 (ln J)^2), is polyconvex
// (Ball 1977) wherever its volumetric part is convex in J, mu + lambda (1 - ln J) >= 0 - for
// lambda >= 0 all J < exp(1 + mu/lambda), ~2.9 for rubber, far beyond the J ~ 1 of nearly
// incompressible rubber - and is the statistical-mechanics model of rubber networks
// (Treloar 1943), accurate for rubber up to stretches of ~1.5.
//
// Round-off: the functions take the displacement gradient H = Grad u (F = I + H), and form
//   C - I = H + H^T + H^T H,   J - 1 = tr H + 1/2 ((tr H)^2 - tr(H H)) + det H,   ln J = log1p(J -
//   1), S = mu C^-1 (C - I) + lambda ln J C^-1,
// without the cancellation of 1 + H: in nearly incompressible rubber (nu = 0.47) under small
// loads J - 1 ~ 1e-8, which F = I + H would resolve to only ~1e-8 relative, leaving Newton a
// residual floor far above its tolerance.
#include "fem/material.h"

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

namespace tuberflow::fem
{
class NeoHookean
{
public:
  NeoHookean(double lambda, double mu);
  explicit NeoHookean(const Material& material);

  /// J - 1 = det(I + H) - 1 without cancellation [-]; the law needs J > 0.
  static double volume_change(const dealii::Tensor<2, 3>& H);

  /// Strain energy per reference volume W [J/m^3] at H = Grad u.
  double energy_density(const dealii::Tensor<2, 3>& H) const;
  /// S [Pa].
  dealii::SymmetricTensor<2, 3> second_piola_kirchhoff(const dealii::Tensor<2, 3>& H) const;
  /// CC = dS/dE [Pa], E = (C - I)/2 the Green-Lagrange strain.
  dealii::SymmetricTensor<4, 3> material_tangent(const dealii::Tensor<2, 3>& H) const;
  /// sigma [Pa].
  dealii::SymmetricTensor<2, 3> cauchy_stress(const dealii::Tensor<2, 3>& H) const;

private:
  double lambda_;
  double mu_;
};
} // namespace tuberflow::fem
