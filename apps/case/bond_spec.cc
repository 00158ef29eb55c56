#include "case/bond_spec.h"

#include <algorithm>

namespace tuberflow::apps
{
namespace
{
void declare_bond_class(prm::ParameterHandler& prm, const std::string& cls)
{
  namespace Patterns = prm::Patterns;
  // No defaults: Paper 2 gives one set (Table 3, between soil particles) and none for
  // potato-soil; inputs/paper2/materials.prm states which it uses.
  const std::string req = "; required where bonds of this class can form)";
  prm.enter_subsection(cls);
  prm.declare_entry("normal stiffness per unit area", "", Required(Patterns::Double()),
                    "S_n [N/m^3] (> 0" + req);
  prm.declare_entry("shear stiffness per unit area", "", Required(Patterns::Double()),
                    "S_t [N/m^3] (> 0" + req);
  prm.declare_entry("normal critical stress", "", Required(Patterns::Double()),
                    "sigma_c, tensile strength [Pa] (> 0" + req);
  prm.declare_entry("shear critical stress", "", Required(Patterns::Double()),
                    "tau_c, shear strength [Pa] (> 0" + req);
  prm.declare_entry("bond radius multiplier", "1", Patterns::Double(),
                    "lambda: bond radius R_B = lambda x min(R_a, R_b) [-] (> 0)");
  prm.leave_subsection();
}

dem::BondClass parse_bond_class(Section& s, const char* cls)
{
  s.enter(cls);
  dem::BondClass k;
  k.name = std::string(cls) == "soil-soil" ? "soil_soil" : "potato_soil";
  k.normal_stiffness = s.positive("normal stiffness per unit area");
  k.shear_stiffness = s.positive("shear stiffness per unit area");
  k.normal_strength = s.positive("normal critical stress");
  k.shear_strength = s.positive("shear critical stress");
  k.radius_multiplier = s.positive("bond radius multiplier");
  s.leave();
  return k;
}

/// Indices of the materials listed under `key`; InputError naming an unknown one.
std::vector<int> material_indices(Section& s, const char* key,
                                  const std::vector<std::string>& material_names,
                                  std::vector<std::string>& names)
{
  names = prm::split_string_list(s.text(key));
  std::vector<int> idx;
  std::string all;
  for (const auto& m : material_names)
    all += (all.empty() ? "" : ", ") + m;
  for (const auto& n : names)
  {
    const auto it = std::find(material_names.begin(), material_names.end(), n);
    if (it == material_names.end())
      throw InputError(s.path(key) + " = '" + s.text(key) + "': '" + n +
                       "' is not one of Materials/names (" + all + ")");
    idx.push_back(static_cast<int>(it - material_names.begin()));
  }
  return idx;
}
} // namespace

void BondSpec::declare_parameters(prm::ParameterHandler& prm)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection("Bonds");
  prm.declare_entry(
      "enable", "false", Patterns::Bool(),
      "Parallel bonds (Potyondy & Cundall 2004; EDEM Hertz-Mindlin with bonding): elastic "
      "beams glued between close particles at `formation time`, acting in addition to "
      "the contact force and breaking for good when -F_n/A + 2|M_t| R_B/J > normal "
      "critical stress or |F_t|/A + |M_n| R_B/J > shear critical stress (Paper 2, soil "
      "agglomerates).");
  prm.declare_entry("soil materials", "", Patterns::List(Patterns::Anything()),
                    "Materials bonded as soil: soil-soil bonds between any two of them.");
  prm.declare_entry(
      "potato materials", "", Patterns::List(Patterns::Anything()),
      "Materials bonded as potato: potato-soil bonds with the soil materials (tuber "
      "clumps bond through their member spheres); potatoes never bond to each other.");
  prm.declare_entry("formation time", "0", Patterns::Double(),
                    "Time the bonds form, once [s] (>= 0; e.g. after the agglomerate has been "
                    "compressed; after the end time: no bonds form, with a warning).");
  prm.declare_entry("formation gap", "", Required(Patterns::Double()),
                    "A pair bonds when its centre distance is below contact radius ratio x (R_a + "
                    "R_b) + formation gap [m] (>= 0, required with bonds; Paper 2: 0.5 mm "
                    "threshold).");
  prm.declare_entry("contact radius ratio", "1", Patterns::Double(),
                    "Contact radius / physical radius [-] (>= 1; Paper 2: 5.5 mm / 5 mm = 1.1 with "
                    "formation gap 0 bonds the spheres whose contact radii overlap).");
  for (const std::string cls : {"soil-soil", "potato-soil"})
    declare_bond_class(prm, cls);
  prm.leave_subsection();
}

BondSpec BondSpec::parse_parameters(Section& s, const std::vector<std::string>& material_names,
                                    dem::BondParameters& bp)
{
  BondSpec b;
  s.enter("Bonds");
  b.enabled = s.boolean("enable");
  if (b.enabled)
  {
    b.formation_time = s.in_range("formation time", 0, inf, false, true);
    const std::vector<int> soil =
        material_indices(s, "soil materials", material_names, b.soil_materials);
    const std::vector<int> potato =
        material_indices(s, "potato materials", material_names, b.potato_materials);
    if (soil.empty())
      throw InputError(s.path("soil materials") +
                       " is empty: bonds need at least one soil material");
    for (int p : potato)
      if (std::find(soil.begin(), soil.end(), p) != soil.end())
        throw InputError(s.path("potato materials") + ": '" + material_names[p] +
                         "' is also a soil material; a material bonds either as soil or as potato");
    bp = dem::BondParameters{};
    bp.formation_gap = s.in_range("formation gap", 0, inf, false, true);
    bp.contact_radius_ratio = s.in_range("contact radius ratio", 1, inf, false, true);
    // Class indices BondSpec::soil_soil, potato_soil; potato-soil is read only where it is used.
    bp.classes = {parse_bond_class(s, "soil-soil"), dem::BondClass{}};
    bp.classes[potato_soil].name = "potato_soil";
    if (!potato.empty())
      bp.classes[potato_soil] = parse_bond_class(s, "potato-soil");
    bp.set_materials(static_cast<int>(material_names.size()));
    for (int i : soil)
    {
      for (int j : soil)
        bp.set_class(i, j, BondSpec::soil_soil);
      for (int p : potato)
        bp.set_class(p, i, BondSpec::potato_soil);
    }
  }
  s.leave();
  return b;
}
} // namespace tuberflow::apps
