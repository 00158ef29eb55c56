#pragma once
// Sensors of rigid bodies (tubers) in a running simulation, the measurements of Paper 1's rig:
//  - RetentionSensor: a body counts as retained the first time its centre of mass is inside a
//    region (the retention box); Eq. 2's T_rel = m_retention / m_initial.
//  - ImpactSpinSensor: the angular velocity of a body about a fixed axis (the impact plate's axis
//    of rotation, parallel to the camera's optical axis) when its first contact with a wall
//    ends, i.e. right after its first impact on the impact plate.
// Their per-body state lives in BodyStore::flags, so it migrates with the body; each event is
// recorded once on the rank that owns the body at that moment and gathered (sorted by body id,
// hence identical on any number of ranks) on request.
#include "dem/domain.h"
#include "dem/solver.h"

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace tuberflow::dem
{
/// Bits of BodyStore::flags used by the sensors.
namespace body_flag
{
constexpr std::uint32_t retained = 1u << 0;        ///< centre of mass has entered the region
constexpr std::uint32_t impact_started = 1u << 1;  ///< first contact with the plate has begun
constexpr std::uint32_t impact_recorded = 1u << 2; ///< ... and ended: its spin is recorded
} // namespace body_flag

/// One recorded event: the body, when, and the measured value.
struct BodyEvent
{
  GlobalId body = 0;
  double time = 0;  ///< [s]
  double value = 0; ///< retention: body mass [kg]; spin: omega . axis [rad/s]
};

/// Gathers the events of all ranks, sorted by body id (collective; the result on every rank).
std::vector<BodyEvent> gather_events(const std::vector<BodyEvent>& local, MPI_Comm comm);

/// Events as rows of 3 doubles (body id, time, value), e.g. for a checkpoint table, and back.
std::vector<double> event_rows(const std::vector<BodyEvent>& events);
std::vector<BodyEvent> events_from_rows(const std::vector<double>& rows);

class RetentionSensor
{
public:
  explicit RetentionSensor(const Box& region) : region_(region) {}
  /// Checks the owned bodies; call after every step.
  void update(DemSolver& s);
  const std::vector<BodyEvent>& local_events() const { return events_; }
  /// A continuation: the events recorded before the checkpoint (on one rank; the flags of the
  /// bodies, in the checkpoint, keep them from being recorded again).
  void restore_events(std::vector<BodyEvent> events) { events_ = std::move(events); }
  const Box& region() const { return region_; }

private:
  Box region_;
  std::vector<BodyEvent> events_;
};

class ImpactSpinSensor
{
public:
  /// `wall`: index of the wall in the solver (its touch list is switched on here); `axis`: unit
  /// vector, omega . axis is recorded.
  ImpactSpinSensor(DemSolver& s, int wall, const Vec3& axis);
  void update(DemSolver& s);
  const std::vector<BodyEvent>& local_events() const { return events_; }
  /// A continuation (as RetentionSensor::restore_events).
  void restore_events(std::vector<BodyEvent> events) { events_ = std::move(events); }

private:
  int wall_;
  Vec3 axis_;
  std::vector<BodyEvent> events_;
  std::vector<char> touching_; ///< scratch, per owned body
};
} // namespace tuberflow::dem
