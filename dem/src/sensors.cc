#include "dem/sensors.h"

#include "dem/gather.h"

#include <algorithm>
#include <stdexcept>

namespace tuberflow::dem
{
std::vector<double> event_rows(const std::vector<BodyEvent>& events)
{
  std::vector<double> rows;
  rows.reserve(3 * events.size());
  for (const auto& e : events)
    rows.insert(rows.end(), {static_cast<double>(e.body), e.time, e.value}); // ids < 2^53
  return rows;
}

std::vector<BodyEvent> events_from_rows(const std::vector<double>& rows)
{
  std::vector<BodyEvent> out;
  for (std::size_t k = 0; k + 2 < rows.size(); k += 3)
    out.push_back({static_cast<GlobalId>(rows[k]), rows[k + 1], rows[k + 2]});
  return out;
}

std::vector<BodyEvent> gather_events(const std::vector<BodyEvent>& local, MPI_Comm comm)
{
  const std::vector<double> all = allgather(event_rows(local), comm);
  std::vector<BodyEvent> out = events_from_rows(all);
  std::sort(out.begin(), out.end(), [](const BodyEvent& a, const BodyEvent& b) { return a.body < b.body; });
  return out;
}

void RetentionSensor::update(DemSolver& s)
{
  BodyStore& b = s.bodies();
  for (std::size_t k = 0; k < b.size(); ++k)
    if (!(b.flags[k] & body_flag::retained) && region_.contains(b.X[k]))
    {
      b.flags[k] |= body_flag::retained;
      events_.push_back({b.gid[k], s.time(), b.mass[k]});
    }
}

ImpactSpinSensor::ImpactSpinSensor(DemSolver& s, int wall, const Vec3& axis)
    : wall_(wall), axis_(normalized(axis))
{
  if (wall < 0 || wall >= static_cast<int>(s.walls().size()))
    throw std::invalid_argument("ImpactSpinSensor: no wall with index " + std::to_string(wall));
  s.walls()[wall].record_touches = true;
}

void ImpactSpinSensor::update(DemSolver& s)
{
  BodyStore& b = s.bodies();
  const ParticleStore& p = s.particles();
  touching_.assign(b.size(), 0);
  for (const std::uint32_t i : s.walls()[wall_].touched)
    if (p.clump[i] != 0)
      if (const std::int64_t k = b.find(p.clump[i]); k >= 0)
        touching_[static_cast<std::size_t>(k)] = 1;
  for (std::size_t k = 0; k < b.size(); ++k)
  {
    std::uint32_t& f = b.flags[k];
    if (f & body_flag::impact_recorded)
      continue;
    if (touching_[k])
      f |= body_flag::impact_started;
    else if (f & body_flag::impact_started)
    {
      f |= body_flag::impact_recorded;
      events_.push_back({b.gid[k], s.time(), dot(b.omega(k), axis_)});
    }
  }
}
} // namespace tuberflow::dem
