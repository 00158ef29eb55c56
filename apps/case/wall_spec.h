#pragma once
// Section `Walls`: the case's own walls (plane, plate, cylinder, box, STL mesh), each with its
// material and motion (motion_spec.h). Machines add theirs after these (case_component.h).
#include "case/case_names.h"
#include "case/section.h"

#include "dem/kinematics.h"
#include "dem/walls.h"

#include <set>
#include <string>
#include <vector>

namespace tuberflow::apps
{
struct WallSpec
{
  std::string name;
  dem::WallGeometry geometry;
  std::string material;
  dem::Kinematics motion;
  std::string mesh_file; ///< for meshes (checked to exist before the run starts)
  double mesh_scale = 1; ///< factor from the STL file's units to m

  static void declare_parameters(prm::ParameterHandler& prm, const CaseNames& names);
  /// The walls of Walls/names; mesh files are resolved against `case_dir` and must exist.
  static std::vector<WallSpec> parse_parameters(Section& s, const std::string& case_dir);
  /// The wall (its mesh read now; InputError naming the wall's `file` key if it cannot be).
  dem::Wall make(int material) const;
};
} // namespace tuberflow::apps
