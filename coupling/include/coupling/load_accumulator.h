#pragma once
// DEM contact forces on the coupled wall -> consistent FEM nodal loads, accumulated in fixed
// point over a coupling window (coupling/fixed_point.h).
//
// A contact c on sub-triangle t with barycentric coordinates b and force F_c (on the wall) sits at
// (xi, eta)_c = sum_k b_k (xi, eta)_k of face f(t) (coupling/surface_wall.h); its load on node a
// of that face is f_a = N_a(xi_c, eta_c) F_c (coupling/face_shape.h), on all (p+1)^2 nodes.
//
// Over a window of n DEM steps the particles receive, in velocity Verlet, the impulse
// sum_k w_k dt F(t_k) with w = 1/2 at the window's first and last force evaluation and 1 between
// (the two half kicks around each evaluation; dem/step_observer.h). The accumulator sums the
// integer weights 2 w in {1, 2}, so the window's impulse on node a is J_a = A_a 2^-80 dt / 2 and
// its window-averaged load J_a / (n dt) = A_a 2^-80 / (2 n), with A_a the exact integer sum.
#include "coupling/face_shape.h"
#include "coupling/fem_part.h"
#include "coupling/fixed_point.h"
#include "coupling/surface_wall.h"

#include "dem/walls.h"

#include <array>
#include <vector>

namespace tuberflow::coupling
{
class LoadAccumulator
{
public:
  LoadAccumulator(const FemSurface& surface, const SurfaceTriangles& triangles);

  void clear();
  /// Adds weight x (the mapped force) of every contact (weight: 1 at a window's ends, 2 between).
  /// Each contact is mapped once, by the rank owning the particle (dem's wall loop runs over
  /// owned particles only). No allocation.
  void add(const std::vector<dem::MeshHit>& hits, int weight);

  /// Per node and component (3 per node): sum of weight N_fix F_fix [2^-80 N].
  std::vector<fixed128>& nodal() { return nodal_; }
  const std::vector<fixed128>& nodal() const { return nodal_; }
  /// Sum over contacts of weight F_fix [2^-40 N]: the force on the wall (sum_a nodal = 2^40 total).
  std::array<fixed128, 3>& total() { return total_; }
  const std::array<fixed128, 3>& total() const { return total_; }
  /// Number of contact evaluations added (with weight) since clear().
  long long contacts() const { return contacts_; }
  long long& contacts() { return contacts_; }

  /// Maps one point force in double (tests, diagnostics): f[3 a + d] += N_a(xi, eta) F_d for the
  /// nodes a of a face, in face-local order.
  void map_point(double xi, double eta, const dem::Vec3& F, double* f) const;
  /// (xi, eta) of barycentric point `bary` on triangle t.
  void face_coordinates(std::int32_t t, const dem::Vec3& bary, double& xi, double& eta) const
  {
    const auto& c = face_coords_[t];
    xi = bary[0] * c[0] + bary[1] * c[2] + bary[2] * c[4];
    eta = bary[0] * c[1] + bary[1] * c[3] + bary[2] * c[5];
  }

private:
  template <int Weight>
  void add_weighted(const std::vector<dem::MeshHit>& hits);

  FaceShape shape_;
  int nodes_per_face_;
  const std::int32_t* face_nodes_;           ///< FemSurface::faces (outlives this)
  const std::int32_t* tri_face_;             ///< SurfaceTriangles::face
  const std::array<double, 6>* face_coords_; ///< SurfaceTriangles::face_coords
  std::vector<fixed128> nodal_;
  std::array<fixed128, 3> total_{};
  long long contacts_ = 0;
};
} // namespace tuberflow::coupling
