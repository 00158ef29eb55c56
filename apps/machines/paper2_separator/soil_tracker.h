#pragma once
// Where the soil and the potatoes of the separator are (paper Sec. 2.3.3, Figure 9). Every soil
// sphere of the agglomerate is in exactly one of:
//   removed    its centre fell below the upper strand's bars (Paper2 separator/removal depth)
//              upstream of the collection device, or is behind the tail end of the chain: it
//              fell through the chain, or off its tail (thrown back by a blade at the inlet);
//   collected  its centre is inside the collection device (impurity among the potatoes);
//   on device  still in the simulation box, neither of the above (on the bars, the blades, ...);
//   lost       left the box elsewhere without being removed or collected (flung away);
// so removed + collected + on device + lost = all soil. With `delete removed soil` (DEM sinks over
// the removal region, SeparatorLayout::removal_sinks) the solver deletes removed soil at its next
// rebuild and counts it (DemSolver::sunk); removed = deleted + those in the removal region now.
#include "machines/paper2_separator/separator_geometry.h"

#include "dem/solver.h"

#include <vector>

namespace tuberflow::apps
{
/// Global counts (see the file comment).
struct Census
{
  long long soil_on_device = 0, soil_removed = 0, soil_collected = 0, soil_lost = 0;
  long long potatoes_on_device = 0, potatoes_collected = 0, potatoes_lost = 0;
};

/// The removal record: every soil sphere seen below the chain upstream of the collector, once.
/// The list of removed ids is the same on every rank (gathered at every check), so a sphere seen
/// by two ranks (migration between checks) still counts once.
class SoilTracker
{
public:
  SoilTracker(const SeparatorLayout& g, int soil_material) : g_(g), soil_(soil_material) {}
  /// Collective: records the owned soil spheres that have just fallen through (not needed, and
  /// not to be called, when sinks delete the removed soil).
  void check(const dem::DemSolver& s);
  /// The removed ids (identical on every rank), and a continuation's restore of them.
  const std::vector<long long>& removed() const { return removed_; }
  void restore_removed(std::vector<long long> ids);
  /// Collective.
  Census census(const dem::DemSolver& s, long long soil_total, long long potato_total) const;

private:
  SeparatorLayout g_;
  int soil_;
  std::vector<long long> removed_; ///< sorted, unique, identical on every rank
};
} // namespace tuberflow::apps
