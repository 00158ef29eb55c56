#pragma once
// Section `Paper1 rig`: the setting of Paper 1's validation rig (Table 2), its tubers (Table 1) and
// every geometric assumption the paper leaves open (see inputs/paper1/rig.prm, where each is
// stated); rig_geometry.h builds the rig from it.
#include "case/section.h"

#include "dem/tuber.h"

#include <cstdint>
#include <string>

namespace tuberflow::apps
{
struct Paper1RigSpec
{
  bool enabled = false;
  // --- the setting (Table 2) ---
  double belt_speed = 1.0 / 3.0; ///< v_B [m/s] (20 m/min)
  double belt_slip = 0;          ///< s: the rods run at (1 - s) v_B [-] (0: no slip)
  double head_angle_deg = 20;    ///< alpha_B, inclination of the conveyor [deg]
  double base_height = 1.05;     ///< H_B: height of the discharge sprocket axis above the floor [m]
  std::string potato_set = "1";  ///< label of the potato set (Table 2), for tables and plots
  int tuber_count = 140;
  dem::TuberModel tuber;          ///< the set's mean mass and spread (density: material)
  double reference_mass = 0.1199; ///< mass at which tuber.length / tip_radius hold (Table 1) [kg]
  enum class Shape
  {
    clump, ///< the six-sphere tuber of Table 1
    sphere ///< one sphere of the same mass (the shape effect, for the validation workflow)
  } shape = Shape::clump;
  std::uint64_t seed = 1;
  std::string tuber_material = "potato", belt_material = "steel", plate_material = "steel",
              box_material = "steel";
  // --- geometry the paper leaves open (assumptions, see inputs/paper1/rig.prm) ---
  double rod_diameter = 0.011;   ///< [m]
  double rod_pitch = 0.02785;    ///< rod spacing [m] (paper: 27.85 mm); adjusted to close the chain
  double belt_width = 0.6;       ///< rod length = clear width between the side walls [m]
  double belt_length = 1.8;      ///< distance of the two sprocket axes along the incline [m]
  double sprocket_radius = 0.06; ///< pitch radius of both sprockets [m]
  double side_wall_height = 0.25;  ///< height of the belt's side walls above the rods [m]
  double start_delay = 0.2;        ///< the belt starts after the tubers have settled on it [s]
  double fill_start = 0.1;         ///< tubers are placed from this distance past the tail axis [m]
  double fill_length = 0.8;        ///< ... over this length of belt (as many layers as needed) [m]
  double placement_gap = 0.004;    ///< clearance between placed tubers [m]
  double plate_angle_deg = 45;     ///< impact plate inclination [deg] (paper: 45 deg)
  double plate_length = 0.6;       ///< along its slope [m]
  double plate_width = 0.8;        ///< along y [m]
  double plate_top_height = 0.55;  ///< height of the plate's upper edge above the floor [m]
  double plate_top_offset = -0.05; ///< x of the plate's upper edge (discharge axis at x = 0) [m]
  double box_length = 0.8, box_width = 0.9, box_height = 0.3; ///< retention box inside [m]
  double box_floor_height = 0.02; ///< box floor above the floor (the domain's bottom) [m]
  double box_overhang = 0.15;     ///< the box starts this far before the plate's lower edge [m]
  double check_interval = 0.05;   ///< [s] between checks whether every tuber is settled
  // --- compliant belt (issue 13; assumptions C1-C4 in inputs/paper1/compliant_belt.prm) ---
  bool compliant_belt = false;     ///< the upper strand's rods ride on a coupled FEM strap
  std::string strap_surface_file;  ///< STL of the strap's surface in its body frame (resolved)
  double strap_offset_bound = 0;   ///< largest rod displacement by the strap allowed [m]
  static constexpr const char* strap_wall = "belt_strap"; ///< the strap's mesh wall (Coupling)

  static void declare_parameters(prm::ParameterHandler& prm);
  /// Reads subsection `Paper1 rig` (the caller has not entered it). Throws InputError.
  static Paper1RigSpec parse_parameters(Section& s);
};
} // namespace tuberflow::apps
