#include "dem/material.h"

#include "dem/restitution.h"

#include <cmath>
#include <stdexcept>

namespace tuberflow::dem
{
MaterialTable::MaterialTable(std::vector<Material> materials,
                             const std::vector<InteractionProperties>& interactions,
                             RestitutionMapping mapping, bool limit_normal_force)
    : n_(static_cast<int>(materials.size())), mapping_(mapping), materials_(std::move(materials)),
      pairs_(static_cast<std::size_t>(n_ * n_))
{
  if (interactions.size() != pairs_.size())
    throw std::logic_error("MaterialTable: interactions must hold n*n entries");
  for (int i = 0; i < n_; ++i)
    for (int j = i; j < n_; ++j)
    {
      const Material& a = materials_[i];
      const Material& b = materials_[j];
      const InteractionProperties& ip = interactions[i * n_ + j];
      PairProperties p;
      // 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j
      p.E_star = 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                        (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
      // 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j (Mindlin 1949)
      p.G_star = 1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus() +
                        (2.0 - b.poisson_ratio) / b.shear_modulus());
      p.sqrt_St_over_Sn = std::sqrt(4.0 * p.G_star / p.E_star);
      p.restitution = ip.restitution;
      p.beta = mapping == RestitutionMapping::edem ? beta_edem(ip.restitution)
                                                   : beta_exact_hertz(ip.restitution, limit_normal_force);
      p.friction = ip.friction;
      // Adaptive sides contribute (1-nu^2)/E(h) and (2-nu)/G(h) = 2 (2-nu)(1+nu)/E(h).
      for (const Material* side : {&a, &b})
      {
        const double nu = side->poisson_ratio;
        if (side->impact.type == ImpactLaw::Type::off)
        {
          p.fixed_compliance_E += (1.0 - nu * nu) / side->youngs_modulus;
          p.fixed_compliance_G += (2.0 - nu) / side->shear_modulus();
        }
        else
        {
          if (p.adaptive && (a.name != b.name))
            throw std::invalid_argument("materials '" + a.name + "' and '" + b.name +
                                        "' both have impact laws; adaptive pairs need one law");
          p.adaptive = true;
          p.impact = side->impact;
          p.adaptive_factor_E += 1.0 - nu * nu;
          p.adaptive_factor_G += 2.0 * (2.0 - nu) * (1.0 + nu);
        }
      }
      p.rolling_friction = ip.rolling_friction;
      pairs_[i * n_ + j] = p;
      pairs_[j * n_ + i] = p;
    }
}

int MaterialTable::index_of(const std::string& name) const
{
  for (int i = 0; i < n_; ++i)
    if (materials_[i].name == name)
      return i;
  return -1;
}

double rayleigh_time(double radius, const Material& m)
{
  constexpr double pi = 3.14159265358979323846;
  return pi * radius * std::sqrt(m.density / m.shear_modulus()) /
         (0.1631 * m.poisson_ratio + 0.8766);
}
} // namespace tuberflow::dem
