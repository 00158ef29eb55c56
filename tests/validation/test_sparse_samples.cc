// Sampled observables that are empty at some settings in some runs (a DEM rig setting where no
// tuber reaches the plate at some parameter values): the rule of apps/validate/README.md section 2.
// A setting's sample terms enter a comparison only where the data and the model both have at
// least minimum_samples_per_setting (2) samples; the degrees of freedom follow the terms used; a
// term that any run of one finite-difference Jacobian lacks is dropped from that Jacobian (zero
// row); chi^2 differences between runs are taken over their common terms.
#include "validate/calibrate.h"
#include "util/input_error.h"
#include "validate/compare.h"
#include "validate/diagnose.h"
#include "validate/effect_problem.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tuberflow;
using namespace tuberflow::validate;
using namespace tuberflow::validate::test;

namespace
{
/// Settings x = 0..5. Model: y = 10 + 4 theta x (se 0), and omega samples {1..5} + 10 theta at
/// every setting, except that at x = 5 the sample list is empty for theta > 0.35 (nothing reaches
/// the plate there). Data: the model at theta = 0.3 exactly, y with sigma 0.5.
struct SparseCase
{
  static constexpr double truth = 0.3, vanishes_above = 0.35;
  MeasurementSet data;
  ModelCallback model;
  Effect effect{"shift", "moves y and omega", {{"Shift/theta", 0.0, 0.0, 1.0, 0.5}}, ""};

  static double theta_of(const Overrides& o)
  {
    double t = 0;
    for (const auto& [k, v] : o)
      if (k == "Shift/theta")
        t = v;
    return t;
  }
  static std::vector<double> omega(double x, double theta)
  {
    if (x == 5 && theta > vanishes_above)
      return {};
    std::vector<double> s;
    for (int q = 1; q <= 5; ++q)
      s.push_back(q + 10 * theta);
    return s;
  }

  SparseCase()
  {
    std::string csv = "x,observable,value,uncertainty,n,kind\n";
    for (int x = 0; x <= 5; ++x)
    {
      csv += format_number(x) + ",y," + format_number(10 + 4 * truth * x) + ",0.5,1,mean\n";
      for (double w : omega(x, truth))
        csv += format_number(x) + ",omega," + format_number(w) + ",,1,sample\n";
    }
    data = read_measurements(write_file("sparse.csv", csv));
    model = [](const std::vector<Setting>& s, const Overrides& o)
    {
      const double t = theta_of(o);
      std::vector<ModelOutput> out(s.size());
      for (std::size_t i = 0; i < s.size(); ++i)
      {
        out[i].scalars["y"] = {10 + 4 * t * s[i].get("x"), 0.0};
        out[i].samples["omega"] = omega(s[i].get("x"), t);
      }
      return out;
    };
  }
};
} // namespace

TEST(UnitSparseSamples, SampleTermsNeedTwoSamplesOnBothSidesAndDofFollows)
{
  const SparseCase sc;
  CompareOptions opt;
  Overrides o = {{"Shift/theta", 0.2}};
  // every setting: y, omega mean, omega std
  const Comparison all = compare(sc.data, sc.model(sc.data.setting_list(), o), opt, 1);
  EXPECT_EQ(all.terms, 18u);
  EXPECT_DOUBLE_EQ(all.dof(), 17.0);

  // the model gives 1 sample, then none, at x = 5: both sample terms drop, y stays
  for (std::size_t n_sim : {1u, 0u})
  {
    auto out = sc.model(sc.data.setting_list(), o);
    out[5].samples["omega"].resize(n_sim, 3.0);
    const Comparison c = compare(sc.data, out, opt, 1);
    EXPECT_EQ(c.terms, 16u) << n_sim;
    EXPECT_DOUBLE_EQ(c.dof(), 15.0);
    EXPECT_EQ(c.distributions.size(), 5u);
    bool flagged = false;
    for (const auto& f : c.flags)
      flagged = flagged || (f.setting == 5 && f.observable == "omega" &&
                            f.reason.find("left out of chi^2") != std::string::npos);
    EXPECT_TRUE(flagged);
    for (const auto& r : c.residuals)
      EXPECT_FALSE(r.setting == 5 && r.observable == "omega");
    // chi^2 change over the common terms: exactly the change of the 16 shared terms
    double shared = 0;
    for (const auto& r : all.residuals)
      if (!(r.setting == 5 && r.observable == "omega"))
        shared += r.r * r.r;
    std::size_t common = 0;
    EXPECT_NEAR(chi2_change(all, c, &common), c.chi2 - shared, 1e-12);
    EXPECT_EQ(common, 16u);
  }

  // the data side: a data set built in code with a single sample at a setting
  MeasurementSet d = sc.data;
  d.settings[2].samples["omega"].resize(1);
  const Comparison c = compare(d, sc.model(d.setting_list(), o), opt);
  EXPECT_EQ(c.terms, 16u);
}

