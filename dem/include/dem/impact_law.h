#pragma once
// The adaptive contact model of Paper 1 (Fig. 3): at the first touch of a contact, a law of the
// impact sets that contact's Young's modulus and restitution; they stay in the contact history
// for the life of the contact and are discarded when it ends. The impact is measured as the
// effective drop height h = v_n^2 / (2 g) of the normal approach speed v_n at first touch.
#include <utility>
#include <vector>

namespace tuberflow::dem
{
struct ImpactLaw
{
  enum class Type
  {
    off,   ///< constant E and e (the material's and the pair's values)
    table, ///< piecewise linear in ln h between table points, constant beyond the ends
    power  ///< E = E_ref (h / h_ref)^E_exponent, e = e_ref (h / h_ref)^e_exponent
  } type = Type::off;
  std::vector<double> heights;        ///< table: effective drop heights [m], ascending, > 0
  std::vector<double> youngs_moduli;  ///< table: E at those heights [Pa]
  std::vector<double> restitutions;   ///< table: e at those heights [-]
  double reference_height = 0.1;      ///< power: h_ref [m]
  double youngs_modulus_ref = 0, youngs_modulus_exponent = 0; ///< power: E_ref [Pa], exponent [-]
  double restitution_ref = 0, restitution_exponent = 0;       ///< power: e_ref [-], exponent [-]
  double gravity = 9.81;              ///< g in h = v^2 / (2 g) [m/s^2]

  /// (E [Pa], e [-]) for a first touch with normal approach speed v [m/s]; e clamped to (0, 1].
  std::pair<double, double> at_speed(double v) const;

  /// Paper 1, Table 1: e from 0.66 (h_eff = 20 mm) to 0.56 (500 mm), E from 2.7 to 5.7 MPa.
  static ImpactLaw paper1_default();
};

} // namespace tuberflow::dem
