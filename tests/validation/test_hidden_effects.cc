// The workflow on synthetic Paper 1 data from the analytic model (apps/validate/README.md): with a hidden
// effect the baseline fails, the diagnosis ranks the hidden effect first, the calibration brings
// chi^2/dof to the noise level and recovers the hidden parameter within its uncertainty; without
// one nothing is reported missing; with an effect the catalogue lacks, no candidate is named.
#include "validate/calibrate.h"
#include "validate/catalogue_file.h"
#include "validate/compare.h"
#include "validate/diagnose.h"
#include "test_helpers.h"

#include <cmath>
#include <iostream>

using namespace tuberflow::validate;
using namespace tuberflow::validate::test;

namespace
{
/// Acceptance of the calibrated model: chi^2/dof at the noise level.
constexpr double max_calibrated_chi2_per_dof = 1.5;
/// Recovery of a hidden parameter: within this many estimated standard errors ...
constexpr double max_recovery_sigmas = 2.0;
/// ... and within this fraction of its value.
constexpr double max_recovery_fraction = 0.2;

struct Outcome
{
  Comparison baseline;
  Diagnosis diagnosis;
  Calibration calibration;
};

ModelCallback baseline_model()
{
  const auto base = analytic::default_parameters();
  return [base](const std::vector<Setting>& s, const Overrides& o)
  { return analytic::evaluate(base, s, o); };
}

DiagnoseOptions options()
{
  DiagnoseOptions o;
  o.compare.sample_relative_error = video_error;
  return o;
}

Outcome run_workflow(const MeasurementSet& data,
                     const EffectCatalogue& catalogue = analytic::catalogue())
{
  const ModelCallback model = baseline_model();
  const DiagnoseOptions opt = options();
  Outcome out;
  out.baseline = compare(data, model(data.setting_list(), {}), opt.compare);
  out.diagnosis = diagnose(data, model, catalogue, out.baseline, opt);
  std::cout << "baseline chi2 = " << out.baseline.chi2 << " / " << out.baseline.terms
            << " terms (chi2/dof " << out.baseline.chi2_per_dof()
            << ", p = " << out.baseline.p_value << ")\n";
  for (const auto& c : out.diagnosis.candidates)
  {
    std::cout << "  " << c.effect.name << ": linear chi2 " << c.linear_chi2 << ", confirmed "
              << c.confirmed_chi2 << " (chi2/dof " << c.confirmed.chi2_per_dof()
              << ", p = " << c.confirmed_p_value << ") dBIC " << c.delta_bic << " share "
              << c.explained_share << " at";
    for (double v : c.confirmed_values)
      std::cout << " " << v;
    std::cout << " runs " << c.model_runs << "\n";
  }
  std::cout << "verdict: " << out.diagnosis.message << "\n";
  if (!out.diagnosis.candidates.empty())
  {
    CalibrateOptions co;
    co.compare = opt.compare;
    const auto& best = out.diagnosis.candidates.front();
    out.calibration = calibrate(data, model, best.effect, best.confirmed_values, co);
    std::cout << "calibrated " << best.effect.name << ": chi2/dof "
              << out.calibration.final.chi2_per_dof() << " (p = " << out.calibration.final.p_value
              << "), " << out.calibration.stop_reason << ", " << out.calibration.model_runs
              << " runs:";
    for (const auto& p : out.calibration.parameters)
      std::cout << " " << p.key << " = " << p.value << " +- " << p.standard_error;
    std::cout << "\n";
  }
  return out;
}

void expect_found(const Outcome& out, const std::string& effect, const std::vector<double>& hidden)
{
  EXPECT_LT(out.baseline.p_value, options().compare.fail_p_value) << "the baseline should fail";
  EXPECT_FALSE(out.baseline.passes);
  ASSERT_FALSE(out.diagnosis.candidates.empty());
  EXPECT_EQ(out.diagnosis.verdict, Verdict::effect_found) << out.diagnosis.message;
  EXPECT_EQ(out.diagnosis.candidates.front().effect.name, effect);
  const Calibration& cal = out.calibration;
  EXPECT_TRUE(cal.converged) << cal.stop_reason;
  EXPECT_LE(cal.final.chi2_per_dof(), max_calibrated_chi2_per_dof);
  ASSERT_EQ(cal.parameters.size(), hidden.size());
  for (std::size_t j = 0; j < hidden.size(); ++j)
  {
    const auto& p = cal.parameters[j];
    EXPECT_LE(std::abs(p.value - hidden[j]), max_recovery_sigmas * p.standard_error) << p.key;
    EXPECT_LE(std::abs(p.value - hidden[j]), max_recovery_fraction * std::abs(hidden[j])) << p.key;
  }
}
} // namespace

TEST(ValidationHiddenEffect, RollingResistanceIsFoundAndRecovered)
{
  const double hidden = 0.055; // Paper 1, Table 1: c_RR (steel) = 0.055
  const Outcome out = run_workflow(synthetic_data({{analytic::rolling_key, hidden}}, 11));
  expect_found(out, "rolling_resistance", {hidden});
}

