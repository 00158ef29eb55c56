#pragma once
// The potato-soil agglomerate of Paper 2 (Sec. 2.2.2, Figure 3): a soil trough filled with soil
// spheres and a few multi-sphere potatoes, compressed by a load plane of the trough's size under a
// servo-controlled load (one atmosphere on the plane), bonded (parallel bonds, Table 3), released
// and relaxed. `tuberflow agglomerate` runs it (agglomerate_machine.h, agglomerate_stages.h) and
// writes the resulting state as a checkpoint that the separator runs continue from.
//
// Trough frame (the separator relies on it): floor at z = 0, x in [0, length] along the trough,
// y in [-width/2, width/2], gravity -z. The trough is five static planes (floor and four side
// walls); the load plane is a sixth plane facing down, moved from outside every step by the servo
// of dem/servo.h (its position and its material velocity, Wall::driven_velocity).
//
// Everything the paper leaves open is a parameter of subsection `Paper2 agglomerate` (see
// inputs/paper2/agglomerate.prm, where each assumption is stated).
#include "dem/bodies.h"
#include "dem/domain.h"
#include "dem/particles.h"
#include "dem/walls.h"
#include "machines/paper2_agglomerate/agglomerate_spec.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tuberflow::apps
{
/// Simulation box for the trough: the trough plus a margin on every side [m].
dem::Box agglomerate_domain(const Paper2AgglomerateSpec& a);

/// The trough's walls in this order: floor (z = 0), x = 0, x = length, y = -width/2, y = +width/2
/// (static planes, normals into the trough).
std::vector<dem::Wall> trough_walls(const Paper2AgglomerateSpec& a, int material);
/// The load plane at height z, facing down: a half-space plane (it covers the trough's opening,
/// whose side walls are planes too), moved from outside by drive_load_plane().
dem::Wall load_plane(const Paper2AgglomerateSpec& a, int material, double z);
/// Puts the load plane at height z [m], moving down at v_down [m/s] (Wall::driven_velocity).
void drive_load_plane(dem::Wall& plane, double z, double v_down);

/// The filled trough before settling (same on every rank).
struct AgglomerateFill
{
  dem::ParticleStore soil;           ///< ids 1 .. soil_count
  dem::BodyStore potatoes;           ///< clump ids 1 .. potato_count
  dem::ParticleStore potato_spheres; ///< member spheres, ids after the soil's
  std::vector<double> potato_masses; ///< [kg]
  double fill_top = 0;               ///< highest sphere top [m]
};
/// Soil on a jittered simple cubic lattice (spacing 2 R (1 + gap/2)) filled from the floor up;
/// potatoes (Paper 1 six-sphere clump scaled to a mass drawn uniformly from [min, max], random
/// orientation) equally spaced along x on the trough's mid-line at potato_height_fraction of the
/// soil's fill height; lattice sites within placement gap of a potato sphere are left empty.
/// Throws InputError naming the key when the potatoes or the soil do not fit.
AgglomerateFill make_agglomerate_fill(const Paper2AgglomerateSpec& a, int soil_material,
                                      double soil_density, int potato_material,
                                      double potato_density);
} // namespace tuberflow::apps
