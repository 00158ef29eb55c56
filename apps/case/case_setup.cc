#include "case/case_setup.h"

#include "case/components.h"
#include "case/domain_spec.h"
#include "case/generic_case.h"
#include "case/interaction_spec.h"
#include "case/solver_spec.h"

#include <algorithm>
#include <fstream>
#include <limits>

namespace tuberflow::apps
{
using prm::ParameterHandler;
using Components = std::vector<std::shared_ptr<CaseComponent>>;

namespace
{
/// Every section, the components' first (in registration order).
void declare_all(ParameterHandler& prm, const CaseNames& names, const Components& components)
{
  for (const auto& c : components)
  {
    c->declare_parameters(prm);
    if (const std::string key = c->names_key(); !key.empty())
    {
      const auto it = names.component_names.find(c->section() + "/" + key);
      c->declare_named(prm, it == names.component_names.end() ? std::vector<std::string>{}
                                                              : it->second);
    }
  }
  SimulationSpec::declare_parameters(prm);
  DomainSpec::declare_parameters(prm);
  SolverSpec::declare_parameters(prm);
  MaterialSpec::declare_parameters(prm, names);
  InteractionSpec::declare_parameters(prm, names);
  WallSpec::declare_parameters(prm, names);
  InsertionSpec::declare_parameters(prm, names);
  BondSpec::declare_parameters(prm);
  OutputSpec::declare_parameters(prm);
}

/// Declares and parses until the named structure is stable, then parses strictly.
void parse(ParameterHandler& prm, const std::string& file,
           const std::vector<std::string>& overrides, const Components& components)
{
  constexpr int max_passes = 8; // names name further names (walls -> segments): two passes suffice
  CaseNames names;
  for (int pass = 0; pass < max_passes; ++pass)
  {
    prm.clear();
    declare_all(prm, names, components);
    prm.parse_input(file, "", /*skip_undefined=*/true);
    apply_overrides(prm, overrides, /*skip_undefined=*/true);
    std::vector<std::pair<std::string, std::string>> named_keys;
    for (const auto& c : components)
      if (const std::string key = c->names_key(); !key.empty())
        named_keys.emplace_back(c->section(), key);
    CaseNames now = CaseNames::read(prm, names, named_keys);
    if (now == names)
      break;
    names = std::move(now);
  }
  names.check();
  prm.clear();
  declare_all(prm, names, components);
  prm.parse_input(file, "", /*skip_undefined=*/false);
  apply_overrides(prm, overrides, /*skip_undefined=*/false);
}

std::string join(const std::vector<std::string>& v, const std::string& sep,
                 const std::string& last_sep)
{
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i == 0 ? "" : i + 1 == v.size() ? last_sep : sep) + v[i];
  return s;
}

/// Reads every component's section; keeps the enabled ones (at most one machine, GenericCase if
/// none) and lets them configure the case.
void parse_components(Section& s, CaseSetup& c, const Components& all)
{
  std::vector<std::string> enables;
  std::vector<std::shared_ptr<Machine>> machines;
  for (const auto& component : all)
  {
    component->parse_parameters(s);
    const auto machine = std::dynamic_pointer_cast<Machine>(component);
    if (machine)
      enables.push_back(component->section() + "/enable");
    if (component->enabled())
      machine ? machines.push_back(machine) : c.components.push_back(component);
  }
  if (machines.size() > 1)
    throw InputError("more than one of " + join(enables, ", ", " and ") +
                     " is true: one machine per case");
  if (c.insertions.empty() && machines.empty())
    throw InputError("Insertion/names is empty: the case has no particles (and none of " +
                     join(enables, ", ", ", ") + " is true)");
  c.machine = machines.empty() ? std::make_shared<GenericCase>() : machines.front();
  c.machine->configure(c);
  for (const auto& component : c.components)
    component->configure(c);
}

std::string stem(const std::string& file)
{
  const auto slash = file.find_last_of('/');
  std::string name = file.substr(slash == std::string::npos ? 0 : slash + 1);
  if (const auto dot = name.rfind('.'); dot != std::string::npos)
    name.resize(dot);
  return name;
}

std::string dir_of(const std::string& file)
{
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : file.substr(0, slash);
}

std::vector<std::string> names_of(const std::vector<dem::Material>& materials)
{
  std::vector<std::string> n;
  for (const auto& m : materials)
    n.push_back(m.name);
  return n;
}
} // namespace