TEST(ValidationHiddenEffect, VelocityDependentRestitutionIsFoundAndRecovered)
{
  const double hidden = 0.05;
  const Outcome out = run_workflow(synthetic_data({{analytic::restitution_key, hidden}}, 12));
  expect_found(out, "velocity_dependent_restitution", {hidden});
}

TEST(ValidationHiddenEffect, MassSpreadIsFoundAndRecovered)
{
  const double hidden = 0.25; // Paper 1, Table 1: sigma_m / mu_m = 30.0 / 119.9
  const Outcome out = run_workflow(synthetic_data({{analytic::spread_key, hidden}}, 13));
  expect_found(out, "mass_spread", {hidden});
}

TEST(ValidationHiddenEffect, TwoParameterBeltComplianceIsFoundAndRecovered)
{
  const std::vector<double> hidden = {0.4, 0.3};
  const Outcome out = run_workflow(synthetic_data(
      {{analytic::compliance_key, hidden[0]}, {analytic::damping_key, hidden[1]}}, 14));
  expect_found(out, "belt_compliance", hidden);
}

TEST(ValidationNull, BaselineDataNothingMissing)
{
  const Outcome out = run_workflow(synthetic_data({}, 15));
  EXPECT_TRUE(out.baseline.passes) << "p = " << out.baseline.p_value;
  EXPECT_EQ(out.diagnosis.verdict, Verdict::nothing_missing) << out.diagnosis.message;
}

TEST(ValidationOutOfCatalogue, CrowdingIsNotAttributedToACandidate)
{
  const Outcome out = run_workflow(synthetic_data({{analytic::crowding_key, 0.5}}, 16));
  EXPECT_LT(out.baseline.p_value, options().compare.fail_p_value);
  EXPECT_EQ(out.diagnosis.verdict, Verdict::no_candidate) << out.diagnosis.message;
  EXPECT_NE(out.diagnosis.message.find("no candidate explains the residual"), std::string::npos);
  // even the calibrated best candidate leaves a significant residual
  EXPECT_LT(out.calibration.final.p_value, options().compare.fail_p_value);
}

// The same data, with crowding declared as a candidate the way a user adds one without
// rebuilding (validate --candidate; catalogue_file.h): now it is found and recovered.
TEST(ValidationDeclaredCandidate, CrowdingDeclaredOnTheCommandLineIsFoundAndRecovered)
{
  const double hidden = 0.5;
  const Model model = analytic::make_model(std::string(TUBERFLOW_VALIDATION_TEST_DATA) + "/analytic.prm");
  EffectCatalogue catalogue = analytic::catalogue();
  for (Effect& e : resolve({parse_candidate("crowding," + analytic::crowding_key + ",-1,2,0.1")}, model))
    catalogue.push_back(std::move(e));
  ASSERT_EQ(catalogue.back().parameters.front().baseline, 0.0) << "analytic.prm leaves crowding off";
  const Outcome out = run_workflow(synthetic_data({{analytic::crowding_key, hidden}}, 16), catalogue);
  expect_found(out, "crowding", {hidden});
}

namespace
{
/// The share of fresh data sets (measurement noise and model realisation drawn anew) with a
/// hidden rolling resistance `hidden` on which the baseline fails the chi^2 test.
double baseline_failure_rate(double hidden, int trials)
{
  const ModelCallback model = baseline_model();
  const DiagnoseOptions opt = options();
  std::vector<std::string> variables;
  const auto settings = paper1_settings(&variables);
  const auto base = analytic::default_parameters();
  int failed = 0;
  for (int t = 0; t < trials; ++t)
  {
    NoiseSpec noise;
    noise.seed = 500 + t;
    noise.sample_relative_error = video_error;
    noise.realisation_overrides = {{analytic::seed_key, 2000.0 + t}};
    const MeasurementSet data = synthesize([&](const std::vector<Setting>& s, const Overrides& o)
                                           { return analytic::evaluate(base, s, o); },
                                           {{analytic::rolling_key, hidden}}, settings, variables, noise);
    const Comparison c = compare(data, model(data.setting_list(), {}), opt.compare);
    failed += !(c.p_value >= opt.compare.pass_p_value);
  }
  return double(failed) / trials;
}
} // namespace

