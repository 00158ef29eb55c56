#pragma once
// Section `Paper2 separator`: the setting of Paper 2's separator runs (Tables 4 and 6: tilt, blade
// and chain speed, rack type), the materials, and every dimension the paper leaves open (see
// inputs/paper2/separator.prm, where each assumption is stated); separator_geometry.h builds the
// device from it.
#include "case/section.h"

#include <string>

namespace tuberflow::apps
{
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
  double bar_diameter = 0.010;   ///< [m]
  double bar_pitch = 0.040;      ///< bar spacing [m]; rounded so that the chain closes
  double chain_length = 1.4;     ///< distance of the tail and head sprocket axes [m]
  double chain_width = 0.17;     ///< bar length = clear width between the side walls [m]
  double sprocket_radius = 0.05; ///< pitch radius of both lift chain sprockets [m]
  double side_wall_height = 0.3; ///< side walls reach this far above the bar centres [m]
  // --- overburden rotating plate (assumptions) ---
  double overburden_inlet = 0.25;      ///< x of the overburden inlet sprocket axis [m]
  double overburden_length = 1.0;      ///< distance of the overburden sprocket axes [m]
  double overburden_radius = 0.08;     ///< R: radius of the blade roots about the axes [m]
  double blade_clearance = 0.05;       ///< tooth tips above the bar tops, lower strand [m]
  double blade_height = 0.05;          ///< blade body, root to the tooth bases [m]
  double tooth_height = 0.02;          ///< [m]
  double tooth_pitch = 0.025;          ///< tooth spacing across the blade [m]
  double tooth_width_fraction = 0.6;   ///< rectangular/oblique tooth width / pitch [-]
  double oblique_tooth_angle_deg = 30; ///< slant of the oblique teeth from the radial [deg]
  double blade_side_gap = 0.005;       ///< gap between a blade's ends and the side walls [m]
  double blade_spacing = 0.2;          ///< distance of successive blades along their path [m]
  double blade_phase = 0; ///< every blade this far further along its loop at t = 0 [m]
  /// Soil spheres touching a blade at t = 0 leave the run before the first step (the lower blades
  /// start inside the agglomerate).
  bool clear_blades_at_start = false;
  /// "" (the rack's toothed profile, a zero-thickness sheet) or an STL of every blade's surface in
  /// the blade's body frame (parked on the inlet sprocket's top, pointing +z; written by
  /// `tuberflow fem-surface` for a blade coupled to an FEM part, coupling_case/). Resolved
  /// against the .prm's directory in configure().
  std::string blade_surface_file;
  // --- collection device (assumptions), level in the world frame, under the head axis ---
  double collector_depth = 0.35; ///< its floor below the head sprocket axis (vertical) [m]
  double collector_back = 0.15;  ///< its back wall behind the head axis (horizontal) [m]
  double collector_front = 0.5;  ///< its front wall ahead of the head axis (horizontal) [m]
  double collector_width = 0.3;  ///< inside width (y) [m]
  double collector_height = 0.2; ///< wall height [m]
  // --- placement and run control ---
  double agglomerate_start = 0.03;  ///< the agglomerate's x = 0 goes to this x [m]
  double placement_gap = 0.001;     ///< its floor (z = 0) goes this far above the bar tops [m]
  bool feed_at_chain_speed = false; ///< the agglomerate arrives moving with the chain (v_c along x)
  double removal_depth =
      0.011; ///< a soil centre this far below the bars' bottom has fallen through [m]
  bool delete_removed_soil = false; ///< removed soil leaves the run at once (a DEM sink)
  double check_interval = 0.002;      ///< time between sensor checks [s]
  double settle_time = 0.3;           ///< run on after the last potato is collected [s]
  double time_series_interval = 0.01; ///< [s] between rows of separator_timeseries.csv

  static void declare_parameters(prm::ParameterHandler& prm);
  /// Reads subsection `Paper2 separator` (the caller has not entered it). Throws InputError
  /// naming the key. The agglomerate file is returned as written (resolve it against the .prm).
  static Paper2SeparatorSpec parse_parameters(Section& s);
};

/// "triangular", "rectangular", "oblique".
const char* rack_name(RackType t);
} // namespace tuberflow::apps
