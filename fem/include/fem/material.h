#pragma once
// Isotropic linear elastic material (small strain) and its parameters.
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <map>
#include <string>

namespace tuberflow::fem
{
/// Isotropic Hooke material: sigma = lambda tr(eps) I + 2 mu eps.
struct Material
{
  double youngs_modulus = 5.0e6; ///< E [Pa]
  double poisson_ratio = 0.47;   ///< nu [-]
  double density = 1100.0;       ///< rho [kg/m^3]

  /// Lame's first parameter lambda = E nu / ((1 + nu)(1 - 2 nu)) [Pa].
  double lambda() const
  {
    return youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
  }
  /// Shear modulus mu = E / (2 (1 + nu)) [Pa].
  double mu() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }

  /// Throws InputError naming `subsection/key` unless E > 0, -1 < nu < 1/2, rho > 0.
  void validate(const std::string& subsection) const;

  /// Declares "Young's modulus", "Poisson's ratio", "Density" in the current subsection, with the
  /// given defaults. Patterns are deliberately wide so that validate() can give the physical message.
  static void declare_parameters(dealii::ParameterHandler& prm, const Material& defaults);
  /// Reads the current subsection and validates (subsection name used in messages).
  static Material parse_parameters(dealii::ParameterHandler& prm, const std::string& subsection);
};

/// Material per deal.II material id of the mesh cells.
using MaterialTable = std::map<dealii::types::material_id, Material>;

/// Parameters of the material table: subsections "Material 0" (rubber by default) and
/// "Material 1" (steel by default), matching cell material ids 0 and 1.
struct MaterialParameters
{
  MaterialTable materials;

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
};
} // namespace tuberflow::fem
