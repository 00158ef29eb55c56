#pragma once
// Particle storage: structure of arrays, one array per quantity.
//
// Layout on each rank: owned particles [0, n_owned) sorted by global id, then ghosts
// [n_owned, size()) sorted by (global id, periodic image). Ghosts are exact copies of another
// rank's (or this rank's, for periodic images) owned particles; `shift` is the periodic image
// offset that must be *added* to x to get the ghost's position (zero for owned particles). Keeping
// x unshifted and the shift separate lets every rank compute a pair's separation with the same
// floating-point operations, (x_b - x_a) + (shift_b - shift_a), which is what makes runs at
// different rank counts bitwise identical.
#include "dem/vec3.h"

#include <cstdint>
#include <vector>

namespace tuberflow::dem
{
using GlobalId = std::int64_t;

struct ParticleStore
{
  std::size_t n_owned = 0;

  std::vector<GlobalId> gid;
  std::vector<int> material;
  std::vector<double> radius;      ///< [m]
  std::vector<double> mass;        ///< [kg]
  std::vector<double> inv_mass;    ///< [1/kg]
  std::vector<double> inv_inertia; ///< 1 / (2/5 m R^2) [1/(kg m^2)]
  std::vector<Vec3> x;             ///< position [m] (unshifted, see above)
  std::vector<Vec3> v;             ///< velocity [m/s]
  std::vector<Vec3> w;             ///< angular velocity [rad/s]
  std::vector<Vec3> f;             ///< force [N]
  std::vector<Vec3> t;             ///< torque [N m]
  std::vector<Vec3> shift;         ///< periodic image offset [m] (ghosts)
  std::vector<int> image;          ///< periodic image code (ghosts; 13 = no shift)
  std::vector<GlobalId> clump;     ///< id of the rigid clump the sphere belongs to, 0: free sphere
  std::vector<Vec3> body_offset;   ///< clump members: centre in the clump's principal frame [m]

  std::size_t size() const { return gid.size(); }
  std::size_t n_ghost() const { return size() - n_owned; }
  bool is_owned(std::size_t i) const { return i < n_owned; }
  bool is_member(std::size_t i) const { return clump[i] != 0; }

  void resize(std::size_t n);
  void reserve(std::size_t n);
  /// Copies particle j of `other` to the end (all per-particle arrays).
  void push_back_from(const ParticleStore& other, std::size_t j);
  /// Copies particle `from` over particle `to` (all per-particle arrays; compaction in place).
  void copy_within(std::size_t to, std::size_t from);
  /// Appends a new particle at rest (sphere: I = 2/5 m R^2).
  void push_back_sphere(GlobalId id, int mat, double r, double m, const Vec3& pos, const Vec3& vel,
                        const Vec3& omega);
  /// Reorders [begin, end) by the permutation `order` (new position k takes old order[k]).
  void permute(std::size_t begin, const std::vector<std::size_t>& order);
  void truncate(std::size_t n) { resize(n); }

  /// The position the contact laws see: x + shift.
  Vec3 position(std::size_t i) const { return x[i] + shift[i]; }
};

} // namespace tuberflow::dem