TEST(UnitSparseSamples, JacobianDropsATermThatAProbeRunLacks)
{
  const SparseCase sc;
  CompareOptions opt;
  EffectProblem P(sc.data, sc.model, sc.effect, opt);
  const Comparison c0 = P.evaluate({0.0}, 0);
  ASSERT_EQ(c0.terms, 18u);
  // forward difference to theta = 0.5, where x = 5 has no samples: the two omega terms of x = 5
  // are dropped from this Jacobian, every other row is the exact derivative
  Eigen::MatrixXd response;
  const Eigen::MatrixXd J = P.jacobian({0.0}, c0, false, &response);
  EXPECT_EQ(P.dropped_terms(), 2u);
  ASSERT_EQ(J.rows(), 18);
  for (std::size_t i = 0; i < c0.residuals.size(); ++i)
  {
    const Residual& r = c0.residuals[i];
    const auto ii = static_cast<Eigen::Index>(i);
    const double x = sc.data.settings[r.setting].setting.get("x");
    if (r.setting == 5 && r.observable == "omega")
      EXPECT_EQ(J(ii, 0), 0.0) << i;
    else if (r.observable == "y")
      EXPECT_NEAR(response(ii, 0), 4 * x, 1e-9) << i;
    else if (r.statistic == Statistic::mean)
      EXPECT_NEAR(response(ii, 0), 10.0, 1e-9) << i;
    else
      EXPECT_NEAR(response(ii, 0), 0.0, 1e-9) << i;
  }
  // central differences at 0.3 (runs at -0.2 -> one-sided, 0.8): the same rows are dropped
  const Comparison c3 = P.evaluate({0.3}, 0);
  P.jacobian({0.3}, c3, true);
  EXPECT_EQ(P.dropped_terms(), 2u);
  // where every probe run has the terms, nothing is dropped
  const Comparison c1 = P.evaluate({0.1}, 0);
  EffectProblem Q(sc.data, sc.model, {"shift", "", {{"Shift/theta", 0.0, 0.0, 1.0, 0.1}}, ""}, opt);
  Q.jacobian({0.1}, c1, true);
  EXPECT_EQ(Q.dropped_terms(), 0u);
}

TEST(UnitSparseSamples, DiagnoseAndCalibrateWorkThroughEmptyLists)
{
  const SparseCase sc;
  DiagnoseOptions dopt;
  const Comparison c0 =
      compare(sc.data, sc.model(sc.data.setting_list(), {{"Shift/theta", 0.0}}), dopt.compare);
  ASSERT_FALSE(c0.passes);
  const Diagnosis d = diagnose(sc.data, sc.model, {sc.effect}, c0, dopt);
  ASSERT_EQ(d.candidates.size(), 1u);
  EXPECT_EQ(d.verdict, Verdict::effect_found) << d.message;
  EXPECT_NEAR(d.candidates[0].confirmed_values[0], SparseCase::truth, 1e-6);
  // the probe to 0.5 lacks the two omega terms of x = 5: the diagnosis says they were left out
  EXPECT_EQ(d.candidates[0].signature_dropped_terms, 2u);

  CalibrateOptions copt;
  for (const auto method : {CalibrationMethod::levenberg_marquardt, CalibrationMethod::nelder_mead})
  {
    copt.method = method;
    // from 0.6, where x = 5 has no samples: the start has 2 terms fewer, the fit still finds
    // the truth and ends with every term
    const Calibration cal = calibrate(sc.data, sc.model, sc.effect, {0.6}, copt);
    EXPECT_EQ(cal.initial.terms, 16u) << to_string(method);
    EXPECT_DOUBLE_EQ(cal.initial.dof(), 15.0);
    EXPECT_NEAR(cal.parameters[0].value, SparseCase::truth, 1e-3) << to_string(method);
    EXPECT_EQ(cal.final.terms, 18u) << to_string(method);
    EXPECT_DOUBLE_EQ(cal.final.dof(), 17.0);
    EXPECT_LT(cal.final.chi2, 1e-3);
  }
}
