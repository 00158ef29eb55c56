#include "machines/paper2_agglomerate/compaction_rule.h"

#include "dem/bonds.h"
#include "dem/gather.h"

#include <algorithm>
#include <cmath>

namespace tuberflow::apps
{
std::vector<std::pair<std::int64_t, std::int64_t>> compacted_pairs(const dem::DemSolver& s, int cls,
                                                                   double ratio)
{
  const dem::BondParameters& bp = s.parameters().bonds;
  const dem::BondClass& bc = bp.classes[static_cast<std::size_t>(cls)];
  std::vector<std::int64_t> local;
  for (const dem::DemSolver::PairGap& q : s.local_pairs(0.0)) // touching pairs only
  {
    if (bp.pair_class(q.material_a, q.material_b) != cls)
      continue;
    const double delta = -q.gap, R_star = q.R_a * q.R_b / (q.R_a + q.R_b);
    const double E_star = s.materials()(q.material_a, q.material_b).E_star;
    const double F = 4.0 / 3.0 * E_star * std::sqrt(R_star) * delta * std::sqrt(delta);
    const dem::BondSection g = dem::bond_section(bc, q.R_a, q.R_b);
    if (F >= ratio * bc.normal_strength * g.A)
      local.push_back(q.a), local.push_back(q.b);
  }
  const std::vector<std::int64_t> all = dem::allgather(local, s.comm());
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::size_t k = 0; k + 1 < all.size(); k += 2)
    out.emplace_back(all[k], all[k + 1]);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool CompactionRule::accept(std::int64_t a, std::int64_t b, int pair_class, double gap) const
{
  return pair_class != cls ||
         (gap < 0.0 && std::binary_search(pressed.begin(), pressed.end(), std::make_pair(a, b)));
}
} // namespace tuberflow::apps
