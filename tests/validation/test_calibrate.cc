// Calibration and the bounded linear solver on a model that is linear in its parameters, where
// the weighted least-squares solution and its covariance are known in closed form.
#include "validate/calibrate.h"
#include "util/input_error.h"
#include "validate/effect_problem.h"
#include "test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tuberflow::validate;
using namespace tuberflow::validate::test;

namespace
{
/// y(x) = a + b x at settings x = 0..5, measured with sigma_i; the model has no own error.
struct LinearCase
{
  std::vector<double> x = {0, 1, 2, 3, 4, 5};
  std::vector<double> y = {1.1, 2.9, 5.2, 7.1, 8.8, 11.3};
  std::vector<double> sigma = {0.2, 0.3, 0.2, 0.4, 0.3, 0.2};
  MeasurementSet data;
  ModelCallback model;
  Effect effect{"line", "a + b x", {{"Line/a", 0, -10, 10, 0.5}, {"Line/b", 0, -10, 10, 0.5}}, ""};

  LinearCase()
  {
    std::string csv = "x,observable,value,uncertainty,n,kind\n";
    for (std::size_t i = 0; i < x.size(); ++i)
      csv += format_number(x[i]) + ",y," + format_number(y[i]) + "," + format_number(sigma[i]) +
             ",1,mean\n";
    data = read_measurements(write_file("linear.csv", csv));
    model = [](const std::vector<Setting>& s, const Overrides& o)
    {
      double a = 0, b = 0;
      for (const auto& [k, v] : o)
        (k == "Line/a" ? a : b) = v;
      std::vector<ModelOutput> out(s.size());
      for (std::size_t i = 0; i < s.size(); ++i)
        out[i].scalars["y"] = {a + b * s[i].get("x"), 0.0};
      return out;
    };
  }

  /// Closed-form weighted least squares: (X^T W X) theta = X^T W y; Cov = (X^T W X)^-1.
  void exact(double& a, double& b, double& var_a, double& var_b, double& chi2) const
  {
    double S = 0, Sx = 0, Sxx = 0, Sy = 0, Sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      const double w = 1 / (sigma[i] * sigma[i]);
      S += w, Sx += w * x[i], Sxx += w * x[i] * x[i], Sy += w * y[i], Sxy += w * x[i] * y[i];
    }
    const double det = S * Sxx - Sx * Sx;
    a = (Sxx * Sy - Sx * Sxy) / det;
    b = (S * Sxy - Sx * Sy) / det;
    var_a = Sxx / det;
    var_b = S / det;
    chi2 = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      chi2 += std::pow((a + b * x[i] - y[i]) / sigma[i], 2);
  }
};
} // namespace

TEST(UnitCalibrate, LevenbergMarquardtMatchesClosedFormWeightedLeastSquares)
{
  LinearCase lc;
  double a, b, va, vb, chi2;
  lc.exact(a, b, va, vb, chi2);
  const Calibration cal = calibrate(lc.data, lc.model, lc.effect, {0.5, 0.5}, CalibrateOptions());
  EXPECT_TRUE(cal.converged) << cal.stop_reason;
  // converged to a small fraction of the standard errors (the tolerance is on chi^2)
  EXPECT_NEAR(cal.parameters[0].value, a, 0.03 * std::sqrt(va));
  EXPECT_NEAR(cal.parameters[1].value, b, 0.03 * std::sqrt(vb));
  EXPECT_NEAR(cal.final.chi2, chi2, 1e-3);
  EXPECT_EQ(cal.final.dof(), 4.0);
  // errors scaled by max(1, chi2/dof)
  const double scale = std::max(1.0, chi2 / 4);
  EXPECT_NEAR(cal.error_scale, scale, 1e-3);
  EXPECT_NEAR(cal.parameters[0].standard_error, std::sqrt(va * scale), 1e-6);
  EXPECT_NEAR(cal.parameters[1].standard_error, std::sqrt(vb * scale), 1e-6);
  EXPECT_GE(cal.history.size(), 2u);
  EXPECT_LT(cal.history.back().chi2, cal.history.front().chi2);
}

TEST(UnitCalibrate, NelderMeadFindsTheSameMinimum)
{
  LinearCase lc;
  double a, b, va, vb, chi2;
  lc.exact(a, b, va, vb, chi2);
  CalibrateOptions o;
  o.method = CalibrationMethod::nelder_mead;
  o.max_evaluations = 400;
  const Calibration cal = calibrate(lc.data, lc.model, lc.effect, {0.5, 0.5}, o);
  EXPECT_TRUE(cal.converged) << cal.stop_reason;
  EXPECT_NEAR(cal.parameters[0].value, a, 0.03 * std::sqrt(va));
  EXPECT_NEAR(cal.parameters[1].value, b, 0.03 * std::sqrt(vb));
  EXPECT_NEAR(cal.final.chi2, chi2, 1e-3);
  EXPECT_NEAR(cal.parameters[1].standard_error, std::sqrt(vb * std::max(1.0, chi2 / 4)), 1e-4);
}

TEST(UnitCalibrate, BoundsHoldAndAreReported)
{
  LinearCase lc;
  lc.effect.parameters[1].upper = 1.5; // the slope wants ~2
  for (auto m : {CalibrationMethod::levenberg_marquardt, CalibrationMethod::nelder_mead})
  {
    CalibrateOptions o;
    o.method = m;
    const Calibration cal = calibrate(lc.data, lc.model, lc.effect, {0.0, 0.0}, o);
    EXPECT_LE(cal.parameters[1].value, 1.5) << to_string(m);
    EXPECT_NEAR(cal.parameters[1].value, 1.5, 1e-6) << to_string(m);
    EXPECT_TRUE(cal.parameters[1].at_bound) << to_string(m);
    EXPECT_FALSE(cal.parameters[0].at_bound) << to_string(m);
  }
}

TEST(UnitCalibrate, BoundedLeastSquaresIsExact)
{
  // min |r + J d|^2 with J = I: d = -r inside the box, clipped on each face
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd r(2);
  r << -3, 0.5;
  double chi2 = -1;
  auto d = bounded_least_squares(J, r, {-1, -1}, {1, 1}, &chi2);
  EXPECT_DOUBLE_EQ(d[0], 1.0);
  EXPECT_DOUBLE_EQ(d[1], -0.5);
  EXPECT_NEAR(chi2, 4.0, 1e-14);
  // coupled: one column (1, 1), r = (-2, -4): free optimum d = 3, bound 2 -> chi2 = 0 + 4
  Eigen::MatrixXd J1(2, 1);
  J1 << 1, 1;
  r << -2, -4;
  d = bounded_least_squares(J1, r, {-5}, {2}, &chi2);
  EXPECT_DOUBLE_EQ(d[0], 2.0);
  EXPECT_NEAR(chi2, 4.0, 1e-14);
  // a parameter without response stays put (minimum-norm)
  Eigen::MatrixXd J0 = Eigen::MatrixXd::Zero(2, 1);
  d = bounded_least_squares(J0, r, {-5}, {2}, &chi2);
  EXPECT_DOUBLE_EQ(d[0], 0.0);
  EXPECT_NEAR(chi2, 20.0, 1e-14);
}

TEST(UnitCalibrate, MethodNames)
{
  EXPECT_EQ(parse_calibration_method("lm"), CalibrationMethod::levenberg_marquardt);
  EXPECT_EQ(parse_calibration_method("nelder-mead"), CalibrationMethod::nelder_mead);
  EXPECT_THROW(parse_calibration_method("bfgs"), tuberflow::InputError);
}
