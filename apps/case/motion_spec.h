#pragma once
// Subsection `Walls/<wall>/Motion`: the prescribed motion of a wall (dem::Kinematics): static,
// translation, rotation, a sequence of named segments (e.g. rotate half a circle, then
// translate), or carried along a closed chain path round two sprockets.
#include "case/section.h"

#include "dem/kinematics.h"

#include <string>
#include <vector>

namespace tuberflow::apps
{
struct MotionSpec
{
  /// Declares subsection `Motion` in the current (wall) subsection, with `segments` as named.
  static void declare_parameters(prm::ParameterHandler& prm,
                                 const std::vector<std::string>& segments);
  /// Reads subsection `Motion` of the current wall subsection.
  static dem::Kinematics parse_parameters(Section& s);
};
} // namespace tuberflow::apps
