#pragma once
// Section `Paper2 agglomerate`: the trough, the soil and potato fill, the materials and the stages
// of the Paper 2 agglomerate generation (Sec. 2.2.2). Everything the paper leaves open is a key
// here (see inputs/paper2/agglomerate.prm, where each assumption is stated).
#include "case/section.h"

#include <cstdint>
#include <string>

namespace tuberflow::apps
{
/// Paper 2, Sec. 2.2.2: the counts of the paper's generated agglomerate, for comparison.
namespace paper2
{
constexpr long long soil_spheres = 12732, potatoes = 4, potato_soil_bonds = 2854,
                    soil_soil_bonds = 5771;
} // namespace paper2

struct Paper2AgglomerateSpec
{
  bool enabled = false;
  // --- trough and fill ---
  double trough_length = 0.7;   ///< [m] (Sec. 2.2.2: 700 mm)
  double trough_width = 0.15;   ///< [m] (Sec. 2.2.2: 150 mm)
  double trough_height = 0.3;   ///< height of the fill region (side walls) [m]
  long long soil_count = 12732; ///< soil spheres (Sec. 2.2.2: 12,732)
  double soil_radius = 0.005;   ///< physical radius [m] (Sec. 2.2.2: 5 mm)
  double placement_gap = 0.1;   ///< lattice gap between placed neighbours, relative to R [-]
  int potato_count = 4;         ///< (Sec. 2.2.2: 4)
  double potato_mass_min = 0.4, potato_mass_max = 0.6; ///< uniform in [min, max] [kg]
  double potato_height_fraction =
      0.5;                          ///< potato centres at this fraction of the soil fill height [-]
  double tuber_length = 0.0748;     ///< Paper 1 tuber length at the reference mass [m]
  double tuber_tip_radius = 0.0214; ///< Paper 1 tip radius at the reference mass [m]
  double tuber_reference_mass = 0.1199; ///< [kg] (Paper 1, Table 1)
  std::uint64_t seed = 1;
  std::string soil_material = "soil", potato_material = "potato", trough_material = "steel_65mn",
              plane_material = "steel_65mn";
  // --- stages ---
  double settle_time = 0.4;         ///< fill + settle under gravity [s]
  double load_force = 10639;        ///< F_target [N] (Sec. 2.2.2: 1 atm x plane area = 10,639 N)
  double servo_gain = 6e-5;         ///< g [m/(s N)]
  double servo_max_speed = 0.2;     ///< v_max [m/s]
  double force_filter_time = 0.002; ///< tau of the low-pass filter on the measured force [s]
  double plane_clearance = 0.002;   ///< the plane starts this far above the settled bed [m]
  double load_tolerance = 0.02;     ///< |F - F_target| / F_target counted as reached [-]
  double hold_time = 0.05;          ///< ... continuously for this long [s]
  double max_compression_time = 2;  ///< give up (warning, load_reached = false) after this [s]
  double release_speed = 0.5;       ///< the plane is withdrawn upwards at this speed [m/s]
  double relax_time = 0.1;          ///< the bed relaxes while the plane is withdrawn [s]
  enum class BondMoment
  {
    under_load,        ///< bond at the end of the hold, then release and relax (Sec. 2.2.2's order)
    after_release,     ///< release and relax first, bond the relaxed bed, then relax again
    before_compression ///< bond the settled bed, then compress, hold, release and relax it
  } bond_moment = BondMoment::under_load;
  double bonded_relax_time = 0.05; ///< after_release: relaxation after bonding [s]
  /// Which soil-soil pairs bond (inputs/paper2/agglomerate.md, "Bond formation rule").
  enum class SoilBondRule
  {
    contact_reach, ///< every pair within Bonds' formation distance (contact spheres overlap)
    compaction     ///< touching after the release, and pressed under the load with a Hertz
                   ///< force >= compaction force ratio x sigma_c pi R_B^2 (needs after_release)
  } soil_bond_rule = SoilBondRule::contact_reach;
  double compaction_force_ratio = 1; ///< F_c / (sigma_c pi R_B^2) of the compaction rule [-]
  /// Also write the bed at the stage ends (settled.h5, compressed.h5, released.h5: dem
  /// checkpoints) for offline analysis of the bond rule (inputs/paper2/bond_rules.py).
  bool stage_states = false;
  double time_series_interval = 0.002; ///< [s] between rows of timeseries.csv

  static void declare_parameters(prm::ParameterHandler& prm);
  /// Reads subsection `Paper2 agglomerate` (the caller has not entered it). Throws InputError.
  static Paper2AgglomerateSpec parse_parameters(Section& s);
  /// The name of a bond moment as in the `bond moment` key (and summary.json).
  static const char* name(BondMoment m);
};
} // namespace tuberflow::apps
