#pragma once
// Section `Bonds`: parallel bonds (Paper 2 soil agglomerates; dem/bonds.h), formed once at
// `formation_time` between the soil materials (class soil_soil) and between potato and soil
// materials (class potato_soil); the constants go to dem::BondParameters.
#include "case/section.h"

#include "dem/bonds.h"

#include <string>
#include <vector>

namespace tuberflow::apps
{
struct BondSpec
{
  bool enabled = false;
  double formation_time = 0; ///< [s]
  std::vector<std::string> soil_materials, potato_materials;
  static constexpr int soil_soil = 0, potato_soil = 1; ///< class indices

  static void declare_parameters(prm::ParameterHandler& prm);
  /// Ranges are checked whether or not bonds are enabled, the material lists only when they are;
  /// with bonds enabled `bp` gets the classes.
  static BondSpec parse_parameters(Section& s, const std::vector<std::string>& material_names,
                                   dem::BondParameters& bp);
};
} // namespace tuberflow::apps
