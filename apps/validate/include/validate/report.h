#pragma once
// The validation report: DIR/report.json with every number, and DIR/report.html (self-contained,
// PNG plots embedded) made from it by plot_report.py (matplotlib). Everything is written into a
// staging directory inside DIR first and renamed into place only when all files exist, so an
// error (e.g. plotting fails) leaves no half-finished report.
#include "validate/calibrate.h"
#include "validate/compare.h"
#include "validate/design.h"
#include "validate/diagnose.h"
#include "validate/realisations.h"
#include "validate/validation.h"
#include "util/json.h"

#include <map>
#include <string>
#include <vector>

namespace tuberflow::validate
{
using Json = util::Json;

/// One entry of the error history: the model with some overrides, compared.
struct Stage
{
  std::string name; ///< "baseline", "+rolling_resistance (probe)", "calibrated"
  Overrides overrides;
  Comparison comparison;
};

struct ReportInput
{
  std::string command, data_path, model_path;
  const MeasurementSet* data = nullptr;
  DiagnoseOptions options;   ///< thresholds (its compare member for compare-only runs)
  Overrides fixed;           ///< --set overrides of every run
  SelectionOptions selections; ///< selection keys among the overrides (written with their text)
  const EffectCatalogue* catalogue = nullptr; ///< the candidates (diagnose, calibrate, loop)
  std::vector<Stage> stages; ///< in order; the error history
  const Diagnosis* diagnosis = nullptr;
  /// loop: the diagnoses after the first effect was accepted (against the calibrated model)
  std::vector<const Diagnosis*> further_diagnoses;
  std::vector<std::string> accepted_effects; ///< loop: in order of acceptance
  const Calibration* calibration = nullptr;
  const Design* design = nullptr; ///< design: the proposal
  std::string grid_path;          ///< design: the grid file
  RealisationSpec realisations;   ///< model runs per evaluation (--realisations)
  std::string verdict, summary;
  int model_runs = 0, ranks = 1, groups = 1;
};

Json to_json(const Comparison& c, const MeasurementSet& data);
Json to_json(const Diagnosis& d);
Json to_json(const Calibration& c);
Json to_json(const Design& d);
Json report_json(const ReportInput& in);

struct ReportFiles
{
  bool plots = true;
  std::string python = "/usr/bin/python3";  ///< needs matplotlib (Debian python3-matplotlib)
  std::string plot_script;                  ///< empty: the copy built into the library
  std::map<std::string, std::string> extra; ///< more files for DIR: name -> content
};

/// Writes DIR/report.json, with plots DIR/report.html and DIR/*.png, and the extra files.
/// Throws std::runtime_error (nothing new in DIR) when writing or plotting fails.
void write_report(const std::string& dir, const Json& report, const ReportFiles& files);

/// The plotting script built into the library (apps/validate/plot_report.py).
const char* builtin_plot_script();
} // namespace tuberflow::validate
