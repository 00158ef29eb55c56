#include "dem/bonds.h"

#include <algorithm>
#include <stdexcept>

namespace tuberflow::dem
{
void BondParameters::set_materials(int n)
{
  n_materials = n;
  class_of.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), -1);
}

void BondParameters::set_class(int mi, int mj, int c)
{
  if (mi < 0 || mj < 0 || mi >= n_materials || mj >= n_materials)
    throw std::invalid_argument("BondParameters::set_class: material index out of range");
  class_of[mi * n_materials + mj] = class_of[mj * n_materials + mi] = c;
}

double BondParameters::reach(double r_max) const
{
  // formation_distance(r_max, r_max) - 2 r_max is the largest gap at formation (the ratio term
  // grows with the radii), plus the largest tensile stretch sigma_c / S_n of any class.
  double stretch = 0;
  for (const auto& c : classes)
    stretch = std::max(stretch, c.normal_strength / c.normal_stiffness);
  return formation_distance(r_max, r_max) - 2.0 * r_max + stretch;
}

void BondParameters::validate() const
{
  auto bad = [](const std::string& what, double v)
  {
    throw std::invalid_argument("bond parameters: " + what + " = " + std::to_string(v) +
                                " is invalid");
  };
  // Only the classes some material pair uses need values (a case without potatoes sets no
  // potato-soil constants).
  for (std::size_t k = 0; k < classes.size(); ++k)
  {
    if (std::find(class_of.begin(), class_of.end(), static_cast<int>(k)) == class_of.end())
      continue;
    const BondClass& c = classes[k];
    if (!(c.normal_stiffness > 0))
      bad(c.name + " normal stiffness per unit area", c.normal_stiffness);
    if (!(c.shear_stiffness > 0))
      bad(c.name + " shear stiffness per unit area", c.shear_stiffness);
    if (!(c.normal_strength > 0))
      bad(c.name + " normal critical stress", c.normal_strength);
    if (!(c.shear_strength > 0))
      bad(c.name + " shear critical stress", c.shear_strength);
    if (!(c.radius_multiplier > 0))
      bad(c.name + " bond radius multiplier", c.radius_multiplier);
  }
  if (!(formation_gap >= 0))
    bad("formation gap", formation_gap);
  if (!(contact_radius_ratio >= 1))
    bad("contact radius ratio", contact_radius_ratio);
  if (class_of.size() !=
      static_cast<std::size_t>(n_materials) * static_cast<std::size_t>(n_materials))
    throw std::invalid_argument(
        "bond parameters: the class table is not n_materials x n_materials");
  for (int c : class_of)
    if (c < -1 || c >= static_cast<int>(classes.size()))
      throw std::invalid_argument("bond parameters: class table entry " + std::to_string(c) +
                                  " is not a class index");
}

double bond_stable_time_step(const BondClass& c, double R, double m)
{
  constexpr double kissing_number = 12; // most equal spheres that can touch one sphere
  constexpr double antiphase = 2;       // neighbours moving against the sphere double the load
  const BondSection g = bond_section(c, R, R);
  const double I = 2.0 / 5.0 * m * R * R;
  const double translational = (c.normal_stiffness + c.shear_stiffness) * g.A / m;
  const double rotational =
      (c.shear_stiffness * g.A * R * R + c.normal_stiffness * 0.5 * g.J + c.shear_stiffness * g.J) /
      I;
  const double omega_max = std::sqrt(antiphase * kissing_number * (translational + rotational));
  return 2.0 / omega_max;
}
} // namespace tuberflow::dem
