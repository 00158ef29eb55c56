#pragma once
// The potato-soil agglomerate of Paper 2 (Sec. 2.2.2, Figure 3): a soil trough filled with soil
// spheres and a few multi-sphere potatoes, compressed by a load plane of the trough's size under a
// servo-controlled load (one atmosphere on the plane), bonded (parallel bonds, Table 3), released
// and relaxed. `tuberflow agglomerate` runs it (apps/agglomerate_command.cc) and writes the
// resulting state as a checkpoint that the separator runs continue from.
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
#include "util/prm_reader.h"

#include <cstdint>
#include <string>
#include <vector>

namespace tuberflow::apps
{
class Section;

struct Paper2AgglomerateSpec
{
  bool enabled = false;
  // --- trough and fill ---
  double trough_length = 0.7;  ///< [m] (Sec. 2.2.2: 700 mm)
  double trough_width = 0.15;  ///< [m] (Sec. 2.2.2: 150 mm)
  double trough_height = 0.3;  ///< height of the fill region (side walls) [m]
  long long soil_count = 12732; ///< soil spheres (Sec. 2.2.2: 12,732)
  double soil_radius = 0.005;  ///< physical radius [m] (Sec. 2.2.2: 5 mm)
  double placement_gap = 0.1;  ///< lattice gap between placed neighbours, relative to R [-]
  int potato_count = 4;        ///< (Sec. 2.2.2: 4)
  double potato_mass_min = 0.4, potato_mass_max = 0.6; ///< uniform in [min, max] [kg]
  double potato_height_fraction = 0.5; ///< potato centres at this fraction of the soil fill height [-]
  double tuber_length = 0.0748;        ///< Paper 1 tuber length at the reference mass [m]
  double tuber_tip_radius = 0.0214;    ///< Paper 1 tip radius at the reference mass [m]
  double tuber_reference_mass = 0.1199; ///< [kg] (Paper 1, Table 1)
  std::uint64_t seed = 1;
  std::string soil_material = "soil", potato_material = "potato", trough_material = "steel_65mn",
              plane_material = "steel_65mn";
  // --- stages ---
  double settle_time = 0.4;       ///< fill + settle under gravity [s]
  double load_force = 10639;      ///< F_target [N] (Sec. 2.2.2: 1 atm x plane area = 10,639 N)
  double servo_gain = 6e-5;       ///< g [m/(s N)]
  double servo_max_speed = 0.2;   ///< v_max [m/s]
  double force_filter_time = 0.002; ///< tau of the low-pass filter on the measured force [s]
  double plane_clearance = 0.002; ///< the plane starts this far above the settled bed [m]
  double load_tolerance = 0.02;   ///< |F - F_target| / F_target counted as reached [-]
  double hold_time = 0.05;        ///< ... continuously for this long [s]
  double max_compression_time = 2; ///< give up (warning, load_reached = false) after this [s]
  double release_speed = 0.5;     ///< the plane is withdrawn upwards at this speed [m/s]
  double relax_time = 0.1;        ///< the bed relaxes while the plane is withdrawn [s]
  enum class BondMoment
  {
    under_load,   ///< bond at the end of the hold, then release and relax (Sec. 2.2.2's order)
    after_release ///< release and relax first, bond the relaxed bed, then relax again
  } bond_moment = BondMoment::under_load;
  double bonded_relax_time = 0.05; ///< after_release: relaxation after bonding [s]
  double time_series_interval = 0.002; ///< [s] between rows of timeseries.csv
};

void declare_agglomerate(prm::ParameterHandler& prm);
/// Reads subsection `Paper2 agglomerate` (the caller has not entered it). Throws InputError.
Paper2AgglomerateSpec read_agglomerate(Section& s);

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
  dem::ParticleStore soil;             ///< ids 1 .. soil_count
  dem::BodyStore potatoes;             ///< clump ids 1 .. potato_count
  dem::ParticleStore potato_spheres;   ///< member spheres, ids after the soil's
  std::vector<double> potato_masses;   ///< [kg]
  double fill_top = 0;                 ///< highest sphere top [m]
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
