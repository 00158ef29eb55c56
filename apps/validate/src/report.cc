#include "validate/report.h"

#include "plot_script.h" // generated from plot_report.py by CMake
#include "validate/statistics.h"
#include "util/process.h"
#include "util/text.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

extern char** environ;

namespace tuberflow::validate
{
namespace fs = std::filesystem;

namespace
{
/// Numbers with the non-finite ones (an infinite detectable change, an undefined correlation)
/// as JSON null.
Json finite_or_null(const std::vector<double>& v)
{
  Json a = Json::array();
  for (double x : v)
    a.push_back(std::isfinite(x) ? Json(x) : Json());
  return a;
}

Json correlation_json(const std::vector<std::vector<double>>& r)
{
  Json m = Json::array();
  for (const auto& row : r)
    m.push_back(finite_or_null(row));
  return m;
}

/// The candidates as the run used them: where each was declared, its parameters' baselines and
/// ranges (a reader of the report can repeat the diagnosis without the catalogue file).
Json catalogue_json(const EffectCatalogue& catalogue)
{
  Json effects = Json::array();
  for (const Effect& e : catalogue)
  {
    Json parameters = Json::array();
    for (const EffectParameter& p : e.parameters)
      parameters.push_back(Json{{"key", p.key}, {"baseline", p.baseline}, {"lower", p.lower}, {"upper", p.upper}, {"probe_step", p.probe_step}});
    effects.push_back(Json{{"name", e.name}, {"description", e.description}, {"origin", e.origin.empty() ? std::string("built into the model") : e.origin}, {"parameters", parameters}});
  }
  return effects;
}

/// Each override as key and value; a selection key's also as the option's name ("text").
Json overrides_json(const Overrides& o, const SelectionOptions& selections)
{
  Json j = Json::array();
  for (const auto& kv : o)
  {
    Json e{{"key", kv.first}, {"value", kv.second}};
    if (selections.count(kv.first))
      e["text"] = override_text(kv, selections);
    j.push_back(e);
  }
  return j;
}

Json comparison_summary(const Comparison& c)
{
  Json obs = Json::array();
  for (const auto& o : c.observables)
    obs.push_back(Json{{"name", o.observable}, {"kind", to_string(o.kind)}, {"chi2", o.chi2}, {"terms", o.terms}, {"chi2_per_term", o.chi2 / static_cast<double>(o.terms)}, {"p_value", o.p_value}});
  return Json{{"chi2", c.chi2}, {"terms", c.terms}, {"fitted_parameters", c.fitted_parameters}, {"dof", c.dof()}, {"chi2_per_dof", c.chi2_per_dof()}, {"p_value", c.p_value}, {"passes", c.passes}, {"observables", obs}};
}

void write_file(const fs::path& p, const std::string& text)
{
  std::ofstream out(p, std::ios::binary);
  if (!(out << text) || !out.flush())
    throw std::runtime_error("cannot write " + p.string());
}

} // namespace

const char* builtin_plot_script()
{
  return plot_report_script;
}

Json to_json(const Comparison& c, const MeasurementSet& data)
{
  Json j = comparison_summary(c);
  Json res = Json::array();
  for (const auto& r : c.residuals)
    res.push_back(Json{{"setting", r.setting}, {"observable", r.observable}, {"statistic", to_string(r.statistic)}, {"measured", r.measured}, {"measured_sigma", r.measured_sigma}, {"simulated", r.simulated}, {"simulated_sigma", r.simulated_sigma}, {"sigma", r.sigma}, {"r", r.r}});
  j["residuals"] = res;
  Json dist = Json::array();
  for (const auto& d : c.distributions)
    dist.push_back(Json{{"setting", d.setting}, {"observable", d.observable}, {"n_measured", d.n_measured}, {"n_simulated", d.n_simulated}, {"mean_measured", d.mean_measured}, {"std_measured", d.std_measured}, {"mean_simulated", d.mean_simulated}, {"std_simulated", d.std_simulated}, {"ks_d", d.ks_d}, {"ks_p", d.ks_p}, {"w1", d.w1}, {"measured", d.measured}, {"simulated", d.simulated}});
  j["distributions"] = dist;
  Json flags = Json::array();
  for (const auto& f : c.flags)
    flags.push_back(Json{{"setting", f.setting}, {"label", data.settings.at(f.setting).setting.label()}, {"observable", f.observable}, {"reason", f.reason}});
  j["flagged"] = flags;
  Json trends = Json::array();
  for (const auto& t : residual_trends(c, data))
    trends.push_back(Json{{"observable", t.observable}, {"statistic", to_string(t.statistic)}, {"variable", t.variable}, {"correlation", t.correlation}, {"points", t.points}});
  j["residual_trends"] = trends;
  Json budget = Json::array();
  for (const auto& b : error_budget(c))
    budget.push_back(Json{{"observable", b.observable}, {"statistic", to_string(b.statistic)}, {"terms", b.terms}, {"rms_measured_sigma", b.rms_measured_sigma}, {"rms_simulated_sigma", b.rms_simulated_sigma}, {"model_share", b.model_share}});
  j["error_budget"] = budget;
  Json form = Json::array();
  for (const auto& e : model_form_error(c))
    form.push_back(Json{{"observable", e.observable}, {"statistic", to_string(e.statistic)}, {"terms", e.terms}, {"chi2", e.chi2}, {"delta", e.delta}, {"lower", e.lower}, {"upper", e.upper}, {"below_chance", e.below_chance}, {"level", 0.95}});
  j["model_form_error"] = form;
  return j;
}

Json to_json(const Diagnosis& d)
{
  Json cands = Json::array();
  int rank = 1;
  for (const auto& c : d.candidates)
  {
    Json params = Json::array();
    for (std::size_t j = 0; j < c.effect.parameters.size(); ++j)
    {
      const auto& p = c.effect.parameters[j];
      Json q{{"key", p.key}, {"baseline", p.baseline}, {"lower", p.lower}, {"upper", p.upper}, {"probe_step", p.probe_step}, {"linear_value", c.linear_values[j]}, {"confirmed_value", c.confirmed_values[j]}};
      if (p.is_selection()) // a switch: option numbers, and their names
      {
        std::vector<std::string> tried;
        for (double a : p.alternatives)
          tried.push_back(p.value_text(a));
        q["options"] = p.options;
        q["choices"] = tried;
        q["baseline_choice"] = p.value_text(p.baseline);
        q["confirmed_choice"] = p.value_text(c.confirmed_values[j]);
      }
      params.push_back(q);
    }
    Json sig = Json::array(), resp = Json::array();
    for (const auto& col : c.signature)
      sig.push_back(Json(col));
    for (const auto& col : c.response)
      resp.push_back(Json(col));
    cands.push_back(Json{{"rank", rank++}, {"name", c.effect.name}, {"description", c.effect.description}, {"k", c.k}, {"parameters", params}, {"linear_chi2", c.linear_chi2}, {"linear_explained_share", c.linear_explained_share}, {"linear_delta_aic", c.linear_delta_aic}, {"linear_delta_bic", c.linear_delta_bic}, {"confirmed_chi2", c.confirmed_chi2}, {"confirmed_dof", c.confirmed.dof()}, {"confirmed_chi2_per_dof", c.confirmed.chi2_per_dof()}, {"confirmed_p_value", c.confirmed_p_value}, {"explained_share", c.explained_share}, {"delta_aic", c.delta_aic}, {"delta_bic", c.delta_bic}, {"explains", c.explains}, {"detectable_change", finite_or_null(c.detectable_change)}, {"signature_noise", finite_or_null(c.signature_noise)}, {"probe_unresolved", c.probe_unresolved}, {"switch", c.effect.is_switch()}, {"switch_shift", c.switch_shift}, {"switch_detectable", c.switch_detectable}, {"signature_dropped_terms", c.signature_dropped_terms}, {"confirm_runs", c.confirm_runs}, {"model_runs", c.model_runs}, {"confirmed", comparison_summary(c.confirmed)}, {"signature", sig}, {"response", resp}});
  }
  Json failed = Json::array();
  for (const FailedCandidate& f : d.failed)
    failed.push_back(Json{{"name", f.effect.name}, {"error", f.error}});
  Json corr = Json::array();
  for (const auto& row : d.signature_correlation)
    corr.push_back(Json(row));
  return Json{{"verdict", to_string(d.verdict)}, {"message", d.message}, {"ranking", d.ranking == Criterion::bic ? "bic" : "aic"}, {"baseline_chi2", d.baseline.chi2}, {"terms", d.baseline.terms}, {"model_runs", d.model_runs}, {"candidates", cands}, {"failed_candidates", failed}, {"signature_correlation", corr}};
}

Json to_json(const Calibration& c)
{
  Json params = Json::array();
  for (const auto& p : c.parameters)
  {
    Json q{{"key", p.key}, {"initial", p.initial}, {"value", p.value}, {"standard_error", p.standard_error}, {"lower", p.lower}, {"upper", p.upper}, {"at_bound", p.at_bound}};
    if (!p.options.empty()) // a held choice
      q["choice"] = p.value_text();
    params.push_back(q);
  }
  Json cov = Json::array();
  for (const auto& row : c.covariance)
    cov.push_back(Json(row));
  Json hist = Json::array();
  for (const auto& h : c.history)
    hist.push_back(Json{{"iteration", h.iteration}, {"chi2", h.chi2}, {"lambda", h.lambda}, {"values", Json(h.values)}, {"model_runs", h.model_runs}});
  return Json{{"effect", c.effect}, {"method", to_string(c.method)}, {"converged", c.converged}, {"stop_reason", c.stop_reason}, {"chi2", c.final.chi2}, {"dof", c.final.dof()}, {"chi2_per_dof", c.final.chi2_per_dof()}, {"p_value", c.final.p_value}, {"initial_chi2", c.initial.chi2}, {"error_scale", c.error_scale}, {"parameters", params}, {"covariance", cov}, {"correlation", correlation_json(c.correlation())}, {"history", hist}, {"model_runs", c.model_runs}};
}

namespace
{
Json gains_json(const std::vector<PairGain>& gains)
{
  Json a = Json::array();
  for (const auto& g : gains)
    a.push_back(Json{{"truth", g.truth}, {"rival", g.rival}, {"gain", g.gain}, {"noise_floor", g.noise_floor}});
  return a;
}

Json setting_json(const Setting& s)
{
  Json v = Json::object();
  for (const auto& [k, x] : s.variables)
    v[k] = x;
  return v;
}
} // namespace

Json to_json(const Design& d)
{
  Json hyp = Json::array(), grid = Json::array(), proposed = Json::array();
  for (const auto& h : d.hypotheses)
    hyp.push_back(Json{{"effect", h.effect.name}, {"values", Json(h.values)}, {"criterion", h.criterion}});
  for (const auto& g : d.grid)
    grid.push_back(Json{{"line", g.line}, {"label", g.setting.label()}, {"values", setting_json(g.setting)}, {"gain_alone", gains_json(g.alone)}, {"worst_gain_alone", g.worst_gain_alone}});
  for (const auto& p : d.proposed)
    proposed.push_back(Json{{"grid_index", p.grid_index}, {"label", d.grid[p.grid_index].setting.label()}, {"cumulative_gain", gains_json(p.cumulative)}, {"worst_gain", p.worst_gain}});
  return Json{{"hypotheses", hyp}, {"grid", grid}, {"proposed", proposed}, {"model_runs", d.model_runs}};
}

Json report_json(const ReportInput& in)
{
  const MeasurementSet& data = *in.data;
  const CompareOptions& co = in.options.compare;
  Json thresholds = Json{{"residual_threshold", co.residual_threshold}, {"ks_p_threshold", co.ks_p_threshold}, {"pass_p_value", co.pass_p_value}, {"fail_p_value", co.fail_p_value}, {"sample_relative_error", co.sample_relative_error}, {"compare_sample_std", co.compare_sample_std}, {"robust_samples", co.robust_samples}, {"significant_delta_bic", in.options.significant_delta_bic}, {"ambiguity_delta_bic", in.options.ambiguity_delta_bic}, {"power", in.options.power}};
  Json settings = Json::array();
  for (std::size_t i = 0; i < data.settings.size(); ++i)
  {
    Json values = Json::object();
    for (const auto& v : data.variables)
      values[v] = data.settings[i].setting.get(v);
    settings.push_back(Json{{"index", i}, {"label", data.settings[i].setting.label()}, {"line", data.settings[i].line}, {"values", values}});
  }
  Json observables = Json::array();
  for (const auto& [name, kind] : data.observables)
    observables.push_back(Json{{"name", name}, {"kind", to_string(kind)}});
  Json stages = Json::array(), history = Json::array();
  for (const auto& s : in.stages)
  {
    stages.push_back(Json{{"name", s.name}, {"overrides", overrides_json(s.overrides, in.selections)}, {"comparison", to_json(s.comparison, data)}});
    history.push_back(
        Json{{"stage", s.name}, {"chi2", s.comparison.chi2}, {"terms", s.comparison.terms}, {"fitted_parameters", s.comparison.fitted_parameters}, {"dof", s.comparison.dof()}, {"chi2_per_dof", s.comparison.chi2_per_dof()}, {"p_value", s.comparison.p_value}, {"chi2_per_dof_at_pass_p", stats::chi2_critical(co.pass_p_value, s.comparison.dof()) / s.comparison.dof()}, {"chi2_per_dof_at_fail_p", stats::chi2_critical(co.fail_p_value, s.comparison.dof()) / s.comparison.dof()}});
  }
  Json j = Json{{"schema", "tuberflow-validation-report/1"}, {"command", in.command}, {"data", in.data_path}, {"model", in.model_path}, {"fixed_overrides", overrides_json(in.fixed, in.selections)}, {"ranks", in.ranks}, {"groups", in.groups}, {"model_runs", in.model_runs}, {"verdict", in.verdict}, {"summary", in.summary}, {"thresholds", thresholds}, {"setting_variables", Json(data.variables)}, {"observables", observables}, {"settings", settings}, {"stages", stages}, {"error_history", history}};
  j["catalogue"] = in.catalogue ? catalogue_json(*in.catalogue) : Json::array();
  j["diagnosis"] = in.diagnosis ? to_json(*in.diagnosis) : Json();
  Json further = Json::array();
  for (const Diagnosis* d : in.further_diagnoses)
    further.push_back(to_json(*d));
  j["further_diagnoses"] = further;
  j["accepted_effects"] = Json(in.accepted_effects);
  j["calibration"] = in.calibration ? to_json(*in.calibration) : Json();
  j["design"] = in.design ? to_json(*in.design) : Json();
  j["realisations"] = Json{{"count", in.realisations.count},
                           {"key", in.realisations.key},
                           {"start", in.realisations.start},
                           {"step", in.realisations.step}};
  if (in.design)
    j["design"]["grid_file"] = in.grid_path;
  return j;
}

void write_report(const std::string& dir, const Json& report, const ReportFiles& files)
{
  static std::atomic<int> counter{0};
  const fs::path out(dir);
  std::error_code ec;
  const bool existed = fs::exists(out);
  fs::create_directories(out, ec);
  if (ec)
    throw std::runtime_error("cannot create the report directory " + dir + ": " + ec.message());
  const fs::path staging =
      out / (".staging-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec)
    throw std::runtime_error("cannot create " + staging.string() + ": " + ec.message());
  try
  {
    write_file(staging / "report.json", util::json_text(report) + "\n");
    for (const auto& [name, text] : files.extra)
      write_file(staging / name, text);
    if (files.plots)
    {
      std::string script = files.plot_script;
      if (script.empty())
      {
        script = (staging / "plot_report.py").string();
        write_file(script, builtin_plot_script());
      }
      const int status = util::run_process({files.python, script, (staging / "report.json").string()});
      if (status != 0)
        throw std::runtime_error("plotting failed (" + files.python + " " + script +
                                 " exited with " + std::to_string(status) +
                                 "); it needs matplotlib (Debian: python3-matplotlib at "
                                 "/usr/bin/python3; choose another "
                                 "interpreter with --python), or skip the plots with --no-plots");
      fs::remove(staging / "plot_report.py", ec);
      if (!fs::exists(staging / "report.html"))
        throw std::runtime_error("plotting wrote no report.html");
    }
    // report.json last: its presence marks a complete report
    std::vector<fs::path> names;
    for (const auto& e : fs::directory_iterator(staging))
      if (e.path().filename() != "report.json")
        names.push_back(e.path().filename());
    names.push_back("report.json");
    for (const auto& n : names)
    {
      fs::rename(staging / n, out / n, ec);
      if (ec)
        throw std::runtime_error("cannot move " + (staging / n).string() + " to " + dir + ": " +
                                 ec.message());
    }
    fs::remove_all(staging, ec);
  }
  catch (...)
  {
    fs::remove_all(staging, ec);
    if (!existed && fs::is_empty(out, ec))
      fs::remove(out, ec); // leave no trace of a failed report
    throw;
  }
}
} // namespace tuberflow::validate
