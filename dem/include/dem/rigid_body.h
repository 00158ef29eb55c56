#pragma once
// Rigid bodies made of overlapping spheres (multi-sphere clumps, e.g. potato tubers): their mass
// properties from a converged integration over the union of the spheres, and a rotation
// integrator that is correct for asymmetric bodies.
#include "dem/vec3.h"

#include <vector>

namespace tuberflow::dem
{
/// Unit quaternion q = (w, x, y, z), rotating body coordinates to world coordinates.
struct Quaternion
{
  double w = 1, x = 0, y = 0, z = 0;

  Quaternion operator*(const Quaternion& b) const
  {
    return {w * b.w - x * b.x - y * b.y - z * b.z, w * b.x + x * b.w + y * b.z - z * b.y,
            w * b.y - x * b.z + y * b.w + z * b.x, w * b.z + x * b.y - y * b.x + z * b.w};
  }
  Quaternion conjugate() const { return {w, -x, -y, -z}; }
  /// body -> world: v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z). Inline: it runs
  /// twice per clump member and step.
  Vec3 rotate(const Vec3& v) const
  {
    const Vec3 u{x, y, z};
    const Vec3 t = 2.0 * cross(u, v);
    return v + w * t + cross(u, t);
  }
  Vec3 unrotate(const Vec3& v) const { return conjugate().rotate(v); } ///< world -> body
  Mat3 matrix() const;
  void normalize();
  /// Rotation by `angle` [rad] about the unit axis `a`.
  static Quaternion about(const Vec3& a, double angle);
};

/// Mass properties of a clump in its principal frame: centre of mass at the origin, inertia
/// tensor diagonal. `offsets` are the sphere centres in that frame.
struct ClumpShape
{
  std::vector<Vec3> offsets; ///< [m], principal body frame
  std::vector<double> radii; ///< [m]
  double volume = 0;         ///< of the union of the spheres [m^3]
  double mass = 0;           ///< [kg]
  Vec3 inertia;              ///< principal moments I_1 <= I_2 <= I_3 [kg m^2]
  Vec3 centre_of_mass;       ///< in the input coordinates [m]
  Quaternion orientation;    ///< input frame <- principal frame
  int resolution = 0;        ///< columns per axis of the converged integration
};

/// Integrates volume, first and second moments of the union of the spheres (uniform density):
/// for each of n x n columns along x the union of the spheres' chords is merged and integrated
/// exactly, the columns by the midpoint rule; n doubles until the volume and the principal
/// moments change by less than `tolerance` (relative). Then diagonalises the inertia tensor.
ClumpShape clump_mass_properties(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                                 double density, double tolerance = 1e-6);

/// Volume of the lens-shaped union of two spheres (r1, r2, centre distance d): the exact
/// reference for the integration (sum of the volumes minus the lens of the intersection).
double two_sphere_union_volume(double r1, double r2, double d);

/// Free rigid-body rotation step for a body with principal moments I (body frame): body angular
/// momentum L_b and orientation q advance by dt under a constant world torque applied as two half
/// kicks around the free rotation, which is split into exact rotations about the principal axes
/// (Dullweber, Leimkuhler & McLachlan 1997, symplectic splitting; NO_SQUISH of Miller et al.
/// 2002): R_1(dt/2) R_2(dt/2) R_3(dt) R_2(dt/2) R_1(dt/2). Conserves |L| exactly and the energy to
/// O(dt^2) without drift.
void rotate_free(Quaternion& q, Vec3& L_body, const Vec3& I, double dt);

/// Angular velocity in world coordinates from the body angular momentum.
inline Vec3 angular_velocity(const Quaternion& q, const Vec3& L_body, const Vec3& I)
{
  return q.rotate({L_body.x / I.x, L_body.y / I.y, L_body.z / I.z});
}
} // namespace tuberflow::dem
