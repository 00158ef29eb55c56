#pragma once
// Isotropic elastic materials and their parameters: the elastic constants per material id, and
// the constitutive model of the whole part (small-strain Hooke or finite-strain neo-Hookean).
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <map>
#include <optional>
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

  /// Declares "Young's modulus", "Poisson's ratio", "Density" in the current subsection, without
  /// defaults (no silent defaults: apps/README.md). Patterns are deliberately wide so that
  /// validate() can give the physical message.
  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads the current subsection and validates (subsection name used in messages). None of the
  /// three keys set: no material (nullopt; a mesh cell with this id is then an input error of
  /// the solver); some set: InputError naming the first one that is not.
  static std::optional<Material> parse_parameters(dealii::ParameterHandler& prm,
                                                  const std::string& subsection);
};

/// Material per deal.II material id of the mesh cells.
using MaterialTable = std::map<dealii::types::material_id, Material>;

/// Constitutive model of all cells of a part (E, nu, rho from the table in both cases).
enum class MaterialModel
{
  /// Small-strain Hooke law, sigma = lambda tr(eps) I + 2 mu eps: one linear solve per step.
  linear,
  /// Compressible neo-Hookean solid in total-Lagrangian form (see neo_hookean.h), solved with
  /// Newton-Raphson: finite rotations and strains of rubber. Reduces to `linear` as u -> 0.
  neo_hookean
};

/// The input error of a mesh with cells of material id `id` that the part file gives no
/// "Material <id>" keys for.
std::string missing_material_message(unsigned int id);

/// "linear" | "neo-Hookean" (the spelling of the input key).
std::string material_model_name(MaterialModel model);

/// Parameters of the material table: subsections "Material 0" and "Material 1" (no defaults:
/// each id the mesh has must be given), matching cell material ids 0 and 1, and the subsection
/// "Material model" (key "Model" = linear | neo-Hookean, default linear).
struct MaterialParameters
{
  MaterialTable materials;
  MaterialModel model = MaterialModel::linear;

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Also throws InputError for nu < 0 with the neo-Hookean model (lambda < 0 would make the
  /// volumetric energy lambda/2 (ln J)^2 concave).
  void parse_parameters(dealii::ParameterHandler& prm);
};
} // namespace tuberflow::fem
