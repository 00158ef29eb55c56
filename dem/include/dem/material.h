#pragma once
// Materials and the symmetric table of material-pair contact properties, computed once at set-up.
#include "dem/impact_law.h"
#include "dem/restitution.h"

#include <string>
#include <vector>

namespace tuberflow::dem
{
/// Bulk properties of one material (SI units).
struct Material
{
  std::string name;
  double youngs_modulus = 0; ///< E [Pa], > 0
  double poisson_ratio = 0;  ///< nu [-], in (-1, 0.5)
  double density = 0;        ///< rho [kg/m^3], > 0
  ImpactLaw impact;          ///< adaptive model: E and e of its contacts set at first touch

  /// Shear modulus G = E / (2 (1 + nu)) [Pa].
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

/// Interaction properties the user gives per unordered material pair.
struct InteractionProperties
{
  double restitution = 0.5;      ///< e [-], in (0, 1]
  double friction = 0.5;         ///< mu_s, Coulomb sliding friction [-], >= 0
  double rolling_friction = 0.0; ///< mu_r, rolling resistance coefficient [-], >= 0
};

/// Derived contact properties of one material pair (both orders give the same entry).
struct PairProperties
{
  double E_star = 0;        ///< 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j [Pa]
  double G_star = 0;        ///< 1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j [Pa] (Mindlin)
  double restitution = 0;   ///< requested e [-]
  double beta = 0;          ///< damping ratio used by the dashpots, < 0 for e < 1 [-]
  double friction = 0;      ///< mu_s [-]
  double rolling_friction = 0; ///< mu_r [-]
  double sqrt_St_over_Sn = 0;  ///< sqrt(S_t / S_n) = sqrt(4 G* / E*) of the Hertz–Mindlin law [-]

  // Adaptive model (a side whose material has an impact law): at first touch E* and G* follow
  // from that side's E(h): 1/E* = fixed_compliance_E + adaptive_factor_E / E(h), likewise G*.
  bool adaptive = false;
  ImpactLaw impact;
  double fixed_compliance_E = 0, adaptive_factor_E = 0; ///< [1/Pa], [-]
  double fixed_compliance_G = 0, adaptive_factor_G = 0; ///< [1/Pa], [-]
};

/// Symmetric n x n table of PairProperties, looked up as table(mi, mj) in the contact loop.
class MaterialTable
{
public:
  /// `interactions[i * n + j]` must be given for every pair (symmetric; i <= j is read).
  /// `limit_normal_force`: whether the contact law clamps the normal force at zero; the exact
  /// restitution map depends on it (with tension allowed the EDEM map is already exact).
  MaterialTable(std::vector<Material> materials,
                const std::vector<InteractionProperties>& interactions,
                RestitutionMapping mapping, bool limit_normal_force = true);

  const PairProperties& operator()(int mi, int mj) const { return pairs_[mi * n_ + mj]; }
  const Material& material(int m) const { return materials_[m]; }
  int size() const { return n_; }
  int index_of(const std::string& name) const; ///< -1 when unknown
  RestitutionMapping restitution_mapping() const { return mapping_; }

private:
  int n_;
  RestitutionMapping mapping_;
  std::vector<Material> materials_;
  std::vector<PairProperties> pairs_;
};

/// Rayleigh time step T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766) [s] for a sphere of radius R
/// (Li, Xu & Thornton 2005; the EDEM convention).
double rayleigh_time(double radius, const Material& m);
} // namespace tuberflow::dem
