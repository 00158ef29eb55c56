#include "machines/paper2_separator/soil_tracker.h"

#include "dem/gather.h"

#include <algorithm>

namespace tuberflow::apps
{
void SoilTracker::check(const dem::DemSolver& s)
{
  const dem::ParticleStore& p = s.particles();
  std::vector<long long> fresh;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (p.clump[i] == 0 && p.material[i] == soil_ && g_.removed(p.x[i]) &&
        !std::binary_search(removed_.begin(), removed_.end(), p.gid[i]))
      fresh.push_back(p.gid[i]);
  const std::vector<long long> all = dem::allgather(fresh, s.comm());
  if (all.empty())
    return;
  removed_.insert(removed_.end(), all.begin(), all.end());
  std::sort(removed_.begin(), removed_.end());
  removed_.erase(std::unique(removed_.begin(), removed_.end()), removed_.end());
}

void SoilTracker::restore_removed(std::vector<long long> ids)
{
  removed_ = std::move(ids);
  std::sort(removed_.begin(), removed_.end());
  removed_.erase(std::unique(removed_.begin(), removed_.end()), removed_.end());
}

Census SoilTracker::census(const dem::DemSolver& s, long long soil_total,
                           long long potato_total) const
{
  const dem::ParticleStore& p = s.particles();
  // local[4]: with sinks, soil in the removal region waiting for the rebuild that deletes it.
  const bool sinks = !s.sunk().empty();
  long long local[5] = {0, 0, 0, 0, 0}, global[5];
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (p.clump[i] == 0 && p.material[i] == soil_)
    {
      if (sinks ? g_.removed(p.x[i])
                : std::binary_search(removed_.begin(), removed_.end(), p.gid[i]))
        local[4] += sinks ? 1 : 0;
      else
        ++local[g_.collected(p.x[i]) ? 1 : 0];
    }
  const dem::BodyStore& b = s.bodies();
  for (std::size_t k = 0; k < b.size(); ++k)
    ++local[g_.collected(b.X[k]) ? 3 : 2];
  MPI_Allreduce(local, global, 5, MPI_LONG_LONG, MPI_SUM, s.comm());
  Census c;
  c.soil_on_device = global[0];
  c.soil_collected = global[1];
  long long sunk = 0;
  for (const std::int64_t k : s.sunk())
    sunk += k;
  c.soil_removed = sinks ? sunk + global[4] : static_cast<long long>(removed_.size());
  c.soil_lost = soil_total - c.soil_removed - c.soil_collected - c.soil_on_device;
  c.potatoes_on_device = global[2];
  c.potatoes_collected = global[3];
  c.potatoes_lost = potato_total - c.potatoes_on_device - c.potatoes_collected;
  return c;
}
} // namespace tuberflow::apps
