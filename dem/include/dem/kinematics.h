#pragma once
// Prescribed rigid motion of machine parts. A pose maps body coordinates to world coordinates,
// x_w = R x_b + c, and carries the rigid velocity field v(x_w) = v_c + omega x (x_w - c). Poses are
// evaluated from the time alone (never integrated), so a restart reproduces them bitwise.
#include "dem/vec3.h"

#include <vector>

namespace tuberflow::dem
{
struct Pose
{
  Mat3 R;
  Vec3 c;
  Vec3 v_c;   ///< velocity of the body point at c [m/s]
  Vec3 omega; ///< angular velocity [rad/s]

  Vec3 to_world(const Vec3& xb) const { return R * xb + c; }
  Vec3 to_body(const Vec3& xw) const { return R.transposed() * (xw - c); }
  Vec3 velocity(const Vec3& xw) const { return v_c + cross(omega, xw - c); }
};

/// One piece of a piecewise motion. Axis point and direction of a rotation are given in body
/// coordinates (the world coordinates at t = 0), so they move with the part.
struct MotionSegment
{
  enum class Type
  {
    rest,
    translate,
    rotate
  } type = Type::rest;
  double duration = 0;    ///< [s]; the last segment of a motion may be infinite
  Vec3 velocity;          ///< translate: [m/s]
  Vec3 axis_point;        ///< rotate: a point on the axis [m]
  Vec3 axis{0, 0, 1};     ///< rotate: unit axis direction
  double angular_speed = 0; ///< rotate: [rad/s], right-handed about `axis`
};

/// A closed "stadium" path of a chain around two sprockets: centres c1, c2 (m), sprocket radius
/// (m), in the plane with normal `plane_normal`. The body's origin rides on the path at arc length
/// s = phase + speed (t - start); positive speed runs along the upper strand from c1 to c2, where
/// "upper" is +plane_normal x (c2 - c1).
struct ChainPath
{
  Vec3 c1, c2;
  Vec3 plane_normal{0, 1, 0};
  double radius = 0;
  double speed = 0; ///< [m/s]
  double phase = 0; ///< [m]

  /// The path's derived constants: strand length L = |c2 - c1|, unit strand direction u (c1 ->
  /// c2), in-plane "up" m = normalised(plane_normal x u), arc length pi R of a sprocket and the
  /// total length 2 L + 2 pi R. A caller querying the path many times (a rod belt: every sphere,
  /// every rod) computes it once and passes it on; the results are the same bits.
  struct Frame
  {
    double L, arc, total;
    Vec3 u, m;
  };
  Frame frame() const;

  double length() const;
  /// Point and unit tangent at arc length s (any real s; the path is periodic).
  void at(double s, Vec3& point, Vec3& tangent) const { at(frame(), s, point, tangent); }
  void at(const Frame& f, double s, Vec3& point, Vec3& tangent) const;
  /// Angular velocity of a part carried rigidly around a sprocket at arc length s (zero on the
  /// strands): -(speed / radius) plane_normal on both arcs.
  Vec3 angular_velocity(double s) const { return angular_velocity(frame(), s); }
  Vec3 angular_velocity(const Frame& f, double s) const;
  /// Arc length of the path point nearest to x and the signed distance of x from the path in its
  /// plane (> 0 outside the stadium, < 0 inside); the component along plane_normal is ignored.
  void project(const Vec3& x, double& s, double& distance) const { project(frame(), x, s, distance); }
  void project(const Frame& f, const Vec3& x, double& s, double& distance) const;
};

struct Kinematics
{
  enum class Type
  {
    fixed,    ///< static
    sequence, ///< piecewise: translation, rotation, or rotate-then-translate, ...
    chain     ///< carried along a closed chain path (conveyor rods, lift-chain bars)
  } type = Type::fixed;
  double start_time = 0;                ///< motion begins at this time [s]
  std::vector<MotionSegment> segments;  ///< sequence: applied one after another
  bool cyclic = false;                  ///< sequence: repeat the segments forever
  ChainPath chain;                      ///< chain
  Vec3 surface_velocity;                ///< conveyor belt: tangential surface speed added to v [m/s]
  /// Optional fixed placement applied before the motion: x = P(t) (R_0 X + c_0) for a body point X,
  /// P(t) the motion above (a part whose body frame is not the world's, e.g. a coupled belt strap
  /// generated along x and laid along an inclined conveyor). Unset: x = P(t) X.
  bool placed = false;
  Mat3 placement_R;                     ///< R_0 [-]
  Vec3 placement_c;                     ///< c_0 [m]

  Pose at(double t) const;
  /// The motion alone, without the placement.
  Pose motion_at(double t) const;
  /// Velocity of the wall material at world point x at time t (rigid field + surface velocity).
  Vec3 velocity(const Pose& p, const Vec3& xw) const { return p.velocity(xw) + surface_velocity; }
};
} // namespace tuberflow::dem
