#pragma once
// An analytic stand-in for the Paper 1 validation rig (README.md, "Paper 1: the potato validation rig"):
// cheap, smooth, with switchable effects and deterministic model noise, so that the validation
// machinery can be tested and demonstrated before the DEM rig is plugged in. Not physics: the
// trends follow Paper 1 (throughput rises with belt speed, falls with head angle; omega after
// impact ~ 10-20 rad/s with a wide spread) and each effect has its own signature.
//
// Setting variables: belt_speed_m_per_min v, head_angle_deg a, base_height_mm H, tuber_count N,
// mean_tuber_mass_g m.  Observables: relative_throughput (scalar, %), omega_after_impact
// (samples, rad/s; only at a <= omega_max_head_angle, where Paper 1 could film enough tubers).
//
//   x_v = (v - 40)/20,  x_a = (a - 22.5)/2.5
//   z   = 0.4 + 0.9 x_v - 1.1 x_a + 6 c_r (a/22.5)^2 - 2 s_m^2 - 2.5 k_c (v/60)^2
//         - q (N - 140)/20 - 0.8 S (a/22.5)^2
//   T   = 100 / (1 + exp(-z))                                             [%]
//   v_i = sqrt(2 g H + (v/60)^2)                                          impact speed [m/s]
//   w0  = 14 (140/m)^(1/3) (1 + 0.08 x_v) v_i / 4.6                       [rad/s]
//   w   = w0 / (1 + 4 c_r) (1 - s_e (v_i - 3)) (1 - 0.6 d_c v/60) (1 + 0.25 q (m - 145)/25)
//         (1 + 0.3 S)
//   sd  = w sqrt(0.22^2 + (0.8 s_m)^2)
// Effects (catalogue; baseline 0 = off): rolling resistance c_r, velocity-dependent restitution
// s_e, tuber mass spread s_m, belt compliance (k_c, d_c: two parameters). Not in the catalogue:
// crowding q (the out-of-catalogue test) and the selection key `tuber shape` (clump | sphere,
// S = 0 | 1: round tubers roll back more and spin faster after impact; the switch test).
//
// Model noise (as from `simulated runs` R_s runs of N tubers each, common random numbers: the
// noise depends on the seed and the setting, not on the parameters, so finite differences stay
// smooth): T_sim = T + SE z_T, SE = 100 sqrt(p (1 - p) / (N R_s)); omega samples
// w + sd z_i, i < round(sample_fraction N R_s).
//
// Parameter file (every key optional, defaults shown):
//   subsection Analytic model
//     set seed = 1
//     set simulated runs = 40
//     set sample fraction = 0.25
//     set crowding = 0
//     set tuber shape = clump     # clump | sphere
//   end
//   subsection Interactions
//     subsection potato-steel
//       set rolling friction = 0
//       set restitution velocity slope = 0
//     end
//   end
//   subsection Materials
//     subsection potato
//       set mass spread = 0
//     end
//   end
//   subsection Walls
//     subsection belt
//       set compliance = 0
//       set damping ratio = 0
//     end
//   end
#include "validate/validation.h"

#include <map>
#include <string>

namespace tuberflow::validate::analytic
{
// .prm key paths of the model's parameters
inline const std::string seed_key = "Analytic model/seed";
inline const std::string runs_key = "Analytic model/simulated runs";
inline const std::string sample_fraction_key = "Analytic model/sample fraction";
inline const std::string crowding_key = "Analytic model/crowding";
/// A selection key: its value is the option number (0 clump, 1 sphere), validation.h.
inline const std::string shape_key = "Analytic model/tuber shape";
inline const std::vector<std::string> shape_options = {"clump", "sphere"};
inline const std::string rolling_key = "Interactions/potato-steel/rolling friction";
inline const std::string restitution_key = "Interactions/potato-steel/restitution velocity slope";
inline const std::string spread_key = "Materials/potato/mass spread";
inline const std::string compliance_key = "Walls/belt/compliance";
inline const std::string damping_key = "Walls/belt/damping ratio";

/// Head angles above this give no omega samples (too few tubers reach the plate, Paper 1).
constexpr double omega_max_head_angle = 22.5;

/// Every parameter by key path (values as doubles; the seed is rounded).
using Parameters = std::map<std::string, double>;
Parameters default_parameters();

/// Base parameters from a .prm (read_prm_values); unknown keys are InputErrors.
Parameters read_parameters(const std::string& prm_path);

/// Runs the model. Overrides must name keys of default_parameters() (else InputError).
std::vector<ModelOutput> evaluate(const Parameters& base, const std::vector<Setting>& settings,
                                  const Overrides& overrides);

/// The candidate effects of the model (rolling_resistance, velocity_dependent_restitution,
/// mass_spread, belt_compliance).
EffectCatalogue catalogue();

/// Model from a .prm; ignores the communicator (every rank computes everything, cheaply).
Model make_model(const std::string& prm_path);
ModelFactory factory();
} // namespace tuberflow::validate::analytic
