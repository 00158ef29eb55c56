#pragma once
// The names of a case's named entities (materials, walls with their motion segments, insertion
// batches). The keys a case declares depend on them, so reading a case is a fixed point: declare
// with the names known so far, parse leniently, read the names, repeat until they are stable,
// then declare and parse strictly (case_setup.cc).
#include "util/prm_reader.h"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace tuberflow::apps
{
struct CaseNames
{
  std::vector<std::string> materials, walls, insertions;
  std::map<std::string, std::vector<std::string>> segments; ///< per wall
  /// Per component's names key ("Coupling/parts"): the names it lists (CaseComponent::names_key).
  std::map<std::string, std::vector<std::string>> component_names;
  bool operator==(const CaseNames& o) const
  {
    return materials == o.materials && walls == o.walls && insertions == o.insertions &&
           segments == o.segments && component_names == o.component_names;
  }

  /// The names as parsed; segment lists only of walls already declared in `declared`;
  /// `named_keys`: (section, key) of the components that list names.
  static CaseNames read(prm::ParameterHandler& prm, const CaseNames& declared,
                        const std::vector<std::pair<std::string, std::string>>& named_keys);
  /// InputError unless every name list holds distinct, non-empty names without '/' or '-'.
  void check() const;
};
} // namespace tuberflow::apps
