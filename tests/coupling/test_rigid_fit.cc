// The deformation measure of the coupling time series (coupling/rigid_fit.h): the distance of the
// nodes from their least-squares rigid motion. Checked against motions whose answer is known in
// closed form: any rigid motion gives 0; a uniform stretch by (1 + e) about the centroid of a
// point-symmetric set is best fitted by the identity (by symmetry), so the answer is
// e max_k |X_k - c|; a reflection is not a rotation and must not be fitted exactly.
#include "coupling/rigid_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using tuberflow::coupling::max_rigid_fit_deviation;
using tuberflow::dem::Vec3;

/// A point-symmetric cloud about c (each point and its mirror image through c).
std::vector<Vec3> symmetric_cloud(const Vec3& c, int pairs)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Vec3> X;
  for (int k = 0; k < pairs; ++k)
  {
    const Vec3 d{u(rng), u(rng), 0.3 * u(rng)};
    X.push_back(c + d), X.push_back(c - d);
  }
  return X;
}

Vec3 rotate(const Vec3& a, const double theta, const Vec3& x)
{
  // Rodrigues: R x = cos(theta) x + sin(theta) a x x + (1 - cos(theta)) (a . x) a, |a| = 1.
  return std::cos(theta) * x + std::sin(theta) * cross(a, x) + (1 - std::cos(theta)) * dot(a, x) * a;
}

constexpr double round_off = 1e-13; // [m] on coordinates of ~0.1 m
} // namespace

TEST(RigidFit, RigidMotionsHaveNoDeformation)
{
  const std::vector<Vec3> X = symmetric_cloud({0.1, -0.2, 0.05}, 50);
  const Vec3 axis = normalized(Vec3{0.3, 1.0, -0.2});
  for (const double theta : {0.0, 0.3, 2.25, 3.1})
  {
    std::vector<Vec3> x;
    for (const Vec3& p : X)
      x.push_back(rotate(axis, theta, p) + Vec3{0.5, -0.1, 0.02});
    EXPECT_LT(max_rigid_fit_deviation(X, x), round_off) << "theta " << theta;
  }
}

TEST(RigidFit, UniformStretchAboutTheCentroidOfASymmetricSet)
{
  const Vec3 c{0.1, -0.2, 0.05};
  const std::vector<Vec3> X = symmetric_cloud(c, 50);
  const double e = 1e-3;
  double r_max = 0;
  std::vector<Vec3> x;
  for (const Vec3& p : X)
    x.push_back(c + (1 + e) * (p - c)), r_max = std::max(r_max, norm(p - c));
  EXPECT_NEAR(max_rigid_fit_deviation(X, x), e * r_max, 1e-12);
  // The same stretch seen from a turned and shifted frame: the rigid part is taken out.
  const Vec3 axis = normalized(Vec3{1, 1, 1});
  for (Vec3& p : x)
    p = rotate(axis, 1.2, p) + Vec3{-0.3, 0.2, 0.1};
  EXPECT_NEAR(max_rigid_fit_deviation(X, x), e * r_max, 1e-12);
}

TEST(RigidFit, AReflectionIsNotARigidMotion)
{
  const std::vector<Vec3> X = symmetric_cloud({0, 0, 0}, 50);
  std::vector<Vec3> x;
  for (const Vec3& p : X)
    x.push_back({p.x, p.y, -p.z}); // mirror in z = 0: an SVD without the det correction fits it
  EXPECT_GT(max_rigid_fit_deviation(X, x), 1e-3);
}
