// The verdict rules of diagnose.h on hand-made candidates, and the catalogue under --set. The
// "explains" threshold applies to the criterion the candidates are ranked by: a candidate whose
// AIC falls by 12 and whose BIC falls by only 8 (k ln N > 2 k) explains the residual under
// --criterion aic and not under bic, with the default threshold of 10.
#include "validate/diagnose.h"
#include "util/input_error.h"

#include <gtest/gtest.h>

using namespace tuberflow::validate;

namespace
{
Diagnosis failing_baseline_with(const double delta_aic, const double delta_bic, Criterion c)
{
  Diagnosis d;
  d.baseline.p_value = 1e-6; // the baseline fails
  d.baseline.chi2 = 60, d.baseline.terms = 12;
  CandidateResult r;
  r.effect.name = "candidate";
  r.k = 1;
  r.delta_aic = delta_aic, r.delta_bic = delta_bic;
  r.confirmed_p_value = 0.5; // the fit is acceptable
  r.confirmed.chi2 = 10, r.confirmed.terms = 12, r.confirmed.fitted_parameters = 1;
  d.candidates.push_back(r);
  d.ranking = c;
  return d;
}
} // namespace

TEST(ValidationVerdict, ThresholdAppliesToTheRankingCriterion)
{
  const DiagnoseOptions o; // significant decrease 10
  ASSERT_EQ(o.significant_delta_bic, 10.0);
  Diagnosis bic = failing_baseline_with(-12.0, -8.0, Criterion::bic);
  decide(bic, o);
  EXPECT_EQ(bic.verdict, Verdict::no_candidate) << bic.message;
  EXPECT_NE(bic.message.find("BIC"), std::string::npos) << bic.message;
  Diagnosis aic = failing_baseline_with(-12.0, -8.0, Criterion::aic);
  decide(aic, o);
  EXPECT_EQ(aic.verdict, Verdict::effect_found) << aic.message;
  EXPECT_NE(aic.message.find("dAIC = -12"), std::string::npos) << aic.message;
}

TEST(ValidationCatalogue, FixedOverrideOfACatalogueKeyIsItsBaseline)
{
  // `--set` of a catalogue key: the baseline runs use that value, so the candidate's signature
  // (theta_0 + probe step) and its "effect off" value must start there, not at the base file's.
  EffectCatalogue c = {{"rolling", "", {{"A/rolling friction", 0.05, 0.0, 0.3, 0.05}}, ""},
                       {"friction", "", {{"A/friction", 0.4, 0.1, 0.5, 0.2}}, ""}};
  const EffectCatalogue fixed =
      with_fixed_baselines(c, {{"A/rolling friction", 0.2}, {"B/other", 1.0}});
  EXPECT_EQ(fixed[0].parameters[0].baseline, 0.2);
  EXPECT_EQ(fixed[1].parameters[0].baseline, 0.4); // untouched
  EXPECT_THROW(with_fixed_baselines(c, {{"A/friction", 0.9}}), tuberflow::InputError);
}
