#pragma once
// Rigid clumps (multi-sphere bodies such as potato tubers) owned by a rank: structure of arrays.
// A clump's member spheres live in the ParticleStore (with `clump` = the clump's id and their
// offset in its principal frame); contacts act on the spheres and are summed onto the clump,
// which is integrated as a rigid body: velocity Verlet for the centre of mass, the symplectic
// free-rotation splitting (rigid_body.h) for the orientation. A clump and all its spheres are
// owned by the rank whose box holds the clump's centre of mass, and migrate together.
#include "dem/particles.h"
#include "dem/rigid_body.h"

#include <vector>

namespace tuberflow::dem
{
struct BodyStore
{
  std::vector<GlobalId> gid;     ///< clump id (the members' `clump`), sorted
  std::vector<double> mass;      ///< [kg]
  std::vector<Vec3> inertia;     ///< principal moments [kg m^2]
  std::vector<Vec3> X, V;        ///< centre of mass [m], its velocity [m/s]
  std::vector<Quaternion> q;     ///< principal frame -> world
  std::vector<Vec3> L;           ///< angular momentum in the principal frame [kg m^2/s]
  std::vector<Vec3> F, T;        ///< force [N] and torque about X [N m], world
  /// Sensor state bits (dem/sensors.h: e.g. "retained", "first plate impact seen"); they travel
  /// with the body when it migrates, so a sensor never counts a body twice.
  std::vector<std::uint32_t> flags;

  std::size_t size() const { return gid.size(); }
  Vec3 omega(std::size_t k) const
  {
    return q[k].rotate({L[k].x / inertia[k].x, L[k].y / inertia[k].y, L[k].z / inertia[k].z});
  }
  void push_back(GlobalId id, double m, const Vec3& I, const Vec3& x, const Vec3& v,
                 const Quaternion& o, const Vec3& L_body);
  void append(const BodyStore& o, std::size_t k);
  /// Index of clump `id` (sorted), or -1.
  std::int64_t find(GlobalId id) const;
  void sort_by_id();

  static constexpr int slots = 25;
  void pack(std::size_t k, std::vector<double>& buf) const;
  void unpack(const double* q);
};
} // namespace tuberflow::dem
