#pragma once
// The Paper 2 soil-soil compaction bond rule (inputs/paper2/agglomerate.md, "Bond formation
// rule"; `Paper2 agglomerate/soil-soil bond rule = compaction`): at the end of the hold, the
// touching pairs of a bond class that the load presses together with an elastic Hertz force
//   F = 4/3 E* sqrt(R*) delta^(3/2)   (Hertz 1882; R* = R_a R_b / (R_a + R_b), delta = overlap)
// of at least ratio x sigma_c pi R_B^2, the tensile strength of the bond the pair would carry
// (Potyondy & Cundall 2004; Paper 2 Table 3), are listed; after the release the listed pairs that
// still touch bond (CompactionRule::accept, a DemSolver::BondFilter).
#include "dem/solver.h"

#include <cstdint>
#include <utility>
#include <vector>

namespace tuberflow::apps
{
/// Collective: the (a, b) gid pairs (a < b) of bond class `cls` pressed with F >= ratio x
/// sigma_c pi R_B^2, from all ranks, sorted and unique (the same list on every rank, so that the
/// bonds formed from it do not depend on the partition).
std::vector<std::pair<std::int64_t, std::int64_t>> compacted_pairs(const dem::DemSolver& s, int cls,
                                                                   double ratio);

/// The filter of form_bonds for the rule: pairs of class `cls` bond only if listed in `pressed`
/// and touching (gap < 0); other classes bond as the formation distance says.
struct CompactionRule
{
  int cls = -1;
  std::vector<std::pair<std::int64_t, std::int64_t>> pressed; ///< sorted (compacted_pairs)
  bool accept(std::int64_t a, std::int64_t b, int pair_class, double gap) const;
};
} // namespace tuberflow::apps
