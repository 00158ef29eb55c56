#pragma once
// The global simulation box, periodicity, and the spatial decomposition of the box into one
// axis-aligned sub-box per MPI rank (recursive coordinate bisection on particle counts or costs).
#include "dem/vec3.h"

#include <mpi.h>

#include <array>
#include <vector>

namespace tuberflow::dem
{
struct Box
{
  Vec3 lo, hi;
  bool contains(const Vec3& p) const
  {
    return p.x >= lo.x && p.x < hi.x && p.y >= lo.y && p.y < hi.y && p.z >= lo.z && p.z < hi.z;
  }
  /// Euclidean distance from p to the box (0 inside).
  double distance(const Vec3& p) const;
  Vec3 extent() const { return hi - lo; }
};

struct DomainParameters
{
  Vec3 lower;                        ///< lower corner of the simulation box [m]
  Vec3 upper;                        ///< upper corner [m]
  std::array<bool, 3> periodic{};    ///< periodic in x, y, z
};

/// Global box and periodic wrapping.
class Domain
{
public:
  explicit Domain(const DomainParameters& p);
  const Box& box() const { return box_; }
  bool periodic(int d) const { return periodic_[d]; }
  Vec3 length() const { return box_.extent(); }
  /// Wraps p into the box along periodic directions (x -= L while x >= hi, x += L while x < lo).
  Vec3 wrap(Vec3 p) const;
  /// True if p lies outside the box along a non-periodic direction (the particle has left).
  bool outside(const Vec3& p) const;

private:
  Box box_;
  std::array<bool, 3> periodic_;
};

/// One sub-box per rank; the union tiles the global box. Built by recursive coordinate bisection:
/// the longest side is cut so that the weight on each side is proportional to its rank count.
class Decomposition
{
public:
  /// Uniform split (by volume) — used before any particle exists.
  Decomposition(const Domain& domain, int n_ranks);

  /// Rebalances from the owned particles' positions and weights (collective on comm).
  void balance(const Domain& domain, const std::vector<Vec3>& positions,
               const std::vector<double>& weights, std::size_t n, MPI_Comm comm);

  const Box& box(int rank) const { return boxes_[rank]; }
  int n_ranks() const { return static_cast<int>(boxes_.size()); }
  /// Rank whose box contains p (p must be inside the global box).
  int owner(const Vec3& p) const;

private:
  std::vector<Box> boxes_;
};
} // namespace tuberflow::dem