// Power: on data without an effect the verdict is "nothing missing" and states, per candidate, the
// smallest change the data would have caught with 80 % probability. Checked by simulation: data
// sets with rolling resistance at exactly that change (fresh measurement noise and a fresh model
// realisation each) must fail the baseline at about that rate.
TEST(ValidationPower, StatedDetectableChangeIsCaughtAtTheStatedRate)
{
  const ModelCallback model = baseline_model();
  const DiagnoseOptions opt = options();
  const MeasurementSet null_data = synthetic_data({}, 15);
  const Comparison c0 = compare(null_data, model(null_data.setting_list(), {}), opt.compare);
  const Diagnosis d = diagnose(null_data, model, analytic::catalogue(), c0, opt);
  ASSERT_EQ(d.verdict, Verdict::nothing_missing) << d.message;
  EXPECT_NE(d.message.find("smallest changes these data detect (80 % power): "), std::string::npos)
      << d.message;
  const CandidateResult* rolling = nullptr;
  for (const auto& c : d.candidates)
    if (c.effect.name == "rolling_resistance")
      rolling = &c;
  ASSERT_NE(rolling, nullptr);
  const double delta = rolling->detectable_change.at(0);
  std::cout << d.message << "\nrolling resistance detectable at " << delta << "\n";
  ASSERT_GT(delta, 0.0);

  // at delta the baseline must fail in about 80 % of fresh data sets; at delta / 2 in far fewer
  // (the statement is not grossly conservative either)
  const double at_delta = baseline_failure_rate(delta, 200), at_half = baseline_failure_rate(delta / 2, 200);
  std::cout << "baseline failed in " << at_delta << " of the data sets at the detectable change, "
            << at_half << " at half of it\n";
  // binomial standard error at 0.8 over 200 trials: 0.028. Measured 0.915: the linear
  // signature of one data set underestimates the mean chi^2 shift of fresh ones by about 13 %
  // (their stated errors vary), so the stated change is a little conservative.
  EXPECT_GE(at_delta, 0.75);
  EXPECT_LE(at_delta, 0.97);
  EXPECT_LE(at_half, 0.6);
}

// Coverage study (not run by ctest, ~40 s): over many seeds, how often is each hidden effect found,
// is the calibrated chi^2/dof at the noise level, and are the estimated standard errors honest
// (pulls (estimate - hidden) / SE with mean ~0 and standard deviation ~1)? Run with
//   validate_validation_tests --gtest_also_run_disabled_tests --gtest_filter='*Coverage*'
TEST(ValidationCoverage, DISABLED_ManySeeds)
{
  constexpr int seeds = 40;
  const ModelCallback model = baseline_model();
  const DiagnoseOptions opt = options();
  CalibrateOptions co;
  co.compare = opt.compare;
  struct Case
  {
    std::string effect;
    Overrides hidden;
  };
  const std::vector<Case> cases = {
      {"rolling_resistance", {{analytic::rolling_key, 0.055}}},
      {"velocity_dependent_restitution", {{analytic::restitution_key, 0.05}}},
      {"mass_spread", {{analytic::spread_key, 0.25}}},
      {"belt_compliance", {{analytic::compliance_key, 0.4}, {analytic::damping_key, 0.3}}},
      {"(null)", {}},
      {"(out of catalogue)", {{analytic::crowding_key, 0.5}}}};
  for (const auto& c : cases)
  {
    int found = 0, found_right = 0, first = 0, nothing = 0, none = 0, within2 = 0, within20 = 0,
        pulls = 0;
    double chi2_sum = 0, pull_sum = 0, pull_sq = 0;
    const bool hidden_in_catalogue = c.effect[0] != '(';
    for (int s = 100; s < 100 + seeds; ++s)
    {
      const MeasurementSet data = synthetic_data(c.hidden, static_cast<std::uint64_t>(s));
      const Comparison c0 = compare(data, model(data.setting_list(), {}), opt.compare);
      const Diagnosis d = diagnose(data, model, analytic::catalogue(), c0, opt);
      found += d.verdict == Verdict::effect_found;
      nothing += d.verdict == Verdict::nothing_missing;
      none += d.verdict == Verdict::no_candidate;
      first += d.candidates.front().effect.name == c.effect;
      found_right +=
          d.verdict == Verdict::effect_found && d.candidates.front().effect.name == c.effect;
      if (!hidden_in_catalogue)
        continue;
      const auto& best = d.candidates.front();
      const Calibration cal = calibrate(data, model, best.effect, best.confirmed_values, co);
      chi2_sum += cal.final.chi2_per_dof();
      bool w2 = true, w20 = true;
      for (std::size_t j = 0; j < c.hidden.size() && j < cal.parameters.size(); ++j)
      {
        const double pull =
            (cal.parameters[j].value - c.hidden[j].second) / cal.parameters[j].standard_error;
        pull_sum += pull, pull_sq += pull * pull, ++pulls;
        w2 = w2 && std::abs(pull) <= max_recovery_sigmas;
        w20 = w20 && std::abs(cal.parameters[j].value - c.hidden[j].second) <=
                         max_recovery_fraction * std::abs(c.hidden[j].second);
      }
      within2 += w2, within20 += w20;
    }
    const double pm = pulls ? pull_sum / pulls : 0;
    std::cout << c.effect << ": found " << found << "/" << seeds << ", ranked first " << first
              << ", nothing missing " << nothing << ", no candidate " << none;
    if (hidden_in_catalogue)
      std::cout << "; calibrated chi2/dof " << chi2_sum / seeds << ", within 2 sigma " << within2
                << ", within 20 % " << within20 << ", pull " << pm << " +- "
                << std::sqrt(pull_sq / pulls - pm * pm);
    std::cout << std::endl;
    if (hidden_in_catalogue)
      EXPECT_EQ(found, found_right) << "an effect other than the hidden one was named";
    else
      EXPECT_EQ(found, 0)
          << "an effect was named although none is missing or it is not in the catalogue";
  }
}
