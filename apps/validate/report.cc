#include "report.h"

#include "plot_script.h" // generated from plot_report.py by CMake
#include "statistics.h"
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
Json overrides_json(const Overrides& o)
{
  Json j = Json::array();
  for (const auto& [k, v] : o)
    j.push(Json::object().set("key", k).set("value", v));
  return j;
}

Json comparison_summary(const Comparison& c)
{
  Json obs = Json::array();
  for (const auto& o : c.observables)
    obs.push(Json::object()
                 .set("name", o.observable)
                 .set("kind", to_string(o.kind))
                 .set("chi2", o.chi2)
                 .set("terms", o.terms)
                 .set("chi2_per_term", o.chi2 / static_cast<double>(o.terms))
                 .set("p_value", o.p_value));
  return Json::object()
      .set("chi2", c.chi2)
      .set("terms", c.terms)
      .set("fitted_parameters", c.fitted_parameters)
      .set("dof", c.dof())
      .set("chi2_per_dof", c.chi2_per_dof())
      .set("p_value", c.p_value)
      .set("passes", c.passes)
      .set("observables", obs);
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
    res.push(Json::object()
                 .set("setting", r.setting)
                 .set("observable", r.observable)
                 .set("statistic", to_string(r.statistic))
                 .set("measured", r.measured)
                 .set("measured_sigma", r.measured_sigma)
                 .set("simulated", r.simulated)
                 .set("simulated_sigma", r.simulated_sigma)
                 .set("sigma", r.sigma)
                 .set("r", r.r));
  j.set("residuals", res);
  Json dist = Json::array();
  for (const auto& d : c.distributions)
    dist.push(Json::object()
                  .set("setting", d.setting)
                  .set("observable", d.observable)
                  .set("n_measured", d.n_measured)
                  .set("n_simulated", d.n_simulated)
                  .set("mean_measured", d.mean_measured)
                  .set("std_measured", d.std_measured)
                  .set("mean_simulated", d.mean_simulated)
                  .set("std_simulated", d.std_simulated)
                  .set("ks_d", d.ks_d)
                  .set("ks_p", d.ks_p)
                  .set("w1", d.w1)
                  .set("measured", d.measured)
                  .set("simulated", d.simulated));
  j.set("distributions", dist);
  Json flags = Json::array();
  for (const auto& f : c.flags)
    flags.push(Json::object()
                   .set("setting", f.setting)
                   .set("label", data.settings.at(f.setting).setting.label())
                   .set("observable", f.observable)
                   .set("reason", f.reason));
  j.set("flagged", flags);
  Json trends = Json::array();
  for (const auto& t : residual_trends(c, data))
    trends.push(Json::object()
                    .set("observable", t.observable)
                    .set("statistic", to_string(t.statistic))
                    .set("variable", t.variable)
                    .set("correlation", t.correlation)
                    .set("points", t.points));
  j.set("residual_trends", trends);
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
      params.push(Json::object()
                      .set("key", p.key)
                      .set("baseline", p.baseline)
                      .set("lower", p.lower)
                      .set("upper", p.upper)
                      .set("probe_step", p.probe_step)
                      .set("linear_value", c.linear_values[j])
                      .set("confirmed_value", c.confirmed_values[j]));
    }
    Json sig = Json::array(), resp = Json::array();
    for (const auto& col : c.signature)
      sig.push(Json(col));
    for (const auto& col : c.response)
      resp.push(Json(col));
    cands.push(Json::object()
                   .set("rank", rank++)
                   .set("name", c.effect.name)
                   .set("description", c.effect.description)
                   .set("k", c.k)
                   .set("parameters", params)
                   .set("linear_chi2", c.linear_chi2)
                   .set("linear_explained_share", c.linear_explained_share)
                   .set("linear_delta_aic", c.linear_delta_aic)
                   .set("linear_delta_bic", c.linear_delta_bic)
                   .set("confirmed_chi2", c.confirmed_chi2)
                   .set("confirmed_dof", c.confirmed.dof())
                   .set("confirmed_chi2_per_dof", c.confirmed.chi2_per_dof())
                   .set("confirmed_p_value", c.confirmed_p_value)
                   .set("explained_share", c.explained_share)
                   .set("delta_aic", c.delta_aic)
                   .set("delta_bic", c.delta_bic)
                   .set("explains", c.explains)
                   .set("confirm_runs", c.confirm_runs)
                   .set("model_runs", c.model_runs)
                   .set("confirmed", comparison_summary(c.confirmed))
                   .set("signature", sig)
                   .set("response", resp));
  }
  return Json::object()
      .set("verdict", to_string(d.verdict))
      .set("message", d.message)
      .set("ranking", d.ranking == Criterion::bic ? "bic" : "aic")
      .set("baseline_chi2", d.baseline.chi2)
      .set("terms", d.baseline.terms)
      .set("model_runs", d.model_runs)
      .set("candidates", cands);
}

