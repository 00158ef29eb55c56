#include "machines/paper1_rig/rig_model.h"

#include "case/case_run.h"
#include "machines/paper1_rig/rig_machine.h"
#include "util/command.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

namespace tuberflow::apps
{
namespace
{
/// Setting variable -> .prm key and the factor from the column's unit to SI.
struct VariableKey
{
  const char* variable;
  const char* key;
  double to_si;
};
constexpr VariableKey variable_keys[] = {
    {"belt_speed_m_per_min", "Paper1 rig/belt speed", 1.0 / 60.0},
    {"head_angle_deg", "Paper1 rig/head angle", 1.0},
    {"base_height_mm", "Paper1 rig/base height", 1e-3},
    {"tuber_count", "Paper1 rig/tuber count", 1.0},
    {"mean_tuber_mass_g", "Paper1 rig/tuber mean mass", 1e-3},
};

/// Lower bound of the tuber_elongation candidate [m]: the shortest six-sphere tuber with the
/// Table 1 tip radius (21.4 mm) that can hold the reference mass (119.9 g; dem::mean_tuber). At
/// 68.0 mm no such tuber exists (the fit would stop with an input error), at 68.5 mm it does; the
/// bound keeps a margin. (The former bound, 62 mm, was not buildable.)
constexpr double shortest_tuber_length = 0.069;

/// Upper bound of the tuber_steel_friction candidate [-]: just above Table 1's 0.38-0.475. Above
/// it the rig does not respond (measured: +0.1 from 0.43 moved T_rel by -0.5 %, noise), while
/// lower friction lets the tubers slip back (0.33: about -5 %, 0.2: -15 to -20 % at 17.5-21 deg,
/// tests/validation/rig_case.sh). With this bound the probe step of 0.2 from 0.43 points down,
/// into the range where the friction acts (EffectProblem::jacobian steps down when up is out of
/// bounds); with the former bound of 1.0 it pointed up into the flat range and saw only noise.
constexpr double highest_friction = 0.5;

std::string assignment(const std::string& key, double v)
{
  std::ostringstream o;
  o.precision(17);
  o << key << "=" << v;
  return o.str();
}

// The catalogue: baselines are the base file's values; bounds span what is physical for
// potatoes on steel. Probe steps (= finite-difference steps) must be large against the rig's
// run-to-run noise: the DEM is chaotic, so any parameter change reshuffles which tubers roll
// back, and a difference of two runs carries about sqrt(2) times the seed-to-seed spread.
// Measured on the reduced rig of inputs/validation/base.prm (40 tubers, 60 m/min, 20 deg):
// T_rel over seeds 1-4 = 8.2, 6.3, 7.5, 5.2 % (sd 1.3 %, difference noise
// 1.9 %). Response of T_rel (seed 1) to a step of
//   rolling friction +0.04: +5.3 %, +0.06: +12.2 %, +0.08: +13.7 % (seed 2: +18.3 %)
//     -> probe 0.05 (about +10 %, 5x the difference noise; the response saturates above 0.06)
//   friction +0.1: -0.5 % (noise)                  -> probe 0.2 (0.1 was below the noise)
//   tuber mass std +0.015 kg: -1.8 % (noise)       -> probe 0.03 (0.015 was below the noise)
//   tuber length +6 mm: +5.9 % (3x the noise)      -> probe 6 mm kept
// See apps/validate/README.md section 7.
validate::EffectCatalogue rig_catalogue(const CaseSetup& c, const Paper1RigSpec& rig)
{
  const int n = static_cast<int>(c.materials.size());
  const int tuber = c.material_index(rig.tuber_material),
            plate = c.material_index(rig.plate_material);
  const auto& ts = c.interactions[tuber * n + plate];
  const std::string pair = "Interactions/" + c.materials[std::min(tuber, plate)].name + "-" +
                           c.materials[std::max(tuber, plate)].name + "/";
  validate::EffectCatalogue cat;
  cat.push_back({"rolling_resistance",
                 "coefficient of rolling resistance tuber-steel (Table 1: 0.055)",
                 {{pair + "rolling friction", ts.rolling_friction, 0.0, 0.3, 0.05}}});
  cat.push_back({"tuber_steel_friction",
                 "static friction tuber-steel (Table 1: 0.38-0.475)",
                 {{pair + "friction", ts.friction, 0.1, highest_friction, 0.2}}});
  cat.push_back({"mass_spread",
                 "spread of the tuber masses sigma_m, Eq. 1 (Table 1: 30 g)",
                 {{"Paper1 rig/tuber mass std", rig.tuber.mass_std, 0.0, 0.06, 0.03}}});
  cat.push_back(
      {"tuber_elongation",
       "tuber shape: length of the reference tuber (Table 1: 74.8 mm; shorter is rounder)",
       {{"Paper1 rig/tuber length", rig.tuber.length, shortest_tuber_length, 0.09, 0.006}}});
  const dem::Material& pm = c.materials[tuber];
  if (pm.impact.type == dem::ImpactLaw::Type::power)
    cat.push_back({"velocity_dependent_restitution",
                   "restitution falling with the impact (power law exponent of e in h_eff)",
                   {{"Materials/" + pm.name + "/impact restitution exponent",
                     pm.impact.restitution_exponent, -0.2, 0.2, 0.03}}});
  return cat;
}

/// The overrides of one setting (its variables as Paper1 rig keys) and of the model parameters.
std::vector<std::string> setting_overrides(const validate::Setting& s,
                                           const validate::Overrides& overrides)
{
  std::vector<std::string> o = {"Output/final checkpoint=false", "Output/snapshot interval=0"};
  for (const auto& [name, value] : s.variables)
  {
    if (name == "repetitions") // tests per potato set: the measurement's noise, not the model's
      continue;
    bool known = false;
    for (const auto& vk : variable_keys)
      if (name == vk.variable)
      {
        o.push_back(assignment(vk.key, value * vk.to_si));
        known = true;
      }
    if (!known)
      throw InputError(
          "the rig model has no setting variable '" + name +
          "' (known: belt_speed_m_per_min, head_angle_deg, base_height_mm, tuber_count, "
          "mean_tuber_mass_g)");
  }
  for (const auto& [key, value] : overrides)
    o.push_back(assignment(key, value));
  return o;
}

validate::ModelOutput model_output(const RunResult& run)
{
  const RigResult& r = rig_of(run, run.case_name).result();
  // Binomial standard error of the simulated throughput, from the retained count k of N
  // tubers with p = (k + 1/2) / (N + 1) so that 0 % and 100 % keep a non-zero error.
  const double N = r.spec.tuber_count;
  const double p = (double(r.retained_tubers) + 0.5) / (N + 1.0);
  validate::ModelOutput mo;
  mo.scalars["relative_throughput"] = {r.relative_throughput, 100.0 * std::sqrt(p * (1 - p) / N)};
  mo.samples["omega_after_impact"] = r.omega_values;
  return mo;
}
} // namespace

validate::Model rig_model(const std::string& base_prm, MPI_Comm comm)
{
  const CaseSetup c = read_case(base_prm, {});
  const auto* rig = dynamic_cast<const Paper1Rig*>(c.machine.get());
  if (!rig)
    throw InputError(base_prm +
                     ": the validation model is the Paper 1 rig; set Paper1 rig/enable = true");
  validate::Model m;
  m.catalogue = rig_catalogue(c, rig->spec());
  // Scratch directory for the runs, the same on every rank of comm.
  long long pid = static_cast<long long>(getpid());
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, comm);
  const std::string scratch =
      (std::filesystem::temp_directory_path() / ("tuberflow_validate_" + std::to_string(pid)))
          .string();
  auto counter = std::make_shared<long long>(0);
  m.evaluate = [base_prm, comm, scratch, counter](const std::vector<validate::Setting>& settings,
                                                  const validate::Overrides& overrides)
  {
    std::vector<validate::ModelOutput> out;
    for (const auto& s : settings)
    {
      RunOptions o;
      o.case_file = base_prm;
      o.quiet = true;
      o.keep_output = false;
      o.output_dir = scratch + "/run_" + std::to_string((*counter)++);
      o.overrides = setting_overrides(s, overrides);
      const RunResult r = run_case(o, comm);
      if (r.interrupted) // a partial run is no model output: the evaluation ends here
        throw RunInterrupted("a model run was stopped by a signal; no result of it is used");
      out.push_back(model_output(r));
    }
    return out;
  };
  return m;
}
} // namespace tuberflow::apps
