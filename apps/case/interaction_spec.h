#pragma once
// Section `Interactions`: restitution, sliding and rolling friction of every pair of materials
// that can meet (a particle material with a particle or wall material), required for those
// pairs (no silent defaults); subsections are named `A-B` in the order of Materials/names.
#include "case/case_names.h"
#include "case/section.h"

#include "dem/material.h"

#include <set>
#include <string>
#include <vector>

namespace tuberflow::apps
{
struct InteractionSpec
{
  static void declare_parameters(prm::ParameterHandler& prm, const CaseNames& names);
  /// Fills the n x n symmetric tables `interactions` and `pairs_meet` (n materials).
  static void parse_parameters(Section& s, const std::vector<dem::Material>& materials,
                               const std::set<std::string>& particle_materials,
                               const std::set<std::string>& wall_materials,
                               std::vector<dem::InteractionProperties>& interactions,
                               std::vector<char>& pairs_meet);
};
} // namespace tuberflow::apps
