#pragma once
// Section `Materials`: the named materials (elastic constants, density, the adaptive contact
// model's impact law). Every value is required: there is no default material.
#include "case/case_names.h"
#include "case/section.h"

#include "dem/contact_law.h"
#include "dem/material.h"

#include <vector>

namespace tuberflow::apps
{
struct MaterialSpec
{
  static void declare_parameters(prm::ParameterHandler& prm, const CaseNames& names);
  /// The materials of Materials/names, in that order; the impact law needs the Hertz law.
  static std::vector<dem::Material> parse_parameters(Section& s, dem::NormalModel normal_model);
};
} // namespace tuberflow::apps
