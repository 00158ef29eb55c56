#include "validate/validate_command.h"

#include "util/command.h"
#include "util/text.h"
#include "validate/calibrate.h"
#include "validate/catalogue_file.h"
#include "validate/compare.h"
#include "validate/design.h"
#include "validate/diagnose.h"
#include "validate/distributed_model.h"
#include "validate/effect_problem.h"
#include "validate/measurement_csv.h"
#include "validate/nuisance.h"
#include "validate/prm_fragment.h"
#include "validate/realisations.h"
#include "validate/report.h"
#include "validate/synthesize.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace tuberflow::validate
{
namespace
{
const char* usage_text =
    "usage: tuberflow validate SUBCOMMAND BASE.prm [options]\n"
    "\n"
    "  compare   BASE.prm --data M.csv [--output DIR]   residuals, chi^2, KS/W1, flagged settings\n"
    "  diagnose  BASE.prm --data M.csv --catalogue C.prm [--output DIR]\n"
    "                                                    rank the candidate effects\n"
    "  calibrate BASE.prm --data M.csv --effect NAME [--initial KEY=V ...] [--method "
    "lm|nelder-mead]\n"
    "            [--output DIR]                         fit the effect's parameters; "
    "DIR/calibrated.prm\n"
    "  synth     BASE.prm --settings S.csv --hidden KEY=V [--hidden ...] --output M.csv [noise]\n"
    "                                                    synthetic measurements with a hidden "
    "effect\n"
    "  loop      BASE.prm --data M.csv --catalogue C.prm [--output DIR]\n"
    "                                                    compare -> diagnose -> calibrate the best "
    "->\n"
    "                                                    rerun -> report, with a one-line verdict\n"
    "  design    BASE.prm --data M.csv --catalogue C.prm --grid G.csv [--effects A,B,...]\n"
    "            [--proposals 3] [noise] [--output DIR]  the settings of G.csv (a settings file)\n"
    "                                                    that would tell the top candidates apart;\n"
    "                                                    DIR/proposed_settings.csv\n"
    "\n"
    "candidate effects (diagnose, calibrate, loop, design; apps/validate/README.md, \"Adding an effect\"):\n"
    "  --catalogue FILE        the candidates declared in FILE (inputs/validation/catalogue.prm "
    "for\n"
    "                          the rig), instead of the model's built-in ones (the rig has none)\n"
    "  --candidate NAME,KEY,LOWER,UPPER,STEP   one more candidate: any numeric key of the base "
    "case,\n"
    "                          its base value the baseline, STEP its probe step (negative:\n"
    "                          the one-sided probe goes toward LOWER) (repeatable)\n"
    "  --nuisance NAME,Nuisance/OBS/scale bias,LOWER,UPPER,STEP   a measurement bias (observable "
    "OBS\n"
    "                          scaled by 1 + b), fitted in the baseline and along with every\n"
    "                          candidate (diagnose, loop, design; repeatable); the key\n"
    "                          'Nuisance/OBS/scale bias on day D' is the bias of day D only\n"
    "\n"
    "model noise (every subcommand but synth; apps/validate/README.md, \"Model noise\"):\n"
    "  --realisations R,KEY    every model evaluation is R runs with KEY (a seed) = V0 .. V0+R-1,\n"
    "                          averaged (common random numbers: the same seeds for baseline and\n"
    "                          candidates); V0 = the base case's value of KEY or its --set value\n"
    "  --realisations R,KEY,STEP  the same with KEY = V0 + r STEP (a placement: the separator's\n"
    "                          3,Paper2 separator/agglomerate start,0.002)\n"
    "\n"
    "common:\n"
    "  --set KEY=V             override of the base model in every run (repeatable; KEY = "
    "a/b/key)\n"
    "  --groups G              spread the settings over G MPI sub-communicators (default 1)\n"
    "  --output DIR            report directory (default output/validate_SUBCOMMAND)\n"
    "  --no-plots              only DIR/report.json (no matplotlib)\n"
    "  --python PATH           python with matplotlib (default /usr/bin/python3; env "
    "TUBERFLOW_PYTHON)\n"
    "  --plot-script PATH      plotting script instead of the built-in copy of plot_report.py\n"
    "thresholds (apps/validate/README.md):\n"
    "  --residual-threshold 3  flag a setting when |r| exceeds it\n"
    "  --ks-p 0.01             flag a setting when the KS p-value of a sampled observable is "
    "below\n"
    "  --pass-p 0.05           the model passes when the chi^2 p-value is at least this\n"
    "  --fail-p 0.01           a fit still fails when its chi^2 p-value is below this\n"
    "  --delta-bic 10          minimum decrease of the criterion (BIC, or AIC with --criterion aic)\n"
    "                          for an effect to explain the residual\n"
    "  --ambiguity 2           candidates closer than this in BIC (AIC) are indistinguishable\n"
    "  --criterion bic|aic     ranking criterion (default bic)\n"
    "  --max-effects 3         loop: after an effect is found and calibrated, diagnose again while "
    "the\n"
    "                          model fails, accept up to this many, calibrate them jointly\n"
    "  --refinement-steps 3    diagnose: Gauss-Newton re-linearisations of a candidate whose rerun\n"
    "                          disagrees with its linear prediction (k + 1 evaluations each; 0\n"
    "                          for an expensive model: the confirmed point is the linear fit)\n"
    "  --backtracking-steps 3  diagnose: halvings of a confirmed step that is worse than the\n"
    "                          baseline (one evaluation each)\n"
    "  --power 0.8             a nothing-missing verdict states the smallest change of each "
    "candidate\n"
    "                          that the baseline's chi^2 test would catch with this probability\n"
    "  --sample-error 0        relative error of one measured sample (compare: widens the "
    "simulated\n"
    "                          spread; synth: the noise added; default 0.05 for synth)\n"
    "  --no-std                do not compare the standard deviation of sampled observables\n"
    "  --robust-samples        compare sampled observables by median and MAD scale (robust to\n"
    "                          gross errors among the samples) instead of mean and std\n"
    "calibrate:\n"
    "  --max-iterations 25     Levenberg-Marquardt iterations (Nelder-Mead: --max-evaluations "
    "200)\n"
    "  --forward-differences   one run per parameter and Jacobian instead of two\n"
    "design:\n"
    "  --grid G.csv            feasible settings (columns as --settings of synth; repetitions and\n"
    "                          tuber_count set the planned measurement's noise, as in synth)\n"
    "  --effects A,B[,...]     the candidates to tell apart (default: the two ranked best)\n"
    "  --proposals 3           settings to propose (greedily, each raising the smallest expected\n"
    "                          chi^2 gain over the ordered pairs most)\n"
    "synth and design noise (design: --sample-error is compare's, the analysis's own):\n"
    "  --seed 1  --repetitions 5  --repetitions-column repetitions  --tubers-column tuber_count\n"
    "  --binomial relative_throughput[,NAME...]  --scalar-error 0.02  --samples-per-test 10\n"
    "  --realisation KEY=V     override for the synthetic truth only (e.g. a fresh random seed)\n"
    "  --independent-tests KEY every test is its own model run with KEY = V + r (V from\n"
    "                          --realisation KEY=V; for a chaotic model such as the DEM rig)\n"
    "  --day-offset OBS,SD     synth: every value of OBS on one day times (1 + d), d ~ N(0, SD^2)\n"
    "                          per day (repeatable); the day is the settings' day column\n"
    "  --day-column day        the day of a test: a column of the measurement, never passed to\n"
    "                          the model (all subcommands)\n"
    "  --outliers F,FACTOR     synth: each filmed sample with probability F times FACTOR\n"
    "\n"
    "exit codes: 0 the model passes (compare), nothing missing or an effect found (diagnose, "
    "loop),\n"
    "calibrated p >= fail p (calibrate), data written (synth); 1 otherwise; 2 bad input\n";

struct Options
{
  std::string sub, prm, data, output, settings, effect, python, plot_script, catalogue, grid;
  std::vector<std::string> effects; ///< design: --effects
  std::size_t proposals = 3;        ///< design: --proposals
  RealisationSpec realisations;     ///< --realisations R,KEY (count 1: none)
  std::vector<DeclaredEffect> candidates; ///< --candidate, in order
  int max_effects = 3;                    ///< loop: effects accepted at most (--max-effects)
  std::vector<DeclaredEffect> nuisances;  ///< --nuisance: fitted along with every candidate
  Overrides fixed, hidden, initial;
  /// --set/--hidden/--initial KEY=TEXT whose value is not a number: an option of a selection key,
  /// resolved against the model (resolve_text_overrides) into fixed/hidden/initial.
  struct TextOverride
  {
    std::string option, key, text;
  };
  std::vector<TextOverride> text_overrides;
  int groups = 1;
  bool plots = true;
  DiagnoseOptions diagnose;
  CalibrateOptions calibrate;
  NoiseSpec noise;
};

double number(const std::string& opt, const std::string& text)
{
  double v = 0;
  if (!util::parse_finite(text, v))
    throw InputError(opt + " '" + text + "': not a finite number");
  return v;
}

double positive(const std::string& opt, const std::string& text)
{
  const double v = number(opt, text);
  if (!(v > 0))
    throw InputError(opt + " " + text + ": must be > 0");
  return v;
}

double probability(const std::string& opt, const std::string& text)
{
  const double v = number(opt, text);
  if (!(v > 0 && v < 1))
    throw InputError(opt + " " + text + ": must lie in (0, 1)");
  return v;
}

int whole(const std::string& opt, const std::string& text, int min)
{
  const double v = number(opt, text);
  if (v != std::floor(v) || v < min || v > 1e9)
    throw InputError(opt + " " + text + ": must be a whole number >= " + std::to_string(min));
  return static_cast<int>(v);
}

using Value = std::function<std::string()>;

/// The options every subcommand has (data, output, overrides, groups, plots).
bool common_option(Options& o, const std::string& a, const Value& value)
{
  if (a == "--data")
    o.data = value();
  else if (a == "--output" || a == "-o")
    o.output = value();
  else if (a == "--settings")
    o.settings = value();
  else if (a == "--effect")
    o.effect = value();
  else if (a == "--catalogue")
    o.catalogue = value();
  else if (a == "--grid")
    o.grid = value();
  else if (a == "--realisations")
    o.realisations = parse_realisations(value());
  else if (a == "--effects")
  {
    std::istringstream list(value());
    for (std::string name; std::getline(list, name, ',');)
      if (!name.empty())
        o.effects.push_back(name);
    if (o.effects.size() < 2)
      throw InputError("--effects: name at least two candidates, separated by commas");
  }
  else if (a == "--proposals")
    o.proposals = static_cast<std::size_t>(whole(a, value(), 1));
  else if (a == "--candidate")
    o.candidates.push_back(parse_candidate(value()));
  else if (a == "--nuisance")
  {
    const std::string text = value();
    DeclaredEffect n = parse_candidate(text);
    n.origin = "--nuisance " + text;
    if (!is_nuisance_key(n.parameters.front().key))
      throw InputError(n.origin + ": '" + n.parameters.front().key +
                       "' is not a nuisance key (Nuisance/<observable>/scale bias); a model key "
                       "is a candidate (--candidate)");
    o.nuisances.push_back(n);
  }
  else if (a == "--set" || a == "--hidden" || a == "--initial")
  {
    const auto [key, text] = split_override(value());
    Overrides& target = a == "--set" ? o.fixed : a == "--hidden" ? o.hidden : o.initial;
    double v = 0;
    if (util::parse_finite(text, v))
      target.emplace_back(key, v);
    else
      o.text_overrides.push_back({a, key, text});
  }
  else if (a == "--groups")
    o.groups = whole(a, value(), 1);
  else if (a == "--no-plots")
    o.plots = false;
  else if (a == "--python")
    o.python = value();
  else if (a == "--plot-script")
    o.plot_script = value();
  else
    return false;
  return true;
}

/// The thresholds of compare and diagnose.
bool threshold_option(Options& o, const std::string& a, const Value& value)
{
  CompareOptions& co = o.diagnose.compare;
  if (a == "--residual-threshold")
    co.residual_threshold = positive(a, value());
  else if (a == "--ks-p")
    co.ks_p_threshold = probability(a, value());
  else if (a == "--pass-p")
    co.pass_p_value = probability(a, value());
  else if (a == "--fail-p")
    co.fail_p_value = probability(a, value());
  else if (a == "--delta-bic")
    o.diagnose.significant_delta_bic = positive(a, value());
  else if (a == "--ambiguity")
    o.diagnose.ambiguity_delta_bic = positive(a, value());
  else if (a == "--max-effects")
    o.max_effects = whole(a, value(), 1);
  else if (a == "--refinement-steps")
    o.diagnose.refinement_steps = whole(a, value(), 0);
  else if (a == "--backtracking-steps")
    o.diagnose.backtracking_steps = whole(a, value(), 0);
  else if (a == "--power")
    o.diagnose.power = probability(a, value());
  else if (a == "--criterion")
  {
    const std::string c = value();
    if (c != "bic" && c != "aic")
      throw InputError("--criterion '" + c + "': bic or aic");
    o.diagnose.ranking = c == "bic" ? Criterion::bic : Criterion::aic;
  }
  else if (a == "--sample-error")
  {
    const double e = number(a, value());
    if (e < 0)
      throw InputError("--sample-error: must be >= 0");
    co.sample_relative_error = o.noise.sample_relative_error = e;
  }
  else if (a == "--no-std")
    co.compare_sample_std = false;
  else if (a == "--robust-samples")
    co.robust_samples = true;
  else
    return false;
  return true;
}

/// The options of calibrate and of synth's noise.
bool calibrate_or_synth_option(Options& o, const std::string& a, const Value& value)
{
  if (a == "--method")
    o.calibrate.method = parse_calibration_method(value());
  else if (a == "--max-iterations")
    o.calibrate.max_iterations = whole(a, value(), 1);
  else if (a == "--max-evaluations")
    o.calibrate.max_evaluations = whole(a, value(), 2);
  else if (a == "--forward-differences")
    o.calibrate.central_differences = false;
  else if (a == "--realisation")
    o.noise.realisation_overrides.push_back(parse_override(value()));
  else if (a == "--seed")
    o.noise.seed = static_cast<std::uint64_t>(whole(a, value(), 0));
  else if (a == "--repetitions")
    o.noise.repetitions = whole(a, value(), 1);
  else if (a == "--repetitions-column")
    o.noise.repetitions_column = value();
  else if (a == "--tubers-column")
    o.noise.tubers_column = value();
  else if (a == "--binomial")
  {
    o.noise.binomial_observables.clear();
    std::istringstream s(value());
    for (std::string name; std::getline(s, name, ',');)
      if (!name.empty())
        o.noise.binomial_observables.push_back(name);
  }
  else if (a == "--scalar-error")
    o.noise.scalar_relative_error = positive(a, value());
  else if (a == "--independent-tests")
    o.noise.independent_tests_key = value();
  else if (a == "--samples-per-test")
    o.noise.samples_per_test = whole(a, value(), 1);
  else if (a == "--day-column")
    o.noise.day_column = value();
  else if (a == "--day-offset")
  {
    const std::string text = value();
    const auto comma = text.rfind(',');
    double sd = 0;
    if (comma == std::string::npos || comma == 0 || !util::parse_finite(text.substr(comma + 1), sd) ||
        !(sd >= 0 && sd < 1))
      throw InputError("--day-offset '" + text +
                       "': expected OBS,SD (SD the relative standard deviation, in [0, 1))");
    o.noise.day_offsets[text.substr(0, comma)] = sd;
  }
  else if (a == "--outliers")
  {
    const std::string text = value();
    const auto comma = text.find(',');
    double f = 0, factor = 0;
    if (comma == std::string::npos || !util::parse_finite(text.substr(0, comma), f) ||
        !util::parse_finite(text.substr(comma + 1), factor) || !(f >= 0 && f <= 1) ||
        !(factor > 0))
      throw InputError("--outliers '" + text +
                       "': expected FRACTION,FACTOR (FRACTION in [0, 1], FACTOR > 0)");
    o.noise.outlier_fraction = f;
    o.noise.outlier_factor = factor;
  }
  else
    return false;
  return true;
}

/// The checks across options, and the defaults that depend on them.
void finish(Options& o)
{
  const CompareOptions& co = o.diagnose.compare;
  if (co.fail_p_value > co.pass_p_value)
    throw InputError("--fail-p " + format_number(co.fail_p_value) + " must not exceed --pass-p " +
                     format_number(co.pass_p_value));
  if (o.prm.empty())
    throw InputError("validate " + o.sub + ": no base .prm given\n" + usage_text);
  if (!std::filesystem::exists(o.prm))
    throw InputError("validate " + o.sub + ": base .prm '" + o.prm + "' not found");
  if (o.sub == "synth")
  {
    if (o.settings.empty() || o.output.empty())
      throw InputError("validate synth needs --settings S.csv and --output M.csv (and --hidden "
                       "KEY=V for a hidden effect)");
  }
  else if (o.data.empty())
    throw InputError("validate " + o.sub + " needs --data M.csv");
  if (o.sub == "design" && o.grid.empty())
    throw InputError("validate design needs --grid G.csv (the feasible settings, a settings file "
                     "as for synth)");
  if (o.sub != "synth" && (!o.noise.day_offsets.empty() || o.noise.outlier_fraction > 0))
    throw InputError("--day-offset and --outliers make synthetic data (synth), not " + o.sub +
                     "; fit a day's bias with --nuisance NAME,Nuisance/OBS/scale bias on day D,...");
  if (o.sub == "synth" && o.realisations.count > 1)
    throw InputError("--realisations applies to the model in compare, diagnose, calibrate, loop "
                     "and design; synth's truth has --independent-tests");
  if (o.sub != "design" && (!o.grid.empty() || !o.effects.empty()))
    throw InputError("--grid and --effects apply to validate design, not to " + o.sub);
  if (o.sub == "calibrate" && o.effect.empty())
    throw InputError("validate calibrate needs --effect NAME (one of the model's catalogue)");
  if (o.output.empty())
    o.output = "output/validate_" + o.sub;
  if (o.python.empty())
  {
    const char* env = std::getenv("TUBERFLOW_PYTHON");
    o.python = env && *env ? env : "/usr/bin/python3";
  }
  o.calibrate.compare = co;
}

Options parse(const apps::Args& args)
{
  static const std::set<std::string> subs = {"compare", "diagnose", "calibrate", "synth", "loop",
                                             "design"};
  Options o;
  if (args.empty())
    throw InputError(std::string("validate: no subcommand given\n") + usage_text);
  if (args[0] == "--help" || args[0] == "-h")
    throw apps::HelpRequested(usage_text);
  if (!subs.count(args[0]))
    throw InputError("validate: unknown subcommand '" + args[0] +
                     "' (compare, diagnose, calibrate, synth, loop, design)\n" + usage_text);
  o.sub = args[0];
  for (std::size_t i = 1; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    const Value value = [&]() -> std::string
    {
      if (i + 1 >= args.size())
        throw InputError("validate " + o.sub + ": " + a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h")
      throw apps::HelpRequested(usage_text);
    if (common_option(o, a, value) || threshold_option(o, a, value) ||
        calibrate_or_synth_option(o, a, value))
      continue;
    if (!a.empty() && a[0] == '-')
      throw InputError("validate " + o.sub + ": unknown option " + a + "\n" + usage_text);
    if (!o.prm.empty())
      throw InputError("validate " + o.sub + ": more than one base .prm given (" + o.prm + ", " +
                       a + ")");
    o.prm = a;
  }
  finish(o);
  return o;
}

std::string fmt(double v, int prec = 3)
{
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

/// The overrides with an option's name as value (a selection key) as option numbers of the
/// model's key; InputError when the key is no selection key or the name none of its options.
void resolve_text_overrides(Options& o, const Model& model)
{
  for (const auto& t : o.text_overrides)
  {
    const std::vector<std::string> options =
        model.choices ? model.choices(t.key) : std::vector<std::string>{};
    if (options.empty())
      throw InputError(t.option + " " + t.key + "=" + t.text + ": '" + t.text +
                       "' is not a finite number, and the model's key is not a selection key");
    double v = 0;
    try
    {
      v = option_number(t.key, options, t.text);
    }
    catch (const InputError& e)
    {
      throw InputError(t.option + " " + e.what());
    }
    (t.option == "--set" ? o.fixed : t.option == "--hidden" ? o.hidden : o.initial)
        .emplace_back(t.key, v);
  }
  o.text_overrides.clear();
}

/// The selection keys among the catalogue's parameters and the overrides' keys (their options).
SelectionOptions selections_of(const EffectCatalogue& catalogue, const Overrides& overrides,
                               const Model& model)
{
  SelectionOptions s = selection_options(catalogue);
  if (model.choices)
    for (const auto& kv : overrides)
      if (auto options = model.choices(kv.first); !options.empty())
        s[kv.first] = std::move(options);
  return s;
}

/// Probe values: the signature's forward probe (probe_points: baseline + probe step, the other
/// way at a bound); a switch's first choice.
std::vector<double> probe_values(const Effect& e)
{
  std::vector<double> v;
  const std::size_t own = e.parameters.size() - e.nuisance_parameters;
  for (std::size_t j = 0; j < e.parameters.size(); ++j)
  {
    const EffectParameter& p = e.parameters[j];
    if (j >= own) // a nuisance stays at its fitted value
      v.push_back(p.baseline);
    else if (p.is_selection())
      v.push_back(p.alternatives.front());
    else
    {
      const auto [lo, hi] = probe_points(p, p.baseline, false); // the signature's probe
      v.push_back(lo == p.baseline ? hi : lo);
    }
  }
  return v;
}

Overrides with(const Overrides& fixed, const Overrides& more)
{
  Overrides o = fixed;
  o.insert(o.end(), more.begin(), more.end());
  return o;
}

Overrides effect_overrides(const Effect& e, const std::vector<double>& v)
{
  Overrides o;
  for (std::size_t j = 0; j < v.size(); ++j)
    o.emplace_back(e.parameters[j].key, v[j]);
  return o;
}

/// Runs fn on rank 0 only; an exception there is rethrown on every rank (no rank is left waiting).
void on_rank0(MPI_Comm comm, const std::function<void()>& fn)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  int failed = 0;
  std::string message;
  if (rank == 0)
  {
    try
    {
      fn();
    }
    catch (const std::exception& e)
    {
      failed = 1;
      message = e.what();
    }
  }
  MPI_Bcast(&failed, 1, MPI_INT, 0, comm);
  if (!failed)
    return;
  unsigned long long n = message.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  message.resize(n);
  MPI_Bcast(message.data(), static_cast<int>(n), MPI_CHAR, 0, comm);
  throw std::runtime_error(message);
}

/// The candidates: those of --catalogue FILE (else the model's built-in ones) and of --candidate.
/// diagnose, calibrate and loop need at least one.
EffectCatalogue candidate_effects(const Options& o, const Model& model)
{
  std::vector<DeclaredEffect> declared;
  if (!o.catalogue.empty())
    declared = read_catalogue_file(o.catalogue);
  declared.insert(declared.end(), o.candidates.begin(), o.candidates.end());
  EffectCatalogue c = o.catalogue.empty() ? model.catalogue : EffectCatalogue{};
  for (Effect& e : resolve(declared, model))
    c.push_back(std::move(e));
  if (c.empty() && o.sub != "compare")
    throw InputError("validate " + o.sub +
                     ": no candidate effects; this model has none built in: declare them with "
                     "--catalogue FILE (the rig's: inputs/validation/catalogue.prm) or --candidate "
                     "NAME,KEY,LOWER,UPPER,STEP");
  return c;
}

/// The --nuisance parameters as one effect (baselines 0: no bias); none for calibrate/compare.
Effect nuisance_effect(const Options& o, const Model& model)
{
  Effect n;
  if (o.nuisances.empty())
    return n;
  if (o.sub != "diagnose" && o.sub != "loop" && o.sub != "design")
    throw InputError("--nuisance applies to diagnose, loop and design, not to " + o.sub);
  n.name = "measurement_bias";
  n.description = "systematic errors of the measurement (--nuisance)";
  for (const Effect& e : resolve(o.nuisances, model))
    n.parameters.insert(n.parameters.end(), e.parameters.begin(), e.parameters.end());
  n.nuisance_parameters = n.parameters.size();
  check_catalogue({n});
  return n;
}

/// Common state of the data-driven subcommands.
struct Session
{
  Options o;
  MPI_Comm comm = MPI_COMM_NULL;
  int rank = 0, size = 1;
  MeasurementSet data;
  std::unique_ptr<DistributedModel> model;
  EffectCatalogue catalogue; ///< the model's, with the baselines of --set (with_fixed_baselines)
  Effect nuisance;           ///< the --nuisance parameters as one effect (none: no parameters)
  RealisationSpec realisations; ///< --realisations, with its start value
  ModelCallback callback;
  SelectionOptions selections; ///< selection keys of the catalogue and the --set overrides

  Comparison run(const Overrides& overrides, std::size_t fitted)
  {
    return compare(data, callback(data.setting_list(), with(o.fixed, overrides)),
                   o.diagnose.compare, fitted);
  }

  ReportInput report_input() const
  {
    ReportInput in;
    in.command = o.sub;
    in.data_path = o.data;
    in.model_path = o.prm;
    in.data = &data;
    in.options = o.diagnose;
    in.fixed = o.fixed;
    in.selections = selections;
    in.catalogue = &catalogue;
    in.ranks = size;
    in.groups = o.groups;
    in.realisations = realisations;
    return in;
  }

  void write(ReportInput in, const std::map<std::string, std::string>& extra = {})
  {
    in.model_runs = model->runs();
    on_rank0(comm,
             [&]
             {
               ReportFiles f;
               f.plots = o.plots;
               f.python = o.python;
               f.plot_script = o.plot_script;
               f.extra = extra;
               write_report(o.output, report_json(in), f);
               // the report path, then the one-line verdict as the very last line
               std::vector<std::string> more;
               if (o.plots)
                 more.push_back("report.json");
               for (const auto& [name, text] : extra)
                 more.push_back(name);
               std::cout << "report: " << o.output << (o.plots ? "/report.html" : "/report.json")
                         << " (";
               for (const auto& name : more)
                 std::cout << (&name == &more.front() ? "and " : ", ") << name;
               std::cout << (more.empty() ? "" : "; ") << in.model_runs << " model runs)"
                         << std::endl;
               std::cout << in.summary << std::endl;
             });
  }

  void print(const std::string& text) const
  {
    if (rank == 0)
      std::cout << text << std::flush;
  }
};

std::string ranking_table(const Diagnosis& d)
{
  std::ostringstream s;
  s << "candidates (ranked by confirmed " << (d.ranking == Criterion::bic ? "BIC" : "AIC")
    << "):\n";
  int i = 1;
  for (const auto& c : d.candidates)
  {
    s << "  " << i++ << ". " << c.effect.name << ": explains " << fmt(100 * c.explained_share)
      << " % of chi2 (linear " << fmt(100 * c.linear_explained_share) << " %), chi2/dof "
      << fmt(c.confirmed.chi2_per_dof()) << ", dAIC " << fmt(c.delta_aic) << ", dBIC "
      << fmt(c.delta_bic) << ", at";
    for (std::size_t j = 0; j < c.confirmed_values.size(); ++j)
    {
      const EffectParameter& p = c.effect.parameters[j];
      s << " " << p.key << " = "
        << (p.is_selection() ? p.value_text(c.confirmed_values[j]) : fmt(c.confirmed_values[j], 4));
    }
    if (c.signature_dropped_terms > 0)
      s << " (" << c.signature_dropped_terms << " term"
        << (c.signature_dropped_terms == 1 ? "" : "s")
        << " left out of its signature: a probe run had too few samples there)";
    s << "\n";
  }
  for (const FailedCandidate& f : d.failed)
    s << "  not evaluated: " << f.effect.name << ": " << f.error << "\n";
  return s.str();
}

/// "key = value +- error", and where the fit stopped at a bound of the catalogue's range, which
/// one: the data may want a value outside it (the error is then not a confidence interval).
std::string parameter_text(const CalibratedParameter& p)
{
  if (!p.options.empty())
    return p.key + " = " + p.value_text() + " (a choice)";
  std::string t = p.key + " = " + fmt(p.value, 4) + " +- " + fmt(p.standard_error, 2);
  if (p.at_bound)
    t += std::string(" (at its ") + (std::abs(p.value - p.lower) <= std::abs(p.value - p.upper)
                                         ? "lower bound " + fmt(p.lower)
                                         : "upper bound " + fmt(p.upper)) +
         ")";
  return t;
}

/// The runners-up that also meet the "explains" thresholds by themselves: the verdict names the
/// best, but the data do not rule these out (collinear signatures; apps/validate/README.md).
std::string also_explained(const Diagnosis& d)
{
  std::string t;
  for (std::size_t i = 1; i < d.candidates.size(); ++i)
    if (d.candidates[i].explains)
      t += (t.empty() ? "" : ", ") + d.candidates[i].effect.name + " (d" +
           (d.ranking == Criterion::bic ? "BIC " : "AIC ") +
           fmt(d.candidates[i].criterion(d.ranking)) +
           (d.signature_correlation.size() > i
                ? ", signature correlation " + fmt(d.signature_correlation[0][i], 2)
                : std::string()) +
           ")";
  return t.empty() ? t : "; also explained by " + t + ", which these data do not rule out";
}

std::string comparison_line(const std::string& what, const Comparison& c)
{
  return what + ": chi2 = " + fmt(c.chi2, 5) + " for " + std::to_string(c.terms) +
         " terms, chi2/dof " + fmt(c.chi2_per_dof()) + ", p = " + fmt(c.p_value) + ", " +
         std::to_string(c.flags.size()) + " flagged\n";
}

/// "error budget (rms sigma, measurement | model): relative_throughput 3.4 | 7.2 (model 82 %)..."
std::string budget_line(const Comparison& c)
{
  std::string t;
  for (const auto& b : error_budget(c))
    t += (t.empty() ? "" : "; ") + b.observable +
         (b.statistic == Statistic::value ? "" : std::string(" ") + to_string(b.statistic)) + " " +
         fmt(b.rms_measured_sigma) + " | " + fmt(b.rms_simulated_sigma) + " (model " +
         fmt(100 * b.model_share, 2) + " %)";
  return t.empty() ? t : "error budget (rms sigma, measurement | model): " + t + "\n";
}

/// "model-form error beyond the stated uncertainties (95 %): relative_throughput 0 [0, 2.1]; ..."
/// (ModelFormError): what the final model still misses, in the observables' own units.
std::string model_form_line(const Comparison& c)
{
  std::string t;
  for (const auto& e : model_form_error(c))
    t += (t.empty() ? "" : "; ") + e.observable +
         (e.statistic == Statistic::value ? "" : std::string(" ") + to_string(e.statistic)) + " " +
         fmt(e.delta) + " [" + fmt(e.lower) + ", " + fmt(e.upper) + "]" +
         (e.below_chance ? " (chi2 below chance: the stated uncertainties look too large)" : "");
  return t.empty() ? t
                   : "model-form error beyond the stated uncertainties (95 % interval): " + t + "\n";
}

/// "; strongest residual trend: OBS against VAR (corr +0.96)" for a residual nothing explains.
std::string trend_hint(const Comparison& c, const MeasurementSet& data)
{
  const auto t = residual_trends(c, data);
  if (t.empty())
    return "";
  const auto& s = t.front();
  std::ostringstream o;
  o << "; strongest residual trend: " << s.observable
    << (s.statistic == Statistic::value ? "" : std::string(" ") + to_string(s.statistic))
    << " against " << s.variable << " (corr " << std::showpos << std::setprecision(2)
    << s.correlation << ")";
  return o.str();
}

std::string fragment(const Calibration& cal, const Options& o, const std::string& verdict,
                     const SelectionOptions& selections)
{
  std::vector<std::string> comments = {
      "tuberflow validate " + o.sub + ": calibrated parameters of effect '" + cal.effect + "'",
      "base model " + o.prm + ", data " + o.data + "; " + verdict,
      "chi2/dof " + fmt(cal.final.chi2_per_dof()) + " (p = " + fmt(cal.final.p_value) + ")"};
  for (const auto& p : cal.parameters)
    comments.push_back(!p.options.empty()
                           ? p.key + " = " + p.value_text() + " (a choice, held)"
                           : p.key + " = " + format_number(p.value) + " +- " +
                                 fmt(p.standard_error) + (p.at_bound ? " (at a bound)" : ""));
  return prm_fragment(with(o.fixed, cal.overrides()), comments, selections);
}

int compare_cmd(Session& s)
{
  ReportInput in = s.report_input();
  const Comparison c = s.run({}, 0);
  in.stages.push_back({"baseline", s.o.fixed, c});
  in.verdict = c.passes ? "passes" : "fails";
  in.summary = std::string(c.passes ? "the model passes" : "the model fails") + ": chi2/dof " +
               fmt(c.chi2_per_dof()) + " (p = " + fmt(c.p_value) + "), " +
               std::to_string(c.flags.size()) + " flagged setting/observable pairs";
  s.print(comparison_line("baseline", c) + budget_line(c) + model_form_line(c));
  s.write(in);
  return c.passes ? 0 : 1;
}

/// Where a diagnosis starts: the base model's comparison, or with --nuisance the base model with
/// its measurement biases fitted (a stage of its own), and the candidates with the nuisance
/// parameters appended, starting at those fitted values (so every candidate is judged with the
/// biases refitted, not mistaken for them).
struct Start
{
  Comparison c0;
  EffectCatalogue catalogue;
  std::unique_ptr<Calibration> nuisance; ///< the baseline's bias fit (--nuisance only)
};

Start start(Session& s, ReportInput& in)
{
  Start st;
  st.c0 = s.run({}, 0);
  s.print(comparison_line("baseline", st.c0) + budget_line(st.c0));
  in.stages.push_back({"baseline", s.o.fixed, st.c0});
  st.catalogue = s.catalogue;
  const Effect& n = s.nuisance;
  if (n.parameters.empty())
    return st;
  std::vector<double> zero;
  for (const auto& p : n.parameters)
    zero.push_back(p.baseline);
  st.nuisance = std::make_unique<Calibration>(
      calibrate(s.data, s.callback, n, zero, s.o.calibrate, s.o.fixed));
  st.c0 = st.nuisance->final;
  s.print(comparison_line("baseline with the measurement bias fitted", st.c0));
  in.stages.push_back(
      {"baseline + measurement bias", with(s.o.fixed, st.nuisance->overrides()), st.c0});
  const std::vector<double> fitted = st.nuisance->values();
  for (Effect& e : st.catalogue)
  {
    for (std::size_t j = 0; j < n.parameters.size(); ++j)
    {
      EffectParameter p = n.parameters[j];
      p.baseline = fitted[j];
      e.parameters.push_back(p);
    }
    e.nuisance_parameters = n.parameters.size();
  }
  return st;
}

/// The nothing-missing verdict after a bias fit names the bias: the data need no physics the
/// baseline lacks once the measurement's systematic error is allowed for.
std::string nuisance_note(const Start& st)
{
  if (!st.nuisance)
    return "";
  std::string t;
  for (const auto& p : st.nuisance->parameters)
    t += (t.empty() ? "" : ", ") + parameter_text(p);
  return " (with the measurement bias fitted: " + t + "; not a physical effect)";
}

int diagnose_cmd(Session& s)
{
  ReportInput in = s.report_input();
  Start st = start(s, in);
  const Comparison& c0 = st.c0;
  Diagnosis d = diagnose(s.data, s.callback, st.catalogue, c0, s.o.diagnose, s.o.fixed);
  if (d.verdict == Verdict::nothing_missing)
    d.message += nuisance_note(st);
  s.print(ranking_table(d));
  if (!d.candidates.empty() && d.verdict != Verdict::nothing_missing)
  {
    const CandidateResult& b = d.candidates.front();
    in.stages.push_back({"+" + b.effect.name + " (diagnosed)",
                         with(s.o.fixed, b.overrides(b.confirmed_values)), b.confirmed});
  }
  in.diagnosis = &d;
  in.verdict = to_string(d.verdict);
  in.summary = d.message;
  if (d.verdict == Verdict::no_candidate)
    in.summary += trend_hint(d.candidates.empty() ? c0 : d.candidates.front().confirmed, s.data);
  s.write(in);
  return d.verdict == Verdict::nothing_missing || d.verdict == Verdict::effect_found ? 0 : 1;
}

int calibrate_cmd(Session& s)
{
  ReportInput in = s.report_input();
  const Effect& e = find_effect(s.catalogue, s.o.effect);
  std::vector<double> initial = probe_values(e);
  for (const auto& [key, v] : s.o.initial)
  {
    bool found = false;
    for (std::size_t j = 0; j < e.parameters.size(); ++j)
      if (e.parameters[j].key == key)
        initial[j] = v, found = true;
    if (!found)
      throw InputError("--initial " + key + ": not a parameter of effect '" + e.name + "'");
  }
  const Comparison c0 = s.run({}, 0);
  s.print(comparison_line("baseline", c0));
  const Calibration cal = calibrate(s.data, s.callback, e, initial, s.o.calibrate, s.o.fixed);
  in.stages.push_back({"baseline", s.o.fixed, c0});
  in.stages.push_back(
      {"+" + e.name + " (initial)", with(s.o.fixed, effect_overrides(e, initial)), cal.initial});
  in.stages.push_back({"calibrated", with(s.o.fixed, cal.overrides()), cal.final});
  in.calibration = &cal;
  const bool ok = cal.final.p_value >= s.o.diagnose.compare.fail_p_value;
  in.verdict = ok ? "calibrated" : "still_fails";
  std::ostringstream sum;
  sum << "calibrated " << e.name << ":";
  for (const auto& p : cal.parameters)
    sum << " " << parameter_text(p);
  sum << "; chi2/dof before " << fmt(c0.chi2_per_dof()) << " after "
      << fmt(cal.final.chi2_per_dof()) << " (p = " << fmt(cal.final.p_value)
      << (ok ? ")" : ", still fails)");
  in.summary = sum.str();
  s.print(model_form_line(cal.final));
  s.write(in, {{"calibrated.prm", fragment(cal, s.o, in.verdict, s.selections)}});
  return ok ? 0 : 1;
}

/// The calibration of the best candidate of the first diagnosis (after a probe stage for the
/// report). A switch with nothing numeric to fit (no nuisances) is its diagnosed point: the
/// model is deterministic, so its probe and its calibration would rerun the diagnosis's runs (on
/// the compliant rig, minutes each); they are taken from it instead.
Calibration first_calibration(Session& s, const CandidateResult& c, ReportInput& in)
{
  const Effect& best = c.effect;
  if (best.is_switch() && best.nuisance_parameters == 0)
  {
    Calibration cal;
    cal.effect = best.name;
    cal.method = s.o.calibrate.method;
    for (std::size_t j = 0; j < best.parameters.size(); ++j)
    {
      const EffectParameter& p = best.parameters[j];
      const double v = c.confirmed_values[j];
      cal.parameters.push_back({p.key, v, v, std::nan(""), p.lower, p.upper, false, p.options});
    }
    const std::size_t k = cal.parameters.size();
    cal.covariance.assign(k, std::vector<double>(k, std::nan("")));
    cal.initial = cal.final = c.confirmed;
    cal.converged = true;
    cal.stop_reason = "nothing to fit: the choice is held (the diagnosis's runs)";
    cal.history.push_back({0, cal.final.chi2, 0.0, c.confirmed_values, 0});
    return cal;
  }
  const std::vector<double> probe = probe_values(best);
  in.stages.push_back({"+" + best.name + " (probe)", with(s.o.fixed, effect_overrides(best, probe)),
                       s.run(effect_overrides(best, probe), best.parameters.size())});
  return calibrate(s.data, s.callback, best, c.confirmed_values, s.o.calibrate, s.o.fixed);
}

/// The candidates of the first diagnosis updated with the calibration of the best: the verdict
/// rules are then applied to the calibrated (best confirmed) chi^2.
void adopt_calibration(Diagnosis& d, const Comparison& c0, const Calibration& cal,
                       const DiagnoseOptions& options)
{
  CandidateResult& b = d.candidates.front();
  // (chi^2 differences over the terms both runs have: see chi2_change)
  if (chi2_change(b.confirmed, cal.final) < 0)
  {
    const double N = static_cast<double>(c0.terms),
                 k = static_cast<double>(b.k - b.effect.nuisance_parameters);
    const double change = chi2_change(c0, cal.final);
    b.confirmed_values = cal.values();
    b.confirmed_chi2 = cal.final.chi2;
    b.confirmed_p_value = cal.final.p_value;
    b.explained_share = -change / c0.chi2;
    b.delta_aic = change + 2 * k;
    b.delta_bic = change + k * std::log(N);
    b.confirmed = cal.final;
  }
  decide(d, options);
}

/// The accepted effects as one effect, calibrated jointly: their own parameters in order, then
/// the nuisance parameters they share (--nuisance) once.
Effect joint_effect(const std::vector<Effect>& effects)
{
  Effect j;
  std::vector<EffectParameter> nuisance;
  for (const Effect& e : effects)
  {
    j.name += (j.name.empty() ? "" : "+") + e.name;
    j.description += (j.description.empty() ? "" : "; ") + e.description;
    const std::size_t own = e.parameters.size() - e.nuisance_parameters;
    j.parameters.insert(j.parameters.end(), e.parameters.begin(), e.parameters.begin() + own);
    if (nuisance.empty())
      nuisance.assign(e.parameters.begin() + own, e.parameters.end());
  }
  j.parameters.insert(j.parameters.end(), nuisance.begin(), nuisance.end());
  j.nuisance_parameters = nuisance.size();
  return j;
}

/// Starting values of `joint` by key: the latest estimate of each (values of `next`, a newly
/// accepted candidate, over those of the previous joint calibration).
std::vector<double> joint_initial(const Effect& joint, const Calibration& previous,
                                  const CandidateResult& next)
{
  std::map<std::string, double> v;
  for (const auto& p : previous.parameters)
    v[p.key] = p.value;
  for (std::size_t j = 0; j < next.effect.parameters.size(); ++j)
    v[next.effect.parameters[j].key] = next.confirmed_values[j];
  std::vector<double> initial;
  for (const auto& p : joint.parameters)
    initial.push_back(v.at(p.key));
  return initial;
}

/// "; correlation of the estimates -0.42" (two parameters) or the largest |correlation| of more.
std::string correlation_text(const Calibration& cal)
{
  const std::size_t k = cal.parameters.size();
  if (k < 2 || cal.covariance.size() != k)
    return "";
  const auto r = cal.correlation();
  double worst = 0;
  std::size_t wi = 0, wj = 1, pairs = 0; // pairs with a correlation (a held choice has none)
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i + 1; j < k; ++j)
      if (std::isfinite(r[i][j]) && ++pairs && std::abs(r[i][j]) >= std::abs(worst))
        worst = r[i][j], wi = i, wj = j;
  if (pairs == 0)
    return "";
  if (pairs == 1)
    return "; correlation of the estimates " + fmt(worst, 2);
  return "; largest correlation of the estimates " + fmt(worst, 2) + " (" + cal.parameters[wi].key +
         ", " + cal.parameters[wj].key + ")";
}

/// Whether the best candidate of d lowers the ranking criterion by the significance threshold
/// (the first half of "explains"; the second, an acceptable fit, is judged on the joint fit).
bool significant(const Diagnosis& d, const DiagnoseOptions& o)
{
  return !d.candidates.empty() &&
         d.candidates.front().criterion(d.ranking) <= -o.significant_delta_bic;
}

/// "; the next effect is ambiguous: a or b (dBIC ...)" when the runner-up of d is significant too
/// and within the ambiguity limit of the best; "" otherwise.
std::string ambiguity(const Diagnosis& d, const DiagnoseOptions& o)
{
  if (d.candidates.size() < 2)
    return "";
  const CandidateResult &a = d.candidates[0], &b = d.candidates[1];
  if (b.criterion(d.ranking) <= -o.significant_delta_bic &&
      b.criterion(d.ranking) - a.criterion(d.ranking) < o.ambiguity_delta_bic)
    return "; the next effect is ambiguous: " + a.effect.name + " or " + b.effect.name + " (d" +
           (d.ranking == Criterion::bic ? "BIC " : "AIC ") + fmt(a.criterion(d.ranking)) +
           " and " + fmt(b.criterion(d.ranking)) + "), more or other settings are needed";
  return "";
}

/// "; the budget of N effects (--max-effects) is spent while the model still fails ..."
std::string budget_spent(int max_effects, const Comparison& c)
{
  return "; the budget of " + std::to_string(max_effects) +
         (max_effects == 1 ? " effect" : " effects") +
         " (--max-effects) is spent while the model still fails the pass test (p = " +
         fmt(c.p_value) + ")";
}

/// After the first effect: while the calibrated model still fails the pass test and the budget
/// (--max-effects) allows, diagnose the rest of the catalogue against it (its parameters fixed
/// at their calibrated values), accept the best if it is significant and not ambiguous, and
/// calibrate all accepted effects jointly. Returns why it stopped ("" when the model passes).
std::string further_effects(Session& s, const EffectCatalogue& catalogue,
                            std::vector<Effect>& accepted, Calibration& joint,
                            std::vector<Diagnosis>& further, ReportInput& in)
{
  const DiagnoseOptions& o = s.o.diagnose;
  while (joint.final.p_value < o.compare.pass_p_value)
  {
    if (static_cast<int>(accepted.size()) >= s.o.max_effects)
      return budget_spent(s.o.max_effects, joint.final);
    EffectCatalogue rest;
    for (Effect e : catalogue)
      if (std::none_of(accepted.begin(), accepted.end(),
                       [&](const Effect& a) { return a.name == e.name; }))
      {
        // shared (nuisance) parameters start where the joint calibration left them
        for (auto& p : e.parameters)
          for (const auto& c : joint.parameters)
            if (c.key == p.key)
              p.baseline = c.value;
        rest.push_back(std::move(e));
      }
    if (rest.empty())
      return "; every candidate is accepted";
    const Overrides fixed = with(s.o.fixed, joint.overrides());
    further.push_back(diagnose(s.data, s.callback, rest, joint.final, o, fixed));
    const Diagnosis& d = further.back();
    s.print(ranking_table(d));
    if (!significant(d, o))
      return "; no further candidate lowers " +
             std::string(d.ranking == Criterion::bic ? "BIC" : "AIC") + " by " +
             fmt(o.significant_delta_bic) + " against the calibrated model";
    if (const std::string amb = ambiguity(d, o); !amb.empty())
      return amb;
    const CandidateResult& next = d.candidates.front();
    in.stages.push_back({"+" + next.effect.name + " (diagnosed)",
                         with(fixed, next.overrides(next.confirmed_values)), next.confirmed});
    accepted.push_back(next.effect);
    const Effect j = joint_effect(accepted);
    joint = calibrate(s.data, s.callback, j, joint_initial(j, joint, next), s.o.calibrate,
                      s.o.fixed);
    s.print("calibrated jointly: " + j.name + ", chi2/dof " +
            fmt(joint.final.chi2_per_dof()) + " (p = " + fmt(joint.final.p_value) + ")\n");
    in.stages.push_back({"calibrated jointly", with(s.o.fixed, joint.overrides()), joint.final});
  }
  return "";
}

/// An effect whose every parameter is a nuisance key (a bias of the measurement, nuisance.h).
bool is_nuisance(const Effect& e)
{
  return std::all_of(e.parameters.begin(), e.parameters.end(),
                     [](const EffectParameter& p) { return is_nuisance_key(p.key); });
}

/// The verdict of a loop that accepted the effects of `accepted` (calibrated: `joint`).
std::string accepted_summary(const Session& s, const Diagnosis& d, const Comparison& c0,
                             const std::vector<Effect>& accepted, const Calibration& joint,
                             const std::string& stop)
{
  std::string values, names;
  for (const auto& p : joint.parameters)
    values += (values.empty() ? "" : ", ") + parameter_text(p);
  bool all_nuisance = true;
  for (const Effect& e : accepted)
  {
    const bool nuisance = is_nuisance(e);
    all_nuisance = all_nuisance && nuisance;
    names += (names.empty() ? "" : ", ") + e.name +
             (nuisance && accepted.size() > 1 ? " (a measurement bias)" : "");
  }
  const std::string numbers =
      "chi2/dof before " + fmt(c0.chi2_per_dof()) + " after " + fmt(joint.final.chi2_per_dof());
  if (joint.final.p_value < s.o.diagnose.compare.fail_p_value)
    return "no candidate explains the residual: the best" +
           std::string(accepted.size() > 1 ? " set, " : ", ") + names + ", leaves " + numbers +
           " (p = " + fmt(joint.final.p_value) + ")" + trend_hint(joint.final, s.data) + stop;
  const std::string found =
      all_nuisance ? "measurement bias found, not a physical effect: "
                   : (accepted.size() == 1 ? "effect found: " : "effects found: ");
  return found + names + ", " + numbers +
         " (" + values + correlation_text(joint) + ")" +
         (accepted.size() == 1 ? also_explained(d) : "") + stop;
}

int loop_cmd(Session& s)
{
  ReportInput in = s.report_input();
  const Start st = start(s, in);
  const Comparison& c0 = st.c0;
  Diagnosis d = diagnose(s.data, s.callback, st.catalogue, c0, s.o.diagnose, s.o.fixed);
  s.print(ranking_table(d));
  in.diagnosis = &d;
  if (d.verdict == Verdict::nothing_missing || d.candidates.empty())
  {
    in.verdict = to_string(d.verdict);
    in.summary = d.message + (d.verdict == Verdict::nothing_missing ? nuisance_note(st) : "");
    s.print(model_form_line(c0));
    s.write(in);
    return d.verdict == Verdict::nothing_missing ? 0 : 1;
  }
  const Effect best = d.candidates.front().effect;
  const Calibration cal = first_calibration(s, d.candidates.front(), in);
  in.stages.push_back({"calibrated", with(s.o.fixed, cal.overrides()), cal.final});
  in.calibration = &cal;
  adopt_calibration(d, c0, cal, s.o.diagnose);
  // a significant best that leaves a failing fit may be the first of several effects
  const bool more = d.verdict == Verdict::no_candidate && significant(d, s.o.diagnose) &&
                    s.o.max_effects > 1;
  if (d.verdict == Verdict::ambiguous || (d.verdict == Verdict::no_candidate && !more))
  {
    const std::string numbers =
        "chi2/dof before " + fmt(c0.chi2_per_dof()) + " after " + fmt(cal.final.chi2_per_dof());
    in.verdict = to_string(d.verdict);
    if (d.verdict == Verdict::ambiguous)
      in.summary = "ambiguous: " + best.name + " or " + d.candidates[1].effect.name +
                   " explain the residual equally well; " + numbers + " with " + best.name +
                   " calibrated";
    else
      in.summary = "no candidate explains the residual: the best, " + best.name + ", leaves " +
                   numbers + " (p = " + fmt(cal.final.p_value) + ")" +
                   trend_hint(cal.final, s.data) +
                   (significant(d, s.o.diagnose) ? budget_spent(s.o.max_effects, cal.final) : "");
    s.print(model_form_line(cal.final));
    s.write(in, {{"calibrated.prm", fragment(cal, s.o, in.verdict, s.selections)}});
    return 1;
  }
  std::vector<Effect> accepted = {best};
  Calibration joint = cal;
  std::vector<Diagnosis> further;
  const std::string stop = further_effects(s, st.catalogue, accepted, joint, further, in);
  for (const Diagnosis& f : further)
    in.further_diagnoses.push_back(&f);
  for (const Effect& e : accepted)
    in.accepted_effects.push_back(e.name);
  in.calibration = &joint;
  const bool found = joint.final.p_value >= s.o.diagnose.compare.fail_p_value;
  in.verdict = to_string(found ? Verdict::effect_found : Verdict::no_candidate);
  in.summary = accepted_summary(s, d, c0, accepted, joint, stop);
  s.print(model_form_line(joint.final));
  s.write(in, {{"calibrated.prm", fragment(joint, s.o, in.verdict, s.selections)}});
  return found ? 0 : 1;
}

/// The hypotheses to tell apart: those of --effects, else the two ranked best, at the values the
/// diagnosis fitted.
std::vector<Hypothesis> design_hypotheses(const Options& o, const Diagnosis& d)
{
  std::vector<Hypothesis> h;
  auto add = [&](const CandidateResult& c)
  { h.push_back({c.effect, c.confirmed_values, c.criterion(d.ranking)}); };
  if (o.effects.empty())
  {
    if (d.candidates.size() < 2)
      throw InputError("validate design: needs two candidate effects, the catalogue has " +
                       std::to_string(d.candidates.size()));
    add(d.candidates[0]);
    add(d.candidates[1]);
    return h;
  }
  EffectCatalogue names;
  for (const auto& c : d.candidates)
    names.push_back(c.effect);
  for (const std::string& name : o.effects)
  {
    const Effect& e = find_effect(names, name); // InputError listing the catalogue
    for (const auto& c : d.candidates)
      if (c.effect.name == e.name)
        add(c);
  }
  for (std::size_t i = 0; i < h.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (h[i].effect.name == h[j].effect.name)
        throw InputError("--effects: '" + h[i].effect.name + "' is named twice");
  return h;
}

/// The chosen grid rows in the grid file's columns, in the order chosen.
std::string proposed_csv(const Design& des, const std::vector<std::string>& variables,
                         const Options& o)
{
  std::ostringstream s;
  s << "# settings proposed by tuberflow validate design " << o.prm << " --data " << o.data
    << " --grid " << o.grid << "\n# to tell apart:";
  for (const auto& h : des.hypotheses)
    s << " " << h.effect.name;
  s << "; in the order chosen (apps/validate/README.md, \"Which settings to measure next\")\n";
  for (std::size_t i = 0; i < variables.size(); ++i)
    s << (i ? "," : "") << variables[i];
  s << "\n";
  for (const auto& p : des.proposed)
  {
    const Setting& g = des.grid[p.grid_index].setting;
    for (std::size_t i = 0; i < variables.size(); ++i)
      s << (i ? "," : "") << format_number(g.get(variables[i]));
    s << "\n";
  }
  return s.str();
}

/// The BIC (AIC) difference in the truth's favour on the present data: criterion(W) - criterion(T).
double present_gap(const Design& des, const PairGain& g)
{
  double t = 0, w = 0;
  for (const auto& h : des.hypotheses)
  {
    if (h.effect.name == g.truth)
      t = h.criterion;
    if (h.effect.name == g.rival)
      w = h.criterion;
  }
  return w - t;
}

std::string gains_text(const std::vector<PairGain>& gains)
{
  std::string t;
  for (const auto& g : gains)
    t += (t.empty() ? "" : ", ") + g.truth + " true: " + g.rival + " +" + fmt(g.gain) +
         " (noise floor " + fmt(g.noise_floor, 2) + ")";
  return t;
}

std::string design_summary(const Session& s, const Design& des, Criterion c)
{
  const std::string what = c == Criterion::bic ? "BIC" : "AIC";
  std::string names;
  for (const auto& h : des.hypotheses)
    names += (names.empty() ? "" : (&h == &des.hypotheses.back() ? " and " : ", ")) + h.effect.name;
  std::string t = "design: measure at " + std::to_string(des.proposed.size()) + " setting" +
                  (des.proposed.size() == 1 ? "" : "s") + " (" + s.o.output +
                  "/proposed_settings.csv) to tell " + names + " apart: the " + what +
                  " difference in the true one's favour would be";
  const auto& last = des.proposed.back().cumulative;
  for (std::size_t i = 0; i < last.size(); ++i)
    t += std::string(i ? "," : "") + " " + fmt(present_gap(des, last[i]) + last[i].gain) + " if " +
         last[i].truth + " is true" +
         (des.hypotheses.size() > 2 ? " (against " + last[i].rival + ")" : "") + " (now " +
         fmt(present_gap(des, last[i])) + "; model noise alone could add " +
         fmt(last[i].noise_floor, 2) + ")";
  return t;
}

int design_cmd(Session& s)
{
  // the grid is checked before the diagnosis spends its model runs
  std::vector<std::string> variables;
  const std::vector<Setting> grid = read_settings(s.o.grid, &variables);
  for (const std::string& v : s.data.variables)
    if (std::find(variables.begin(), variables.end(), v) == variables.end())
      throw InputError(s.o.grid + ": no column '" + v + "', a setting variable of the data (" +
                       s.o.data + ")");
  ReportInput in = s.report_input();
  Start st = start(s, in);
  Diagnosis d = diagnose(s.data, s.callback, st.catalogue, st.c0, s.o.diagnose, s.o.fixed);
  s.print(ranking_table(d));
  DesignOptions opt;
  opt.proposals = s.o.proposals;
  opt.compare = s.o.diagnose.compare;
  opt.noise = s.o.noise;
  // the expected data must carry the error the analysis will allow for, not synth's default
  opt.noise.sample_relative_error = opt.compare.sample_relative_error;
  const Design des =
      propose_design(s.data, s.callback, design_hypotheses(s.o, d), grid, opt, s.o.fixed);
  std::ostringstream t;
  t << "to tell apart on the present data:";
  for (const auto& h : des.hypotheses)
    t << (&h == &des.hypotheses.front() ? " " : ", ") << h.effect.name << " (d"
      << (d.ranking == Criterion::bic ? "BIC " : "AIC ") << fmt(h.criterion) << ")";
  if (des.hypotheses.size() == 2 && !d.signature_correlation.empty())
  {
    std::size_t i = 0, j = 0;
    for (std::size_t c = 0; c < d.candidates.size(); ++c)
    {
      if (d.candidates[c].effect.name == des.hypotheses[0].effect.name)
        i = c;
      if (d.candidates[c].effect.name == des.hypotheses[1].effect.name)
        j = c;
    }
    t << ", signature correlation " << fmt(d.signature_correlation[i][j], 2);
  }
  t << "\n";
  t << "grid: " << grid.size() << " settings (" << s.o.grid
    << "); proposed, in the order chosen, with the expected chi^2 rise of the wrong candidate "
       "after refitting it to all data:\n";
  for (std::size_t i = 0; i < des.proposed.size(); ++i)
    t << "  " << i + 1 << ". " << des.grid[des.proposed[i].grid_index].setting.label() << ": "
      << gains_text(des.proposed[i].cumulative) << "\n";
  s.print(t.str());
  in.diagnosis = &d;
  in.design = &des;
  in.grid_path = s.o.grid;
  in.verdict = "design";
  in.summary = design_summary(s, des, d.ranking);
  s.write(in, {{"proposed_settings.csv", proposed_csv(des, variables, s.o)}});
  return 0;
}

int synth_cmd(Options o, MPI_Comm comm, const ModelFactory& factory)
{
  std::vector<std::string> variables;
  std::vector<Setting> settings = read_settings(o.settings, &variables);
  DistributedModel model(factory, o.prm, comm, o.groups);
  resolve_text_overrides(o, model.model());
  const SelectionOptions selections = selections_of({}, o.hidden, model.model());
  const MeasurementSet data =
      synthesize(with_nuisance(without_variables(model.callback(), {o.noise.day_column}),
                               o.noise.day_column),
                 with(o.fixed, o.hidden), settings, variables,
                 o.noise);
  const std::string rep = o.noise.repetitions_column;
  std::string hidden;
  for (const auto& kv : o.hidden)
    hidden += (hidden.empty() ? "" : ", ") + kv.first + " = " + override_text(kv, selections);
  if (hidden.empty())
    hidden = "none (baseline model)";
  // the drawn day offsets are part of the hidden truth: the header records them
  std::string days;
  for (const auto& [obs, sd] : o.noise.day_offsets)
  {
    std::set<double> seen;
    for (const Setting& st : settings)
      if (st.has(o.noise.day_column))
        seen.insert(st.get(o.noise.day_column));
    for (double day : seen)
      days += (days.empty() ? "" : ", ") + obs + " on day " + format_number(day) + ": " +
              format_number(day_offset(o.noise, obs, day));
  }
  std::string real;
  for (const auto& [k, v] : o.noise.realisation_overrides)
    real += (real.empty() ? "" : ", ") + k + " = " + format_number(v);
  on_rank0(comm,
           [&]
           {
             write_measurements(
                 o.output, data,
                 {"synthetic measurements: tuberflow validate synth " + o.prm + " --settings " +
                      o.settings,
                  "hidden effect: " + hidden + (real.empty() ? "" : "; truth realisation: " + real),
                  "day offsets (relative): " + (days.empty() ? std::string("none") : days) +
                      (o.noise.outlier_fraction > 0
                           ? "; outliers: " + format_number(o.noise.outlier_fraction) +
                                 " of the samples times " + format_number(o.noise.outlier_factor)
                           : std::string()),
                  "noise: seed " + std::to_string(o.noise.seed) + ", " +
                      std::to_string(o.noise.samples_per_test) +
                      " samples per test, relative sample error " +
                      format_number(o.noise.sample_relative_error) +
                      (o.noise.independent_tests_key.empty()
                           ? ", binomial throughput over " + o.noise.tubers_column + " tubers x " +
                                 rep + " tests"
                           : ", " + rep + " independent tests per setting (each its own model run, " +
                                 o.noise.independent_tests_key + " = V + test)")});
             std::size_t rows = 0;
             for (const auto& ms : data.settings)
             {
               rows += ms.means.size();
               for (const auto& [k, v] : ms.samples)
                 rows += v.size();
             }
             std::cout << "synthetic data: " << o.output << " (" << data.settings.size()
                       << " settings, " << rows << " rows; hidden " << hidden << ")" << std::endl;
           });
  return 0;
}

/// The --realisations spec with its start value: the --set value of the key (taken out of the
/// fixed overrides, the realisations own the key) or the base case's. The key must not be a
/// candidate's parameter.
RealisationSpec realisations(Session& s, const Model& declarable)
{
  RealisationSpec spec = s.o.realisations;
  if (spec.count <= 1)
    return spec;
  for (const Effect& e : s.catalogue)
    for (const auto& p : e.parameters)
      if (p.key == spec.key)
        throw InputError(spec.origin + ": '" + spec.key + "' is a parameter of candidate '" +
                         e.name + "'; the realisation key must be a seed");
  auto it = std::find_if(s.o.fixed.begin(), s.o.fixed.end(),
                         [&](const Override& kv) { return kv.first == spec.key; });
  if (it != s.o.fixed.end())
  {
    spec.start = it->second;
    s.o.fixed.erase(std::remove_if(s.o.fixed.begin(), s.o.fixed.end(),
                                   [&](const Override& kv) { return kv.first == spec.key; }),
                    s.o.fixed.end());
  }
  else
    try
    {
      spec.start = declarable.base_value(spec.key);
    }
    catch (const InputError& e)
    {
      throw InputError(spec.origin + ": key '" + spec.key + "': " + e.what());
    }
  return spec;
}
} // namespace

const char* validate_usage()
{
  return usage_text;
}

int validate_main(const apps::Args& args, MPI_Comm comm, const ModelFactory& factory)
{
  Options o = parse(args);
  if (o.sub == "synth")
    return synth_cmd(o, comm, factory);
  Session s;
  s.comm = comm;
  MPI_Comm_rank(comm, &s.rank);
  MPI_Comm_size(comm, &s.size);
  s.data = read_measurements(o.data);
  s.model = std::make_unique<DistributedModel>(factory, o.prm, comm, o.groups);
  resolve_text_overrides(o, s.model->model());
  s.o = o;
  const Model declarable = with_nuisance_keys(s.model->model());
  s.catalogue = with_fixed_baselines(candidate_effects(o, declarable), o.fixed);
  check_catalogue(s.catalogue);
  s.selections = selections_of(s.catalogue, o.fixed, declarable);
  s.nuisance = nuisance_effect(o, declarable);
  s.realisations = realisations(s, declarable);
  // the day of a test is the measurement's, not the model's: the model never sees it
  s.callback = with_nuisance(
      with_realisations(without_variables(s.model->callback(), {o.noise.day_column}),
                        s.realisations),
      o.noise.day_column);
  if (o.sub == "compare")
    return compare_cmd(s);
  if (o.sub == "diagnose")
    return diagnose_cmd(s);
  if (o.sub == "calibrate")
    return calibrate_cmd(s);
  if (o.sub == "design")
    return design_cmd(s);
  return loop_cmd(s);
}
} // namespace tuberflow::validate
