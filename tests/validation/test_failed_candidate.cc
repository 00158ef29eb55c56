// A candidate whose model run fails at runtime (diagnose.h: FailedCandidate). A linear model,
//   y(x) = theta x,
// with a second parameter phi whose runs stop with a runtime error at any phi > 0 (as the rig
// stops when a rod sinks past its bound at a probe point). The data hide theta = 2. The
// diagnosis must find theta as if phi were not in the catalogue, name phi and its error in the
// verdict and the report, and count the run that failed; a stop by a signal and bad input in a
// run must still end it.
#include "util/command.h"
#include "util/input_error.h"
#include "validate/diagnose.h"

#include <gtest/gtest.h>

using namespace tuberflow;
using namespace tuberflow::validate;

namespace
{
const std::string theta_key = "Toy/theta", phi_key = "Toy/phi";

double value_of(const Overrides& o, const std::string& key)
{
  for (const auto& [k, v] : o)
    if (k == key)
      return v;
  return 0.0;
}

/// The model of the file's comment; `failure` is what a run with phi > 0 throws.
ModelCallback model_failing_with(const std::function<void()>& failure)
{
  return [failure](const std::vector<Setting>& settings, const Overrides& o)
  {
    if (value_of(o, phi_key) > 0)
      failure();
    std::vector<ModelOutput> out(settings.size());
    for (std::size_t i = 0; i < settings.size(); ++i)
      out[i].scalars["y"] = {value_of(o, theta_key) * settings[i].get("x"), 0.0};
    return out;
  };
}

/// y measured as 2 x +- 0.1 at x = 1..8.
MeasurementSet hidden_theta_data()
{
  MeasurementSet d;
  d.source = "toy";
  d.variables = {"x"};
  d.observables = {{"y", Kind::mean}};
  for (int i = 1; i <= 8; ++i)
  {
    MeasuredSetting s;
    s.setting.variables = {{"x", double(i)}};
    s.means["y"] = MeanMeasurement{2.0 * i, 0.1, 1, i};
    d.settings.push_back(s);
  }
  return d;
}

EffectCatalogue catalogue()
{
  return {Effect{"phi", "fails at every probe", {EffectParameter{phi_key, 0.0, 0.0, 1.0, 0.1}}, ""},
          Effect{"theta", "the slope", {EffectParameter{theta_key, 0.0, 0.0, 5.0, 0.5}}, ""}};
}

Diagnosis diagnose_with(const ModelCallback& model)
{
  const MeasurementSet data = hidden_theta_data();
  const Comparison c0 = compare(data, model(data.setting_list(), {}), CompareOptions{});
  return diagnose(data, model, catalogue(), c0, DiagnoseOptions{});
}
} // namespace

TEST(UnitFailedCandidate, OtherCandidatesAreEvaluatedAndTheFailureIsNamed)
{
  const Diagnosis d =
      diagnose_with(model_failing_with([] { throw std::runtime_error("rod 3 sank 0.21 m"); }));
  ASSERT_EQ(d.verdict, Verdict::effect_found) << d.message;
  ASSERT_EQ(d.candidates.size(), 1u);
  EXPECT_EQ(d.candidates[0].effect.name, "theta");
  EXPECT_NEAR(d.candidates[0].confirmed_values.at(0), 2.0, 1e-9); // linear: exact in one step
  ASSERT_EQ(d.failed.size(), 1u);
  EXPECT_EQ(d.failed[0].effect.name, "phi");
  EXPECT_EQ(d.failed[0].error, "rod 3 sank 0.21 m");
  EXPECT_NE(d.message.find("phi (rod 3 sank 0.21 m)"), std::string::npos) << d.message;
  // phi's one probe run, which failed, is counted with theta's
  EXPECT_EQ(d.model_runs, 1 + d.candidates[0].model_runs);

  // the same data with phi out of the catalogue: the same result for theta
  const MeasurementSet data = hidden_theta_data();
  const ModelCallback model = model_failing_with([] {});
  const Comparison c0 = compare(data, model(data.setting_list(), {}), CompareOptions{});
  const Diagnosis alone = diagnose(data, model, {catalogue()[1]}, c0, DiagnoseOptions{});
  EXPECT_EQ(alone.candidates[0].delta_bic, d.candidates[0].delta_bic);
}

TEST(UnitFailedCandidate, SignalAndBadInputStillEndTheDiagnosis)
{
  EXPECT_THROW(diagnose_with(model_failing_with([] { throw apps::RunInterrupted("SIGTERM"); })),
               apps::RunInterrupted);
  EXPECT_THROW(diagnose_with(model_failing_with([] { throw InputError("bad key"); })), InputError);
  EXPECT_THROW(diagnose_with(model_failing_with([] { throw std::logic_error("a bug"); })),
               std::logic_error);
}
