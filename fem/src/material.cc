#include "fem/material.h"

#include "fem/input_error.h"

namespace tuberflow::fem
{
namespace
{
constexpr unsigned int n_material_ids = 2;

Material default_material(const unsigned int id)
{
  Material m;
  if (id == 1) // steel rods of a pintle belt
  {
    m.youngs_modulus = 210.0e9;
    m.poisson_ratio = 0.3;
    m.density = 7850.0;
  }
  return m;
}
} // namespace

void Material::validate(const std::string& subsection) const
{
  require(youngs_modulus > 0.0, subsection + "/Young's modulus", youngs_modulus, "> 0 Pa");
  require(poisson_ratio > -1.0 && poisson_ratio < 0.5, subsection + "/Poisson's ratio",
          poisson_ratio, "the open interval (-1, 0.5)");
  require(density > 0.0, subsection + "/Density", density, "> 0 kg/m^3");
}

void Material::declare_parameters(dealii::ParameterHandler& prm, const Material& defaults)
{
  using dealii::Patterns::Double;
  prm.declare_entry("Young's modulus", std::to_string(defaults.youngs_modulus), Double(),
                    "Young's modulus E [Pa], > 0 (rubber ~ 5e6, steel 210e9)");
  prm.declare_entry("Poisson's ratio", std::to_string(defaults.poisson_ratio), Double(),
                    "Poisson's ratio nu [-], in (-1, 0.5); rubber 0.47 needs Q2 elements");
  prm.declare_entry("Density", std::to_string(defaults.density), Double(),
                    "Mass density rho [kg/m^3], > 0");
}

Material Material::parse_parameters(dealii::ParameterHandler& prm, const std::string& subsection)
{
  Material m;
  m.youngs_modulus = prm.get_double("Young's modulus");
  m.poisson_ratio = prm.get_double("Poisson's ratio");
  m.density = prm.get_double("Density");
  m.validate(subsection);
  return m;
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
    Material::declare_parameters(prm, default_material(id));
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
    materials[id] = Material::parse_parameters(prm, name);
    prm.leave_subsection();
    if (model == MaterialModel::neo_hookean)
      require(materials[id].poisson_ratio >= 0.0, name + "/Poisson's ratio",
              materials[id].poisson_ratio,
              "[0, 0.5) with Material model/Model = neo-Hookean (lambda >= 0)");
  }
}
} // namespace tuberflow::fem