CaseSetup read_case(const std::string& prm_file, const std::vector<std::string>& overrides)
{
  if (!std::ifstream(prm_file).good())
    throw InputError("case file '" + prm_file + "' does not exist");
  const Components components = make_case_components();
  ParameterHandler prm;
  parse(prm, prm_file, overrides, components);
  Section s(prm);
  CaseSetup c;
  c.file = prm_file;
  c.name = stem(prm_file);
  c.dir = dir_of(prm_file);
  c.simulation = SimulationSpec::parse_parameters(s, c.solver);
  c.domain = DomainSpec::parse_parameters(s, c.domain_set);
  SolverSpec::parse_parameters(s, c.solver, c.restitution_mapping);
  c.materials = MaterialSpec::parse_parameters(s, c.solver.normal_model);
  c.insertions = InsertionSpec::parse_parameters(s, c.dir);
  c.walls = WallSpec::parse_parameters(s, c.dir);
  for (const auto& i : c.insertions)
    c.particle_materials.insert(i.material);
  for (const auto& w : c.walls)
    c.wall_materials.insert(w.material);
  parse_components(s, c, components);
  if (!c.simulation.end_time_set && c.machine->stops_at_end_time())
  {
    s.enter("Simulation");
    s.positive("end time"); // throws: "Simulation/end time is not set; it is required, ..."
  }
  if (!c.domain_set)
    throw InputError("Domain/lower corner is not set; it is required (with Domain/upper corner) "
                     "where no machine sets the domain, three comma-separated numbers [m]");
  InteractionSpec::parse_parameters(s, c.materials, c.particle_materials, c.wall_materials,
                                    c.interactions, c.pairs_meet);
  c.bonds = BondSpec::parse_parameters(s, names_of(c.materials), c.solver.bonds);
  c.output = OutputSpec::parse_parameters(s);
  c.machine->check(c);
  for (const auto& component : c.components)
    component->check(c);
  return c;
}

std::string case_key_value(const std::string& prm_file, const std::vector<std::string>& overrides,
                           const std::string& key)
{
  if (!std::ifstream(prm_file).good())
    throw InputError("case file '" + prm_file + "' does not exist");
  ParameterHandler prm;
  parse(prm, prm_file, overrides, make_case_components());
  if (const std::string* v = prm.find(key))
    return *v;
  throw InputError("'" + key + "' is not a key of the case " + prm_file +
                   " ('tuberflow run --print-parameters " + prm_file + "' lists them)");
}

std::vector<std::string> case_key_options(const std::string& prm_file, const std::string& key)
{
  case_key_value(prm_file, {}, key); // the key exists (or a message naming it)
  ParameterHandler prm;
  parse(prm, prm_file, {}, make_case_components());
  return prm.selection_options(key);
}

void print_parameters(const std::string& prm_file, std::ostream& out)
{
  const Components components = make_case_components();
  ParameterHandler prm;
  if (!prm_file.empty())
    parse(prm, prm_file, {}, components);
  else
    declare_all(prm, CaseNames{}, components);
  prm.print_parameters(out, ParameterHandler::PRM);
}

int CaseSetup::material_index(const std::string& material) const
{
  for (std::size_t m = 0; m < materials.size(); ++m)
    if (materials[m].name == material)
      return static_cast<int>(m);
  throw InputError("no material named '" + material + "'");
}

namespace
{
void require_material(const CaseSetup& c, const std::string& key, const std::string& name)
{
  if (std::none_of(c.materials.begin(), c.materials.end(),
                   [&](const dem::Material& m) { return m.name == name; }))
    throw InputError(key + " = '" + name + "' is not one of Materials/names (" +
                     join(names_of(c.materials), ", ", ", ") + ")");
}
} // namespace

void CaseSetup::use_particle_material(const std::string& key, const std::string& material)
{
  require_material(*this, key, material);
  particle_materials.insert(material);
}

void CaseSetup::use_wall_material(const std::string& key, const std::string& material)
{
  require_material(*this, key, material);
  wall_materials.insert(material);
}

void CaseSetup::set_closed_domain(const dem::Box& box)
{
  domain.lower = box.lo;
  domain.upper = box.hi;
  domain.periodic = {false, false, false};
  domain_set = true;
}

std::string CaseSetup::resolve(const std::string& file) const
{
  return file.empty() || file[0] == '/' ? file : dir + "/" + file;
}

double choose_time_step(const CaseSetup& c, const dem::ParticleStore& p)
{
  if (c.solver.time_step > 0)
    return c.solver.time_step;
  double t_min = std::numeric_limits<double>::infinity(); // an empty store does not constrain dt
  for (std::size_t i = 0; i < p.size(); ++i)
    t_min = std::min(t_min, dem::rayleigh_time(p.radius[i], c.materials[p.material[i]]));
  // Bonds are stiffer than the soft contacts of soil: their stability estimate, with the same
  // safety fraction (2 / omega_max -> fraction of it).
  if (c.bonds.enabled)
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t k = 0; k < c.solver.bonds.classes.size(); ++k)
        for (int mj = 0; mj < c.solver.bonds.n_materials; ++mj)
          if (c.solver.bonds.pair_class(p.material[i], mj) == static_cast<int>(k))
          {
            t_min = std::min(t_min, dem::bond_stable_time_step(c.solver.bonds.classes[k],
                                                               p.radius[i], p.mass[i]));
            break;
          }
  return c.simulation.rayleigh_fraction * t_min;
}

dem::MaterialTable make_material_table(const CaseSetup& c)
{
  return dem::MaterialTable(c.materials, c.interactions, c.restitution_mapping,
                            c.solver.contact.limit_normal_force);
}

std::vector<dem::Wall> make_walls(const CaseSetup& c)
{
  std::vector<dem::Wall> walls;
  for (const auto& w : c.walls)
  {
    int mat = 0;
    for (std::size_t m = 0; m < c.materials.size(); ++m)
      if (c.materials[m].name == w.material)
        mat = static_cast<int>(m);
    walls.push_back(w.make(mat));
  }
  return walls;
}
} // namespace tuberflow::apps
