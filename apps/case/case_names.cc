#include "case/case_names.h"

#include "util/input_error.h"

#include <algorithm>
#include <set>

namespace tuberflow::apps
{
namespace
{
std::vector<std::string> names_of(prm::ParameterHandler& prm, const char* section)
{
  prm.enter_subsection(section);
  auto v = prm::split_string_list(prm.get("names"));
  prm.leave_subsection();
  return v;
}

void check_unique(const std::vector<std::string>& v, const std::string& key)
{
  std::set<std::string> s;
  for (const auto& x : v)
  {
    if (x.empty() || x.find_first_of("/-") != std::string::npos)
      throw InputError(key + ": name '" + x +
                       "' must be non-empty and contain neither '/' nor '-'");
    if (!s.insert(x).second)
      throw InputError(key + ": name '" + x + "' appears twice");
  }
}
} // namespace

CaseNames CaseNames::read(prm::ParameterHandler& prm, const CaseNames& declared,
                          const std::vector<std::pair<std::string, std::string>>& named_keys)
{
  CaseNames n;
  n.materials = names_of(prm, "Materials");
  n.walls = names_of(prm, "Walls");
  n.insertions = names_of(prm, "Insertion");
  prm.enter_subsection("Walls");
  for (const auto& w : n.walls)
  {
    if (std::find(declared.walls.begin(), declared.walls.end(), w) == declared.walls.end())
      continue;
    prm.enter_subsection(w);
    prm.enter_subsection("Motion");
    n.segments[w] = prm::split_string_list(prm.get("segments"));
    prm.leave_subsection();
    prm.leave_subsection();
  }
  prm.leave_subsection();
  for (const auto& [section, key] : named_keys)
  {
    prm.enter_subsection(section);
    n.component_names[section + "/" + key] = prm::split_string_list(prm.get(key));
    prm.leave_subsection();
  }
  return n;
}

void CaseNames::check() const
{
  check_unique(materials, "Materials/names");
  check_unique(walls, "Walls/names");
  check_unique(insertions, "Insertion/names");
  for (const auto& [key, v] : component_names)
    check_unique(v, key);
}
} // namespace tuberflow::apps
