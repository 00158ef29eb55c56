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
#include "machines/paper1_rig/rig_spec.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tuberflow::apps
{
/// Positions derived from the spec (all in the rig frame described above).
struct RigLayout
{
  dem::Vec3 tail_axis, head_axis; ///< sprocket axes (centres in the belt's middle plane y = 0)
  dem::Vec3 along, up;            ///< unit vectors along the upper strand and normal to it
  dem::Vec3 plate_centre, plate_normal, plate_down; ///< plate_down: unit vector down its slope
  double plate_low_x = 0, plate_low_z = 0;          ///< its lower edge
  dem::Box retention;  ///< the box's inside: a tuber whose centre enters is retained
  dem::Box domain;     ///< simulation box; tubers leaving it (floor, tail) are removed
  dem::Vec3 spin_axis; ///< plate axis: omega . spin_axis > 0 rolls down the plate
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

/// Compliant belt: the strap under the upper strand's rods, a mesh wall named
/// Paper1RigSpec::strap_wall read from strap_surface_file (body frame: x along the strand from
/// the tail sprocket's upper tangent point, y across, top face z = 0), placed under the rods
/// (top face at the rods' lowest line) and touching no particle itself (dem::Wall::collides).
/// Throws InputError when the surface does not span the strand or its top is not at z = 0.
dem::Wall strap_wall(const Paper1RigSpec& r, int material);

/// The tubers compactly placed on the belt (same on every rank): clumps and members, ids from
/// first_body / first_sphere. Masses from Eq. 1's spread with the set's mean (reproducible).
/// Throws InputError when the fill region cannot hold the set.
std::pair<dem::BodyStore, dem::ParticleStore> rig_tubers(const Paper1RigSpec& r, int material,
                                                         double density, dem::GlobalId first_body,
                                                         dem::GlobalId first_sphere);
} // namespace tuberflow::apps
