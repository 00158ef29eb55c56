#include "case/interaction_spec.h"

namespace tuberflow::apps
{
void InteractionSpec::declare_parameters(prm::ParameterHandler& prm, const CaseNames& names)
{
  namespace Patterns = prm::Patterns;
  prm.enter_subsection("Interactions");
  for (std::size_t i = 0; i < names.materials.size(); ++i)
    for (std::size_t j = i; j < names.materials.size(); ++j)
    {
      prm.enter_subsection(names.materials[i] + "-" + names.materials[j]);
      prm.declare_entry(
          "restitution", "", Patterns::Anything(),
          "coefficient of restitution e [-], in (0, 1] (required for pairs that meet)");
      prm.declare_entry("friction", "", Patterns::Anything(),
                        "Coulomb sliding friction mu_s [-], >= 0 (required for pairs that meet)");
      prm.declare_entry("rolling friction", "", Patterns::Anything(),
                        "rolling resistance mu_r [-], >= 0 (required for pairs that meet)");
      prm.leave_subsection();
    }
  prm.leave_subsection();
}

void InteractionSpec::parse_parameters(Section& s, const std::vector<dem::Material>& materials,
                                       const std::set<std::string>& particle_materials,
                                       const std::set<std::string>& wall_materials,
                                       std::vector<dem::InteractionProperties>& interactions,
                                       std::vector<char>& pairs_meet)
{
  const std::size_t n = materials.size();
  interactions.assign(n * n, {});
  pairs_meet.assign(n * n, 0);
  s.enter("Interactions");
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j)
    {
      const std::string& a = materials[i].name;
      const std::string& b = materials[j].name;
      const bool meet = (particle_materials.count(a) &&
                         (particle_materials.count(b) || wall_materials.count(b))) ||
                        (particle_materials.count(b) && wall_materials.count(a));
      s.enter(a + "-" + b);
      dem::InteractionProperties ip;
      pairs_meet[i * n + j] = pairs_meet[j * n + i] = meet;
      if (meet)
      {
        ip.restitution = s.required_in_range("restitution", 0, 1, true, false);
        ip.friction = s.required_in_range("friction", 0, inf, false, true);
        ip.rolling_friction = s.required_in_range("rolling friction", 0, inf, false, true);
      }
      interactions[i * n + j] = interactions[j * n + i] = ip;
      s.leave();
    }
  s.leave();
}
} // namespace tuberflow::apps
