#pragma once
// The soil-crushing and separating device of Paper 2 (Sec. 2.1, 2.2.3-2.2.4; Figures 1b, 6, 8)
// as rigid geometry generated from a few parameters: a lift chain of 65Mn bars carrying the
// potato-soil agglomerate up the device, the overburden rotating plate above it (rubber blades
// with teeth of one of three rack types, each blade turning half a circle about the overburden
// inlet sprocket and then translating along the chain at the blade speed), two side walls and a
// collection device at the chain's end. Soil that falls through the gaps between the bars is
// removed; the potatoes and the soil still bonded to them ride to the end and fall into the
// collection device.
//
// Device frame: x along the lift chain's upper strand (flow direction), y across, z normal to the
// chain (away from it); the tail (inlet) sprocket axis is at x = 0, z = -R_s, so the bar centres
// of the upper strand lie on z = 0. The tilt theta of the device is applied by turning gravity
// (paper Sec. 2.2.4): g = 9.81 (-sin theta, 0, -cos theta) m/s^2. The "world" frame (vertical up,
// horizontal forward) is the device frame turned by theta about y; the collection device is
// built level in it, under the head (outlet) sprocket.
// Everything the paper leaves open is a key of subsection `Paper2 separator` (documented in
// separator_spec.h; inputs/paper2/separator.prm states each assumption).
#include "dem/domain.h"
#include "dem/solver.h"
#include "dem/walls.h"
#include "machines/paper2_separator/separator_spec.h"

#include <array>
#include <string>
#include <vector>

namespace tuberflow::apps
{
/// Positions derived from the spec (device frame unless named "world").
struct SeparatorLayout
{
  dem::Vec3 gravity;                 ///< 9.81 (-sin theta, 0, -cos theta) [m/s^2]
  dem::Vec3 world_up, world_forward; ///< world vertical / horizontal flow direction, device coords
  dem::Vec3 tail_axis, head_axis;    ///< lift chain sprocket axes (y = 0)
  double bar_top = 0;                ///< z of the upper strand's bar tops [m]
  dem::Vec3 overburden_axis_in, overburden_axis_out; ///< overburden sprocket axes
  double blade_reach = 0;                            ///< blade root radius + body + teeth [m]
  double blade_width = 0;                            ///< across the chain [m]
  double overburden_loop = 0; ///< path length of a blade root around the overburden [m]
  int n_blades = 0;
  double blade_period = 0; ///< overburden_loop / v_b [s]
  double removal_z = 0;    ///< soil below this (upstream of the collector) is removed [m]
  dem::Box collector;      ///< inside of the collection device, world coords about the head axis
  dem::Box domain;         ///< simulation box (device frame)
  dem::Vec3 agglomerate_shift; ///< added to the agglomerate file's positions [m]

  /// World coordinates of a device point relative to the head axis: (forward, y, up).
  dem::Vec3 to_world(const dem::Vec3& x) const;
  bool collected(const dem::Vec3& x) const { return collector.contains(to_world(x)); }
  double tail_x = 0; ///< behind this x (off the tail end of the chain) soil is removed [m]
  /// A soil centre below the chain upstream of the collector's back wall, or behind the chain's
  /// tail end (thrown back off the inlet by a blade coming down in front of its axis).
  bool removed(const dem::Vec3& x) const
  {
    return (x.z < removal_z && to_world(x).x < collector.lo.x) || x.x < tail_x;
  }
  /// The removal region as DEM sinks (SolverParameters::sinks; a sink is an intersection of
  /// half-spaces (x - point) . normal < 0): below the chain upstream of the collector's back wall
  /// (z < removal_z and to_world(x).x < collector.lo.x), and behind the tail end (x < tail_x).
  /// removed(x) holds exactly where one of them does.
  std::vector<std::vector<dem::SolverParameters::HalfSpace>> removal_sinks() const
  {
    const dem::Vec3 back = head_axis + collector.lo.x * world_forward;
    return {{{{0, 0, removal_z}, {0, 0, 1}}, {back, world_forward}}, {{{tail_x, 0, 0}, {1, 0, 0}}}};
  }
};
SeparatorLayout separator_layout(const Paper2SeparatorSpec& r);

/// Blade profile (Figure 8) in its own plane: 2D points (across y, radial r from the root) and
/// triangles; y in [-width/2, width/2], r in [0, blade_height + tooth_height].
struct BladeProfile
{
  std::vector<double> y, r;
  std::vector<std::array<int, 3>> triangles;
  int teeth = 0;
};
BladeProfile blade_profile(const Paper2SeparatorSpec& r, double width);

/// Every blade's mesh in its body frame (parked on the inlet sprocket's top, pointing +z): the
/// rack's profile, or Paper2SeparatorSpec::blade_surface_file (checked against the blade's reach
/// and the side walls; InputError naming the key).
dem::MeshGeometry blade_mesh(const Paper2SeparatorSpec& r, const SeparatorLayout& g);

/// Whether a sphere (centre x, radius r) touches one of the blades at time t (their meshes posed
/// by their motions; a box test per blade first).
class BladesAt
{
public:
  BladesAt(const Paper2SeparatorSpec& r, const SeparatorLayout& g, double t);
  bool touches(const dem::Vec3& x, double radius) const;

private:
  std::vector<dem::MeshGeometry> blades_;
  std::vector<dem::Vec3> lo_, hi_;
};

/// Kinematics of blade k of n: a cyclic loop around the overburden's two sprockets, starting on
/// the inlet sprocket's top: half a turn about the inlet axis at omega = v_b / R (down in front,
/// Sec. 2.2.4), translation along the lower strand at v_b in +x, half a turn about the outlet
/// axis, back along the upper strand. Blade k is k/n of a period ahead (start time < 0).
dem::Kinematics blade_motion(const Paper2SeparatorSpec& r, const SeparatorLayout& g, int k);

/// Walls: the lift chain (index 0), its two side walls, the blades (index blade_wall0 ...), then
/// the collection device's floor and four walls. Arguments: material indices.
struct SeparatorWalls
{
  std::vector<dem::Wall> walls;
  static constexpr int chain_wall = 0;
  static constexpr int blade_wall0 = 3; ///< after the chain and its two side walls
};
SeparatorWalls separator_walls(const Paper2SeparatorSpec& r, int chain_material, int blade_material,
                               int frame_material);
} // namespace tuberflow::apps
