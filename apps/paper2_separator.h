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
// declare_separator; inputs/paper2/separator.prm states each assumption).
#include "dem/domain.h"
#include "dem/walls.h"
#include "util/prm_reader.h"

#include <array>
#include <string>
#include <vector>

namespace tuberflow::apps
{
class Section;

/// Tooth shapes of the blades' racks (Paper 2, Figure 8).
enum class RackType
{
  triangular = 1,  ///< (a) saw teeth, base = pitch
  rectangular = 2, ///< (b) rectangular teeth, width = tooth width fraction x pitch
  oblique = 3      ///< (c) rectangular teeth slanted by the oblique tooth angle
};

struct Paper2SeparatorSpec
{
  bool enabled = false;
  std::string agglomerate_file; ///< dem checkpoint (resolved against the .prm's directory)
  // --- the setting (Tables 4 and 6) ---
  double tilt_angle_deg = 45; ///< theta: inclination of the lift chain [deg]
  double blade_speed = 0.6;   ///< v_b: lower blade translational speed [m/s]
  double chain_speed = 0.302; ///< v_c: lift chain bar line speed [m/s]
  RackType rack_type = RackType::triangular;
  // --- materials ---
  std::string soil_material = "soil", potato_material = "potato", chain_material = "steel_65mn",
              blade_material = "rubber", frame_material = "steel_65mn";
  // --- lift chain (assumptions) ---
  double bar_diameter = 0.010;    ///< [m]
  double bar_pitch = 0.040;       ///< bar spacing [m]; rounded so that the chain closes
  double chain_length = 1.4;      ///< distance of the tail and head sprocket axes [m]
  double chain_width = 0.17;      ///< bar length = clear width between the side walls [m]
  double sprocket_radius = 0.05;  ///< pitch radius of both lift chain sprockets [m]
  double side_wall_height = 0.3;  ///< side walls reach this far above the bar centres [m]
  // --- overburden rotating plate (assumptions) ---
  double overburden_inlet = 0.25;        ///< x of the overburden inlet sprocket axis [m]
  double overburden_length = 1.0;        ///< distance of the overburden sprocket axes [m]
  double overburden_radius = 0.08;       ///< R: radius of the blade roots about the axes [m]
  double blade_clearance = 0.05;         ///< tooth tips above the bar tops, lower strand [m]
  double blade_height = 0.05;            ///< blade body, root to the tooth bases [m]
  double tooth_height = 0.02;            ///< [m]
  double tooth_pitch = 0.025;            ///< tooth spacing across the blade [m]
  double tooth_width_fraction = 0.6;     ///< rectangular/oblique tooth width / pitch [-]
  double oblique_tooth_angle_deg = 30;   ///< slant of the oblique teeth from the radial [deg]
  double blade_side_gap = 0.005;         ///< gap between a blade's ends and the side walls [m]
  double blade_spacing = 0.2;            ///< distance of successive blades along their path [m]
  // --- collection device (assumptions), level in the world frame, under the head axis ---
  double collector_depth = 0.35;  ///< its floor below the head sprocket axis (vertical) [m]
  double collector_back = 0.15;   ///< its back wall behind the head axis (horizontal) [m]
  double collector_front = 0.5;   ///< its front wall ahead of the head axis (horizontal) [m]
  double collector_width = 0.3;   ///< inside width (y) [m]
  double collector_height = 0.2;  ///< wall height [m]
  // --- placement and run control ---
  double agglomerate_start = 0.03; ///< the agglomerate's x = 0 goes to this x [m]
  double placement_gap = 0.001;    ///< its floor (z = 0) goes this far above the bar tops [m]
  bool feed_at_chain_speed = false; ///< the agglomerate arrives moving with the chain (v_c along x)
  double removal_depth = 0.011;    ///< a soil centre this far below the bars' bottom has fallen through [m]
  double check_interval = 0.002;   ///< time between sensor checks [s]
  double settle_time = 0.3;        ///< run on after the last potato is collected [s]
  double time_series_interval = 0.01; ///< [s] between rows of separator_timeseries.csv
};

void declare_separator(prm::ParameterHandler& prm);
/// Reads subsection `Paper2 separator` (the caller has not entered it). Throws InputError naming
/// the key. The agglomerate file is returned as written (resolve it against the .prm).
Paper2SeparatorSpec read_separator(Section& s);

/// Positions derived from the spec (device frame unless named "world").
struct SeparatorLayout
{
  dem::Vec3 gravity;               ///< 9.81 (-sin theta, 0, -cos theta) [m/s^2]
  dem::Vec3 world_up, world_forward; ///< world vertical / horizontal flow direction, device coords
  dem::Vec3 tail_axis, head_axis;  ///< lift chain sprocket axes (y = 0)
  double bar_top = 0;              ///< z of the upper strand's bar tops [m]
  dem::Vec3 overburden_axis_in, overburden_axis_out; ///< overburden sprocket axes
  double blade_reach = 0;          ///< blade root radius + body + teeth [m]
  double blade_width = 0;          ///< across the chain [m]
  double overburden_loop = 0;      ///< path length of a blade root around the overburden [m]
  int n_blades = 0;
  double blade_period = 0;         ///< overburden_loop / v_b [s]
  double removal_z = 0;            ///< soil below this (upstream of the collector) is removed [m]
  dem::Box collector;              ///< inside of the collection device, world coords about the head axis
  dem::Box domain;                 ///< simulation box (device frame)
  dem::Vec3 agglomerate_shift;     ///< added to the agglomerate file's positions [m]

  /// World coordinates of a device point relative to the head axis: (forward, y, up).
  dem::Vec3 to_world(const dem::Vec3& x) const;
  bool collected(const dem::Vec3& x) const { return collector.contains(to_world(x)); }
  double tail_x = 0;                ///< behind this x (off the tail end of the chain) soil is removed [m]
  /// A soil centre below the chain upstream of the collector's back wall, or behind the chain's
  /// tail end (thrown back off the inlet by a blade coming down in front of its axis).
  bool removed(const dem::Vec3& x) const
  {
    return (x.z < removal_z && to_world(x).x < collector.lo.x) || x.x < tail_x;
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
