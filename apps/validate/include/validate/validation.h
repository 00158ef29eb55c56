#pragma once
// The data types of the validation workflow (apps/validate/README.md): settings, model outputs, the
// model callback, the catalogue of candidate effects, measurement sets and the model factory
// through which a concrete model (the Paper 1 rig, the analytic stand-in) is plugged in.
//
// The workflow never looks inside the model: it calls
//
//   std::vector<ModelOutput> model(const std::vector<Setting>& settings, const Overrides&
//   overrides)
//
// once per parameter vector it wants to try, with every setting of the data set, and reads scalar
// observables (value +- the model's own standard error) and lists of samples back. Overrides are
// .prm key paths ("Interactions/potato-steel/rolling friction") with a value, the same syntax as
// `tuberflow run --set`. A selection key ("Paper1 rig/tuber shape", options clump|sphere) is
// carried as the number of its option in the model's list (Model::choices: 0 = clump,
// 1 = sphere); the model turns it back into the option's text. See apps/validate/README.md.
#include <mpi.h>

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace tuberflow::validate
{
/// One experimental setting: the values of the setting variables (belt speed, head angle, base
/// height, tuber count, mean tuber mass, ...), by column name of the measurement file.
struct Setting
{
  std::map<std::string, double> variables;

  /// The value of a variable; throws tuberflow::InputError naming it when the setting lacks it.
  double get(const std::string& name) const;
  bool has(const std::string& name) const { return variables.count(name) > 0; }
  /// "belt_speed_m_per_min=20, head_angle_deg=20, ..." (variables in name order).
  std::string label() const;
};

/// A .prm key path ("Section/Subsection/key") and the value to set it to (for a selection key,
/// the option's number in Model::choices(key)).
using Override = std::pair<std::string, double>;
using Overrides = std::vector<Override>;

/// A scalar observable from the model with the model's own sampling uncertainty (standard error;
/// 0 for a deterministic model), e.g. the relative throughput from a run with 140 tubers.
struct ScalarOutput
{
  double value = 0;
  double standard_error = 0;
};

/// What the model gives at one setting: scalar observables and lists of samples (e.g. the
/// angular velocity after impact of every simulated tuber that hit the plate).
struct ModelOutput
{
  std::map<std::string, ScalarOutput> scalars;
  std::map<std::string, std::vector<double>> samples;
  /// With several realisations per setting (with_realisations): the R runs this output pools,
  /// in realisation order (each without realisations of its own); empty otherwise. They give the
  /// scatter of a difference between two pooled runs of the same realisations (compare.h:
  /// Residual::simulated_realisations).
  std::vector<ModelOutput> realisations;
};

/// Runs the model at every setting with the given overrides; returns one output per setting, in
/// order. Must be deterministic for given arguments (fix the model's random seeds): finite-
/// difference Jacobians subtract runs. Collective over the communicator the model was built on.
using ModelCallback = std::function<std::vector<ModelOutput>(const std::vector<Setting>&,
                                                             const Overrides& overrides)>;

/// One parameter of a candidate effect.
struct EffectParameter
{
  std::string key;     ///< .prm key path, e.g. "Interactions/potato-steel/rolling friction"
  double baseline = 0; ///< the value with the effect switched off (the baseline model)
  double lower = 0;    ///< bounds of the physically admissible range
  double upper = 0;
  double probe_step = 0; ///< finite-difference step: large against the model's noise, small
                         ///< against the range over which the response bends; its sign is
                         ///< the one-sided probe's direction (negative: toward the lower
                         ///< bound; effect_problem.h: probe_points)
  /// A selection key: its options in the model's order (Model::choices); the parameter's values
  /// are option numbers, lower = 0, upper = options - 1, probe_step = 1. Empty: a numeric key.
  /// A selection has no derivative: diagnose runs each of `alternatives` instead of a signature
  /// and a linear fit, and fits (Jacobians, calibration) hold it where it is.
  std::vector<std::string> options = {};
  /// The option numbers a selection candidate tries instead of its baseline (the catalogue's
  /// `choices`), in declared order.
  std::vector<double> alternatives = {};
  /// The switch effect a selection parameter belongs to (its keys switch together and count as
  /// one choice, also inside a joint calibration of several effects).
  std::string switch_name = {};

  bool is_selection() const { return !options.empty(); }
  /// The value as the .prm reads it: the option's name for a selection, else the number.
  std::string value_text(double value) const;
};

/// A switchable model feature that might be missing from the baseline model.
struct Effect
{
  std::string name;        ///< short identifier ("rolling_resistance")
  std::string description; ///< one line for the report
  std::vector<EffectParameter> parameters;
  std::string origin; ///< where it was declared ("FILE: Candidate effects/NAME", "--candidate
                      ///< ..."); empty: built into the model
  /// Of the parameters, the trailing ones that are nuisances fitted along with every candidate
  /// (--nuisance): the baseline they are compared with was fitted with them too, so the
  /// information criteria do not count them.
  std::size_t nuisance_parameters = 0;

  /// A switch: the effect's own parameters are selection keys (check_catalogue allows no numeric
  /// one beside them): one key that tries its alternatives in turn, or several keys that switch
  /// together, one alternative each ("compliant belt" and "Coupling/enable" both true).
  bool is_switch() const { return !parameters.empty() && parameters.front().is_selection(); }
  /// The switch's configurations to try: one per alternative of a single key, else one with
  /// every key at its alternative; each the full parameter vector (nuisances at their baselines).
  std::vector<std::vector<double>> switch_configurations() const;
};

using EffectCatalogue = std::vector<Effect>;

/// Checks bounds, steps and unique names; throws tuberflow::InputError naming the effect.
void check_catalogue(const EffectCatalogue& catalogue);
/// The catalogue as the baseline model sees it: a fixed override of a catalogue key (`--set`)
/// is that parameter's baseline (the baseline runs use it, so its signature starts there, not at
/// the base file's value). Throws InputError when the value lies outside the parameter's bounds.
EffectCatalogue with_fixed_baselines(EffectCatalogue catalogue, const Overrides& fixed);
/// The effect of that name; throws InputError listing the catalogue when there is none.
const Effect& find_effect(const EffectCatalogue& catalogue, const std::string& name);

/// How an observable is measured: `mean` = value +- standard error per setting (e.g. relative
/// throughput averaged over repetitions); `sample` = one raw sample per row (e.g. each measured
/// angular velocity), compared as distributions.
enum class Kind
{
  mean,
  sample
};
const char* to_string(Kind k);

struct MeanMeasurement
{
  double value = 0;
  double uncertainty = 0; ///< standard error of value
  int n = 1;              ///< number of measurements averaged
  int line = 0;           ///< line in the data file
};

/// All measured data of one setting.
struct MeasuredSetting
{
  Setting setting;
  std::map<std::string, MeanMeasurement> means;
  std::map<std::string, std::vector<double>> samples;
  int line = 0; ///< first line of the setting in the data file
};

/// A measurement data set (see measurement_csv.h for the file format).
struct MeasurementSet
{
  std::string source;                      ///< file name
  std::vector<std::string> variables;      ///< setting variable names, in file order
  std::map<std::string, Kind> observables; ///< every observable and its kind
  std::vector<MeasuredSetting> settings;   ///< in order of first appearance

  std::vector<Setting> setting_list() const;
};

/// A model ready for validation: the callback, the candidate effects it brings along (may be
/// empty: candidates can be declared in a catalogue file or with --candidate, catalogue_file.h),
/// and what declaring a candidate needs to know of it.
struct Model
{
  ModelCallback evaluate;
  EffectCatalogue catalogue;
  /// The base model's value of a numeric key (a declared candidate's baseline), for a selection
  /// key the number of its option in choices(key); throws InputError when the model has no such
  /// key or its value is not a number.
  std::function<double(const std::string& key)> base_value;
  /// Throws InputError (the model's own message) when the model rejects this value of the key;
  /// checks what can be checked without running the model.
  std::function<void(const std::string& key, double value)> check_value;
  /// The options of a selection key, in the order its value numbers them ("clump", "sphere");
  /// empty for a numeric key. May be empty (a model without selection keys).
  std::function<std::vector<std::string>(const std::string& key)> choices;
};

/// The name of option number `value` of a selection key; std::logic_error when it is none.
std::string option_text(const std::string& key, const std::vector<std::string>& options,
                        double value);
/// The option number of `text` among the options of a selection key; throws InputError naming
/// the key, the text and the options when it is none of them.
double option_number(const std::string& key, const std::vector<std::string>& options,
                     const std::string& text);
/// Selection keys and their options, for writing overrides as text.
using SelectionOptions = std::map<std::string, std::vector<std::string>>;
SelectionOptions selection_options(const EffectCatalogue& catalogue);
/// An override's value as the .prm reads it (the option's name for a key of `selections`).
std::string override_text(const Override& o, const SelectionOptions& selections);

/// Builds a model from a base .prm file for the given communicator. The validation driver may
/// split its communicator (MPI_Comm_split) and call the factory once per sub-communicator; the
/// returned callback then runs on that communicator only. Throws InputError for a bad .prm.
using ModelFactory = std::function<Model(const std::string& base_prm, MPI_Comm comm)>;
} // namespace tuberflow::validate
