#pragma once
// Section `Domain`: the simulation box and its periodic directions (machines that build their
// own geometry replace it, CaseSetup::set_closed_domain).
#include "case/section.h"

#include "dem/domain.h"

namespace tuberflow::apps
{
struct DomainSpec
{
  static void declare_parameters(prm::ParameterHandler& prm);
  /// Throws InputError unless the upper corner exceeds the lower one on every axis. The corners
  /// have no default; when neither is set, `corners_set` is false and the box is left empty
  /// for a machine to set (read_case: an error if none does).
  static dem::DomainParameters parse_parameters(Section& s, bool& corners_set);
};
} // namespace tuberflow::apps