Json to_json(const Calibration& c)
{
  Json params = Json::array();
  for (const auto& p : c.parameters)
    params.push(Json::object()
                    .set("key", p.key)
                    .set("initial", p.initial)
                    .set("value", p.value)
                    .set("standard_error", p.standard_error)
                    .set("lower", p.lower)
                    .set("upper", p.upper)
                    .set("at_bound", p.at_bound));
  Json cov = Json::array();
  for (const auto& row : c.covariance)
    cov.push(Json(row));
  Json hist = Json::array();
  for (const auto& h : c.history)
    hist.push(Json::object()
                  .set("iteration", h.iteration)
                  .set("chi2", h.chi2)
                  .set("lambda", h.lambda)
                  .set("values", Json(h.values))
                  .set("model_runs", h.model_runs));
  return Json::object()
      .set("effect", c.effect)
      .set("method", to_string(c.method))
      .set("converged", c.converged)
      .set("stop_reason", c.stop_reason)
      .set("chi2", c.final.chi2)
      .set("dof", c.final.dof())
      .set("chi2_per_dof", c.final.chi2_per_dof())
      .set("p_value", c.final.p_value)
      .set("initial_chi2", c.initial.chi2)
      .set("error_scale", c.error_scale)
      .set("parameters", params)
      .set("covariance", cov)
      .set("history", hist)
      .set("model_runs", c.model_runs);
}

Json report_json(const ReportInput& in)
{
  const MeasurementSet& data = *in.data;
  const CompareOptions& co = in.options.compare;
  Json thresholds = Json::object()
                        .set("residual_threshold", co.residual_threshold)
                        .set("ks_p_threshold", co.ks_p_threshold)
                        .set("pass_p_value", co.pass_p_value)
                        .set("fail_p_value", co.fail_p_value)
                        .set("sample_relative_error", co.sample_relative_error)
                        .set("compare_sample_std", co.compare_sample_std)
                        .set("significant_delta_bic", in.options.significant_delta_bic)
                        .set("ambiguity_delta_bic", in.options.ambiguity_delta_bic);
  Json settings = Json::array();
  for (std::size_t i = 0; i < data.settings.size(); ++i)
  {
    Json values = Json::object();
    for (const auto& v : data.variables)
      values.set(v, data.settings[i].setting.get(v));
    settings.push(Json::object()
                      .set("index", i)
                      .set("label", data.settings[i].setting.label())
                      .set("line", data.settings[i].line)
                      .set("values", values));
  }
  Json observables = Json::array();
  for (const auto& [name, kind] : data.observables)
    observables.push(Json::object().set("name", name).set("kind", to_string(kind)));
  Json stages = Json::array(), history = Json::array();
  for (const auto& s : in.stages)
  {
    stages.push(Json::object()
                    .set("name", s.name)
                    .set("overrides", overrides_json(s.overrides))
                    .set("comparison", to_json(s.comparison, data)));
    history.push(
        Json::object()
            .set("stage", s.name)
            .set("chi2", s.comparison.chi2)
            .set("terms", s.comparison.terms)
            .set("fitted_parameters", s.comparison.fitted_parameters)
            .set("dof", s.comparison.dof())
            .set("chi2_per_dof", s.comparison.chi2_per_dof())
            .set("p_value", s.comparison.p_value)
            .set("chi2_per_dof_at_pass_p",
                 stats::chi2_critical(co.pass_p_value, s.comparison.dof()) / s.comparison.dof())
            .set("chi2_per_dof_at_fail_p",
                 stats::chi2_critical(co.fail_p_value, s.comparison.dof()) / s.comparison.dof()));
  }
  Json j = Json::object()
               .set("schema", "tuberflow-validation-report/1")
               .set("command", in.command)
               .set("data", in.data_path)
               .set("model", in.model_path)
               .set("fixed_overrides", overrides_json(in.fixed))
               .set("ranks", in.ranks)
               .set("groups", in.groups)
               .set("model_runs", in.model_runs)
               .set("verdict", in.verdict)
               .set("summary", in.summary)
               .set("thresholds", thresholds)
               .set("setting_variables", Json(data.variables))
               .set("observables", observables)
               .set("settings", settings)
               .set("stages", stages)
               .set("error_history", history);
  j.set("diagnosis", in.diagnosis ? to_json(*in.diagnosis) : Json());
  j.set("calibration", in.calibration ? to_json(*in.calibration) : Json());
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
    write_file(staging / "report.json", report.dump() + "\n");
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
