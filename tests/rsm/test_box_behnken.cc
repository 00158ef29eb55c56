// Box-Behnken designs and the coding of factors.
#include "rsm/box_behnken.h"
#include "rsm/factor_coding.h"
#include "rsm/quadratic_model.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

using namespace tuberflow::apps::rsm;

TEST(BoxBehnken, ThreeFactorsTwelveEdgesPlusCentres)
{
  const Eigen::MatrixXd z = box_behnken_coded(3, 5);
  ASSERT_EQ(z.rows(), 17);
  ASSERT_EQ(z.cols(), 3);
  // 12 edge midpoints of the cube: exactly one coordinate 0, the other two +-1, each once
  std::set<std::vector<int>> edges;
  for (int r = 0; r < 12; ++r)
  {
    int zeros = 0;
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_TRUE(z(r, c) == 0.0 || z(r, c) == 1.0 || z(r, c) == -1.0) << "row " << r;
      zeros += z(r, c) == 0.0;
    }
    EXPECT_EQ(zeros, 1) << "row " << r;
    edges.insert({int(z(r, 0)), int(z(r, 1)), int(z(r, 2))});
  }
  EXPECT_EQ(edges.size(), 12u);
  for (int a : {-1, 1})
    for (int b : {-1, 1})
    {
      EXPECT_TRUE(edges.count({a, b, 0}));
      EXPECT_TRUE(edges.count({a, 0, b}));
      EXPECT_TRUE(edges.count({0, a, b}));
    }
  for (int r = 12; r < 17; ++r)
    EXPECT_EQ(z.row(r).cwiseAbs().sum(), 0.0) << "centre row " << r;
  // balanced: every column sums to 0 and has 8 nonzero levels
  for (int c = 0; c < 3; ++c)
  {
    EXPECT_EQ(z.col(c).sum(), 0.0);
    EXPECT_EQ(z.col(c).cwiseAbs().sum(), 8.0);
  }
}

TEST(BoxBehnken, StandardOrderOfFirstPair)
{
  const Eigen::MatrixXd z = box_behnken_coded(3, 1);
  const double expected[4][3] = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(z(r, c), expected[r][c]);
}

TEST(BoxBehnken, LargerDesignsAndTheQuadraticIsEstimable)
{
  for (int k = 3; k <= 6; ++k)
  {
    const Eigen::MatrixXd z = box_behnken_coded(k, 3);
    EXPECT_EQ(z.rows(), 2 * k * (k - 1) + 3);
    const Eigen::MatrixXd x = model_matrix(quadratic_terms(k), z);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
    EXPECT_EQ(qr.rank(), x.cols()) << "k = " << k;
  }
  EXPECT_EQ(box_behnken_coded(4, 3).rows(), 27); // 24 + 3 (Box & Behnken's 4-factor design)
  EXPECT_EQ(box_behnken_coded(5, 6).rows(), 46); // 40 + 6
  EXPECT_THROW(box_behnken_coded(2, 3), std::invalid_argument);
  EXPECT_THROW(box_behnken_coded(3, 0), std::invalid_argument);
}

TEST(BoxBehnken, RealUnitsAreTable6OfPaper2)
{
  const std::vector<FactorCoding> f = {
      {"tilt_angle_deg", 30, 60}, {"blade_speed_m_s", 0.4, 0.8}, {"chain_speed_m_s", 0.151, 0.453}};
  const Eigen::MatrixXd x = box_behnken_real(f, 5);
  ASSERT_EQ(x.rows(), 17);
  EXPECT_DOUBLE_EQ(x(0, 0), 30);
  EXPECT_DOUBLE_EQ(x(0, 1), 0.4);
  EXPECT_DOUBLE_EQ(x(0, 2), 0.302);
  EXPECT_DOUBLE_EQ(x(3, 0), 60);
  EXPECT_DOUBLE_EQ(x(3, 1), 0.8);
  EXPECT_DOUBLE_EQ(x(11, 1), 0.8);
  EXPECT_DOUBLE_EQ(x(11, 2), 0.453);
  EXPECT_DOUBLE_EQ(x(11, 0), 45);
  for (int r = 12; r < 17; ++r)
  {
    EXPECT_DOUBLE_EQ(x(r, 0), 45);
    EXPECT_DOUBLE_EQ(x(r, 1), 0.6);
    EXPECT_DOUBLE_EQ(x(r, 2), 0.302);
  }
}

TEST(FactorCoding, CodeDecodeRoundTrip)
{
  const FactorCoding f{"blade_speed_m_s", 0.4, 0.8};
  EXPECT_DOUBLE_EQ(f.code(0.4), -1);
  EXPECT_NEAR(f.code(0.6), 0, 1e-15);
  EXPECT_DOUBLE_EQ(f.code(0.8), 1);
  EXPECT_DOUBLE_EQ(f.decode(-1), 0.4);
  EXPECT_DOUBLE_EQ(f.decode(0.5), 0.7);
  for (double x : {0.41, 0.55, 0.79, 1.3})
    EXPECT_NEAR(f.decode(f.code(x)), x, 1e-15);

  const FactorCoding g = coding_from_data("tilt", {45, 30, 60, 45});
  EXPECT_EQ(g.low, 30);
  EXPECT_EQ(g.high, 60);
  EXPECT_THROW(coding_from_data("tilt", {45, 45}), std::invalid_argument);

  const std::vector<FactorCoding> fs = {{"a", 30, 60}, {"b", 0.4, 0.8}};
  Eigen::MatrixXd real(2, 2);
  real << 30, 0.8, 52.5, 0.5;
  const Eigen::MatrixXd z = encode(real, fs);
  EXPECT_DOUBLE_EQ(z(0, 0), -1);
  EXPECT_DOUBLE_EQ(z(0, 1), 1);
  EXPECT_DOUBLE_EQ(z(1, 0), 0.5);
  EXPECT_NEAR(z(1, 1), -0.5, 1e-15);
  EXPECT_NEAR((decode(z, fs) - real).cwiseAbs().maxCoeff(), 0.0, 1e-13);
}
