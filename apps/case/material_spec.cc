#include "case/material_spec.h"

namespace tuberflow::apps
{
namespace
{
std::vector<double> numbers(const std::string& list)
{
  std::vector<double> v;
  for (const auto& x : prm::split_string_list(list))
    v.push_back(std::stod(x));
  return v;
}

void declare_impact_law(prm::ParameterHandler& prm)
{
  namespace Patterns = prm::Patterns;
  prm.declare_entry("impact law", "off", Patterns::Selection("off|table|power"),
                    "Adaptive contact model (Paper 1): off = constant E and e; table / power = "
                    "E and e of each contact set at its first touch from the effective drop "
                    "height h = v_n^2 / (2 x 9.81 m/s^2) of its normal approach speed, kept "
                    "until the contact ends. Hertz normal force only.");
  // No defaults: Paper 1, Table 1 gives E 2.7 / 5.7 MPa and e 0.66 / 0.56 at 20 / 500 mm
  // (inputs/paper1/rig.prm sets them).
  prm.declare_entry("impact table heights", "", Required(Patterns::List(Patterns::Double(0))),
                    "table: effective drop heights h [m], ascending (interpolation linear in ln h, "
                    "constant beyond the ends; required for the table law)");
  prm.declare_entry("impact table Young's moduli", "",
                    Required(Patterns::List(Patterns::Double(0))),
                    "table: E at those heights [Pa] (required for the table law)");
  prm.declare_entry("impact table restitutions", "",
                    Required(Patterns::List(Patterns::Double(0, 1))),
                    "table: e at those heights [-] (required for the table law)");
  prm.declare_entry("impact reference height", "", Required(Patterns::Double(0)),
                    "power: h_ref [m] (required for the power law)");
  prm.declare_entry("impact reference Young's modulus", "", Required(Patterns::Double(0)),
                    "power: E at h_ref [Pa]; E = E_ref (h / h_ref)^exponent (required)");
  prm.declare_entry("impact Young's modulus exponent", "", Required(Patterns::Double()),
                    "power: exponent [-] (required)");
  prm.declare_entry("impact reference restitution", "", Required(Patterns::Double(0, 1)),
                    "power: e at h_ref [-]; e = e_ref (h / h_ref)^exponent (required)");
  prm.declare_entry("impact restitution exponent", "", Required(Patterns::Double()),
                    "power: exponent [-] (required)");
}

void check_impact_table(Section& s, const dem::ImpactLaw& l)
{
  if (l.heights.empty() || l.heights.size() != l.youngs_moduli.size() ||
      l.heights.size() != l.restitutions.size())
    throw InputError(s.path("impact table heights") +
                     ", Young's moduli and restitutions must be non-empty "
                     "lists of the same length (" +
                     std::to_string(l.heights.size()) + ", " +
                     std::to_string(l.youngs_moduli.size()) + ", " +
                     std::to_string(l.restitutions.size()) + ")");
  for (std::size_t k = 0; k < l.heights.size(); ++k)
  {
    if (!(l.heights[k] > 0) || (k > 0 && !(l.heights[k] > l.heights[k - 1])))
      throw InputError(s.path("impact table heights") + " = " + s.text("impact table heights") +
                       " must be positive and strictly ascending");
    if (!(l.youngs_moduli[k] > 0))
      throw InputError(s.path("impact table Young's moduli") + " = " +
                       s.text("impact table Young's moduli") + ": every entry must be in (0, inf)");
    if (!(l.restitutions[k] > 0))
      throw InputError(s.path("impact table restitutions") + " = " +
                       s.text("impact table restitutions") + ": every entry must be in (0, 1]");
  }
}

dem::ImpactLaw parse_impact_law(Section& s)
{
  dem::ImpactLaw l;
  const std::string type = s.text("impact law");
  if (type == "off")
    return l;
  if (type == "table")
  {
    l.type = dem::ImpactLaw::Type::table;
    for (const char* key :
         {"impact table heights", "impact table Young's moduli", "impact table restitutions"})
      s.require(key, "a list of numbers");
    l.heights = numbers(s.text("impact table heights"));
    l.youngs_moduli = numbers(s.text("impact table Young's moduli"));
    l.restitutions = numbers(s.text("impact table restitutions"));
    check_impact_table(s, l);
    return l;
  }
  l.type = dem::ImpactLaw::Type::power;
  l.reference_height = s.positive("impact reference height");
  l.youngs_modulus_ref = s.positive("impact reference Young's modulus");
  l.youngs_modulus_exponent = s.real("impact Young's modulus exponent");
  l.restitution_ref = s.in_range("impact reference restitution", 0, 1, true, false);
  l.restitution_exponent = s.real("impact restitution exponent");
  return l;
}
} // namespace

void MaterialSpec::declare_parameters(prm::ParameterHandler& prm, const CaseNames& names)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection("Materials");
  prm.declare_entry("names", "", Patterns::List(Patterns::Anything()),
                    "Names of the materials (each gets a subsection of that name).");
  for (const auto& m : names.materials)
  {
    prm.enter_subsection(m);
    prm.declare_entry("Young's modulus", "", Patterns::Anything(), "E [Pa], > 0 (required)");
    prm.declare_entry("Poisson ratio", "", Patterns::Anything(), "nu [-], in (-1, 0.5) (required)");
    prm.declare_entry("density", "", Patterns::Anything(), "rho [kg/m^3], > 0 (required)");
    declare_impact_law(prm);
    prm.leave_subsection();
  }
  prm.leave_subsection();
}

std::vector<dem::Material> MaterialSpec::parse_parameters(Section& s, dem::NormalModel normal_model)
{
  std::vector<dem::Material> materials;
  s.enter("Materials");
  const auto names = prm::split_string_list(s.text("names"));
  if (names.empty())
    throw InputError("Materials/names is empty: define at least one material");
  for (const auto& m : names)
  {
    s.enter(m);
    dem::Material mat;
    mat.name = m;
    mat.youngs_modulus = s.required_in_range("Young's modulus", 0, inf, true, true);
    mat.poisson_ratio = s.required_in_range("Poisson ratio", -1, 0.5, true, true);
    mat.density = s.required_in_range("density", 0, inf, true, true);
    mat.impact = parse_impact_law(s);
    if (mat.impact.type != dem::ImpactLaw::Type::off && normal_model != dem::NormalModel::hertz)
      throw InputError(s.path("impact law") + " = " + s.text("impact law") +
                       " needs Contact model/normal force = hertz");
    materials.push_back(mat);
    s.leave();
  }
  s.leave();
  return materials;
}
} // namespace tuberflow::apps
