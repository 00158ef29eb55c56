#include "fem/material.h"

#include "fem/input_error.h"

#include <array>
#include <utility>

namespace tuberflow::fem
{
namespace
{
constexpr unsigned int n_material_ids = 2;

std::string trimmed(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, s.find_last_not_of(" \t") - b + 1);
}
} // namespace

void Material::validate(const std::string& subsection) const
{
  require(youngs_modulus > 0.0, subsection + "/Young's modulus", youngs_modulus, "> 0 Pa");
  require(poisson_ratio > -1.0 && poisson_ratio < 0.5, subsection + "/Poisson's ratio",
          poisson_ratio, "the open interval (-1, 0.5)");
  require(density > 0.0, subsection + "/Density", density, "> 0 kg/m^3");
}

void Material::declare_parameters(dealii::ParameterHandler& prm)
{
  using dealii::Patterns::Anything;
  prm.declare_entry("Young's modulus", "", Anything(),
                    "Young's modulus E [Pa], > 0 (rubber ~ 5e6, steel 210e9); required for an id "
                    "the mesh has");
  prm.declare_entry("Poisson's ratio", "", Anything(),
                    "Poisson's ratio nu [-], in (-1, 0.5); rubber 0.47 needs Q2 elements; required "
                    "for an id the mesh has");
  prm.declare_entry("Density", "", Anything(),
                    "Mass density rho [kg/m^3], > 0; required for an id the mesh has");
}

std::optional<Material> Material::parse_parameters(dealii::ParameterHandler& prm,
                                                   const std::string& subsection)
{
  const std::array<std::pair<const char*, const char*>, 3> keys = {
    {{"Young's modulus", "> 0 Pa"}, {"Poisson's ratio", "(-1, 0.5)"}, {"Density", "> 0 kg/m^3"}}};
  std::array<std::string, 3> text;
  bool any = false;
  for (std::size_t k = 0; k < keys.size(); ++k)
  {
    text[k] = trimmed(prm.get(keys[k].first));
    any = any || !text[k].empty();
  }
  if (!any)
    return std::nullopt;
  std::array<double, 3> v{};
  for (std::size_t k = 0; k < keys.size(); ++k)
  {
    v[k] = required_number(text[k], subsection + "/" + keys[k].first,
                           std::string(keys[k].second) + " (other keys of " + subsection +
                               " are set)");
  }
  Material m;
  m.youngs_modulus = v[0];
  m.poisson_ratio = v[1];
  m.density = v[2];
  m.validate(subsection);
  return m;
}

std::string missing_material_message(const unsigned int id)
{
  const std::string section = "Material " + std::to_string(id);
  return section + "/Young's modulus is not set; it is required: the mesh has cells of material "
                   "id " + std::to_string(id) + ", so " + section + " needs Young's modulus [Pa], "
                   "Poisson's ratio [-] and Density [kg/m^3]";
}

std::string material_model_name(const MaterialModel model)
{
  return model == MaterialModel::neo_hookean ? "neo-Hookean" : "linear";
}

void MaterialParameters::declare_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Material model");
  prm.declare_entry("Model", "linear", dealii::Patterns::Selection("linear|neo-Hookean"),
                    "Constitutive model of all material ids: linear = small-strain Hooke law "
                    "(one linear solve per step); neo-Hookean = compressible neo-Hookean, total "
                    "Lagrangian, Newton-Raphson (finite rotations and strains; nu in [0, 0.5))");
  prm.leave_subsection();
  for (unsigned int id = 0; id < n_material_ids; ++id)
  {
    prm.enter_subsection("Material " + std::to_string(id));
    Material::declare_parameters(prm);
    prm.leave_subsection();
  }
}

void MaterialParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Material model");
  model = prm.get("Model") == "neo-Hookean" ? MaterialModel::neo_hookean : MaterialModel::linear;
  prm.leave_subsection();
  materials.clear();
  for (unsigned int id = 0; id < n_material_ids; ++id)
  {
    const std::string name = "Material " + std::to_string(id);
    prm.enter_subsection(name);
    const std::optional<Material> m = Material::parse_parameters(prm, name);
    prm.leave_subsection();
    if (!m)
      continue;
    materials[id] = *m;
    if (model == MaterialModel::neo_hookean)
      require(materials[id].poisson_ratio >= 0.0, name + "/Poisson's ratio",
              materials[id].poisson_ratio,
              "[0, 0.5) with Material model/Model = neo-Hookean (lambda >= 0)");
  }
}
} // namespace tuberflow::fem
