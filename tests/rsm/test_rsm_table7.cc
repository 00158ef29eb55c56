// Regression: the response-surface study of Paper 2 (inputs/paper2/table7.csv, a 3-factor
// Box-Behnken design with 5 centre runs). The fits must be sane, the lack-of-fit test must use
// the 4 pure-error degrees of freedom of the centre runs, and the desirability optimum must lie
// in the factor ranges of Table 5, with debris removal (importance 5) near its best.
#include "rsm/rsm_analysis.h"
#include "rsm/rsm_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace tuberflow::apps::rsm;

namespace
{
const std::string table7 = TUBERFLOW_RSM_TABLE7;

const RsmAnalysis& analysis()
{
  static const RsmAnalysis a = analyse(read_csv_table(table7), RsmOptions{});
  return a;
}
} // namespace

TEST(Table7, DesignIsTheBoxBehnkenOfTables5And6)
{
  const RsmAnalysis& a = analysis();
  ASSERT_EQ(a.real.rows(), 17);
  ASSERT_EQ(a.factors.size(), 3u);
  const double low[] = {30, 0.4, 0.151}, high[] = {60, 0.8, 0.453};
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_DOUBLE_EQ(a.factors[i].low, low[i]);
    EXPECT_DOUBLE_EQ(a.factors[i].high, high[i]);
  }
  int centre = 0, edge = 0;
  for (int r = 0; r < 17; ++r)
  {
    const double zeros = (a.coded.row(r).array().abs() < 1e-12).count();
    const bool levels = ((a.coded.row(r).array().abs() < 1e-12) ||
                         ((a.coded.row(r).array().abs() - 1).abs() < 1e-12))
                            .all();
    EXPECT_TRUE(levels) << "run " << r + 1;
    centre += zeros == 3;
    edge += zeros == 1;
  }
  EXPECT_EQ(centre, 5);
  EXPECT_EQ(edge, 12);
}

TEST(Table7, FitsAreSaneAndMatchAnIndependentSolve)
{
  // R^2, adjusted and predicted R^2 and the model p value from numpy.linalg.lstsq, the hat matrix
  // by explicit inverse and scipy.stats.f.sf on the same data (see apps/rsm/README.md). The quadratic
  // explains debris removal well, potato-soil breakage moderately and soil-soil breakage poorly;
  // the five centre runs agree to +-0.2, so lack of fit is highly significant for all three.
  struct Expected
  {
    double r2, adj, pred, p_model;
  };
  const Expected expected[] = {
      {0.8858093076989176, 0.7389927033118118, -0.822676814772143, 0.013564986455851986},
      {0.7716025443132409, 0.4779486727159794, -2.6461508901237454, 0.10813489120487862},
      {0.6181481732528982, 0.12719582457805279, -5.0983164441130535, 0.38923608518651437}};
  const RsmAnalysis& a = analysis();
  ASSERT_EQ(a.fits.size(), 3u);
  for (std::size_t j = 0; j < 3; ++j)
  {
    const QuadraticFit& f = a.fits[j];
    SCOPED_TRACE(a.responses[j]);
    EXPECT_GT(f.r_squared, 0.5);
    EXPECT_LE(f.r_squared, 1.0);
    EXPECT_LT(f.adjusted_r_squared, f.r_squared);
    EXPECT_LT(f.predicted_r_squared, f.adjusted_r_squared);
    EXPECT_NEAR(f.r_squared, expected[j].r2, 1e-10);
    EXPECT_NEAR(f.adjusted_r_squared, expected[j].adj, 1e-10);
    EXPECT_NEAR(f.predicted_r_squared, expected[j].pred, 1e-9);
    EXPECT_NEAR(f.row("model").p_value, expected[j].p_model, 1e-9 * expected[j].p_model);
    EXPECT_EQ(f.row("pure_error").df, 4);
    EXPECT_EQ(f.row("lack_of_fit").df, 3);
    EXPECT_EQ(f.row("residual").df, 7);
    EXPECT_LT(f.row("lack_of_fit").p_value, 1e-4);
    // the intercept is the centre prediction; in a Box-Behnken design it is the centre-run mean
    EXPECT_NEAR(f.model.intercept(),
                (a.y.col(j)(1) + a.y.col(j)(2) + a.y.col(j)(3) + a.y.col(j)(7) + a.y.col(j)(9)) / 5,
                1e-10);
  }
  // Coded coefficients of debris removal (numpy): 94.06 - 4.5 A - 1.95 B - 0.95 C + 3.7 AB + ...
  const double b[] = {94.06, -4.5, -1.95, -0.95, 3.7, 0.95, -0.15, -3.53, 1.72, -1.18};
  for (int t = 0; t < 10; ++t)
    EXPECT_NEAR(a.fits[0].model.coefficients()(t), b[t], 1e-10) << a.fits[0].term_names[t];
  // The debris removal rate falls with tilt angle and blade speed (Section 3.2 of the paper);
  // the tilt angle is its most significant term.
  EXPECT_LT(a.fits[0].model.linear(0), 0);
  EXPECT_LT(a.fits[0].model.linear(1), 0);
  EXPECT_LT(a.fits[0].row("tilt_angle_deg").p_value, 0.01);
  // Potato-soil breakage is governed by the blade speed (the paper: blade and chain speed
  // significant, tilt not).
  EXPECT_LT(a.fits[1].row("blade_speed_m_s").p_value, 0.01);
  EXPECT_GT(a.fits[1].row("tilt_angle_deg").p_value, 0.05);
}

