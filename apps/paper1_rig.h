#pragma once
// The potato validation rig of Paper 1 (Figures 5 and 6) as rigid geometry generated from a few
// parameters: an inclined rod conveyor ("conveyor head") carrying the tubers up at the belt speed,
// a 45 deg impact plate below its discharge end and a retention box behind the plate. Tubers that
// the belt carries over the head drop onto the plate and into the box; tubers that roll back down
// the belt fall off its tail. Sensors: relative throughput T_rel (Eq. 2) and the angular velocity
// of every tuber about the plate's axis after its first plate impact.
//
// Frame: x horizontal in the flow direction, y across the belt (the rods' and the plate's axis),
// z up; the floor is z = 0 and the discharge sprocket axis is at x = 0, z = base height.
// Everything the paper leaves open is a parameter of subsection `Paper1 rig` (see
// inputs/paper1/rig.prm, where each assumption is stated).
#include "dem/bodies.h"
#include "dem/domain.h"
#include "dem/particles.h"
#include "dem/tuber.h"
#include "dem/walls.h"
#include "util/prm_reader.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tuberflow::apps
{
class Section;

struct Paper1RigSpec
{
  bool enabled = false;
  // --- the setting (Table 2) ---
  double belt_speed = 1.0 / 3.0; ///< v_B [m/s] (20 m/min)
  double head_angle_deg = 20;    ///< alpha_B, inclination of the conveyor [deg]
  double base_height = 1.05;     ///< H_B: height of the discharge sprocket axis above the floor [m]
  std::string potato_set = "1";  ///< label of the potato set (Table 2), for tables and plots
  int tuber_count = 140;
  dem::TuberModel tuber;         ///< the set's mean mass and spread (density: material)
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
  double side_wall_height = 0.25; ///< height of the belt's side walls above the rods [m]
  double start_delay = 0.2;      ///< the belt starts after the tubers have settled on it [s]
  double fill_start = 0.1;       ///< tubers are placed from this distance past the tail axis [m]
  double fill_length = 0.8;      ///< ... over this length of belt (as many layers as needed) [m]
  double placement_gap = 0.004;  ///< clearance between placed tubers [m]
  double plate_angle_deg = 45;   ///< impact plate inclination [deg] (paper: 45 deg)
  double plate_length = 0.6;     ///< along its slope [m]
  double plate_width = 0.8;      ///< along y [m]
  double plate_top_height = 0.55; ///< height of the plate's upper edge above the floor [m]
  double plate_top_offset = -0.05; ///< x of the plate's upper edge (discharge axis at x = 0) [m]
  double box_length = 0.8, box_width = 0.9, box_height = 0.3; ///< retention box inside [m]
  double box_floor_height = 0.02; ///< box floor above the floor (the domain's bottom) [m]
  double box_overhang = 0.15;    ///< the box starts this far before the plate's lower edge [m]
  double check_interval = 0.05;  ///< [s] between checks whether every tuber is settled
};

void declare_rig(prm::ParameterHandler& prm);
/// Reads subsection `Paper1 rig` (the caller has not entered it). Throws InputError.
Paper1RigSpec read_rig(Section& s);

/// Positions derived from the spec (all in the rig frame described above).
struct RigLayout
{
  dem::Vec3 tail_axis, head_axis; ///< sprocket axes (centres in the belt's middle plane y = 0)
  dem::Vec3 along, up;            ///< unit vectors along the upper strand and normal to it
  dem::Vec3 plate_centre, plate_normal, plate_down; ///< plate_down: unit vector down its slope
  double plate_low_x = 0, plate_low_z = 0; ///< its lower edge
  dem::Box retention;             ///< the box's inside: a tuber whose centre enters is retained
  dem::Box domain;                ///< simulation box; tubers leaving it (floor, tail) are removed
  dem::Vec3 spin_axis;            ///< plate axis: omega . spin_axis > 0 rolls down the plate
};
RigLayout rig_layout(const Paper1RigSpec& r);

/// Walls: the rod belt (index 0), its two side walls, the impact plate (index `plate_wall`), the
/// box floor and its far and side walls. Arguments: material indices.
struct RigWalls
{
  std::vector<dem::Wall> walls;
  static constexpr int plate_wall = 3; ///< after the belt and its two side walls
};
RigWalls rig_walls(const Paper1RigSpec& r, int belt_material, int plate_material, int box_material);

/// The tubers compactly placed on the belt (same on every rank): clumps and members, ids from
/// first_body / first_sphere. Masses from Eq. 1's spread with the set's mean (reproducible).
/// Throws InputError when the fill region cannot hold the set.
std::pair<dem::BodyStore, dem::ParticleStore> rig_tubers(const Paper1RigSpec& r, int material,
                                                         double density, dem::GlobalId first_body,
                                                         dem::GlobalId first_sphere);
} // namespace tuberflow::apps