TEST(Table7, OptimumInsideTheFactorRangesAndFavoursDebrisRemoval)
{
  const RsmAnalysis& a = analysis();
  const Eigen::VectorXd x = a.optimum_real();
  for (int i = 0; i < 3; ++i)
  {
    EXPECT_GE(x(i), a.factors[i].low) << a.factors[i].name;
    EXPECT_LE(x(i), a.factors[i].high) << a.factors[i].name;
  }
  EXPECT_GT(a.optimum.desirability, 0.5);
  EXPECT_LE(a.optimum.desirability, 1.0);
  EXPECT_EQ(a.goals[0].importance, 5.0);
  EXPECT_EQ(a.goals[1].importance, 3.0);
  // debris removal, the primary response, within 2 % of the best observed run
  EXPECT_GT(a.optimum.predicted[0], 0.98 * a.goals[0].upper);
  // the optimum found when this test was written (apps/rsm/README.md): low blade speed, tilt ~39 deg,
  // chain ~0.356 m/s, D ~ 0.976
  EXPECT_NEAR(a.optimum.desirability, 0.9757, 1e-3);
  EXPECT_NEAR(x(0), 38.9, 0.5);
  EXPECT_NEAR(x(1), 0.4, 1e-6);
  EXPECT_NEAR(x(2), 0.356, 0.005);
}

TEST(Table7, ImportanceAndLimitsAreApplied)
{
  RsmOptions o;
  o.importance = {{"bond_breakage_soil_soil", 1.0}};
  o.limits = {{"debris_removal_rate", {80.0, 100.0}}};
  const RsmAnalysis a = analyse(read_csv_table(table7), o);
  EXPECT_EQ(a.goals[0].lower, 80.0);
  EXPECT_EQ(a.goals[0].upper, 100.0);
  EXPECT_EQ(a.goals[1].lower, 91.1); // observed range of potato-soil breakage
  EXPECT_EQ(a.goals[1].upper, 100.0);
  EXPECT_EQ(a.goals[0].importance, 5.0);
  EXPECT_EQ(a.goals[2].importance, 1.0);
  // the Table 7 optimum sits where debris removal and potato-soil breakage are both predicted at
  // or above their best run (d = 1), so it does not move with these importances (apps/rsm/README.md)
  EXPECT_NEAR(a.optimum_real()(0), analysis().optimum_real()(0), 0.5);
}

TEST(Table7, CommandWritesResults)
{
  const fs::path out = fs::path(TUBERFLOW_RSM_TEST_WORK) / "table7_cxx";
  fs::remove_all(out);
  ASSERT_EQ(tuberflow::apps::rsm_command({"--data", table7, "--output", out.string(), "--no-plots"},
                                         MPI_COMM_SELF),
            0);
  std::ifstream in(out / "rsm.json");
  std::stringstream s;
  s << in.rdbuf();
  const std::string json = s.str();
  for (const char* key :
       {"\"fits\"", "\"optimum\"", "\"debris_removal_rate\"", "\"anova\"", "\"lack_of_fit\"",
        "\"predicted_r_squared\"", "\"tilt_angle_deg*blade_speed_m_s\"", "\"chain_speed_m_s^2\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_TRUE(fs::exists(out / "rsm.txt"));
}
