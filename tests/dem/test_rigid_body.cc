// Rigid bodies: mass and inertia of overlapping-sphere clumps — exact for one
// sphere and for two overlapping spheres, converged for a six-sphere tuber — and the torque-free
// asymmetric top: angular momentum and kinetic energy conserved, intermediate-axis flip.
#include "test_util.h"

#include "dem/rigid_body.h"

#include <cmath>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

TEST(RigidBody, OneSphereMassAndInertiaAreExact)
{
  const double r = 0.02, rho = 1080;
  const ClumpShape s = clump_mass_properties({{0.1, -0.2, 0.3}}, {r}, rho);
  const double V = 4.0 / 3.0 * pi * r * r * r;
  EXPECT_NEAR(s.volume / V, 1.0, 1e-5);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(s.inertia[k] / (0.4 * rho * V * r * r), 1.0, 1e-5) << "I = 2/5 m r^2";
  EXPECT_NEAR(s.centre_of_mass.y, -0.2, 1e-9);
}

TEST(RigidBody, TwoOverlappingSpheresMatchTheSolidOfRevolution)
{
  // Reference: the union is a solid of revolution about the line of centres with profile
  // rho(x) = max over spheres of sqrt(r^2 - (x - c)^2); I_axial = int rho_d pi/2 rho^4 dx,
  // I_transverse = int rho_d pi rho^2 (rho^2/4 + (x - x_com)^2) dx, by a fine midpoint rule.
  const double r1 = 0.02, r2 = 0.015, d = 0.025, rho = 1000;
  const Vec3 axis = normalized(Vec3{1, 2, -1});
  const ClumpShape s = clump_mass_properties({{0, 0, 0}, d * axis}, {r1, r2}, rho);
  EXPECT_NEAR(s.volume / two_sphere_union_volume(r1, r2, d), 1.0, 1e-5) << "lens formula";
  const int n = 400000;
  const double x0 = -r1, x1 = d + r2, h = (x1 - x0) / n;
  double V = 0, Sx = 0;
  std::vector<double> prof(n);
  for (int i = 0; i < n; ++i)
  {
    const double x = x0 + (i + 0.5) * h;
    const double a = r1 * r1 - x * x, b = r2 * r2 - (x - d) * (x - d);
    const double p2 = std::max({a, b, 0.0});
    prof[i] = p2;
    V += pi * p2 * h;
    Sx += pi * p2 * x * h;
  }
  const double xc = Sx / V;
  double Ia = 0, It = 0;
  for (int i = 0; i < n; ++i)
  {
    const double x = x0 + (i + 0.5) * h;
    Ia += rho * 0.5 * pi * prof[i] * prof[i] * h;
    It += rho * pi * prof[i] * (prof[i] / 4 + (x - xc) * (x - xc)) * h;
  }
  EXPECT_NEAR(s.inertia[0] / Ia, 1.0, 1e-4) << "axial moment (smallest)";
  EXPECT_NEAR(s.inertia[1] / It, 1.0, 1e-4) << "transverse moments";
  EXPECT_NEAR(s.inertia[2] / It, 1.0, 1e-4);
  EXPECT_NEAR(norm(s.centre_of_mass - xc * axis), 0.0, 1e-8) << "centre of mass on the axis";
  // The principal frame's first axis is the line of centres.
  const Vec3 a = s.orientation.rotate({1, 0, 0});
  EXPECT_NEAR(std::abs(dot(a, axis)), 1.0, 1e-8);
}

TEST(RigidBody, SixSphereTuberIsConvergedAndOrientationIndependent)
{
  // Six spheres on a line, tip radius 21.4 mm, length 74.8 mm (Paper 1, Table 1 layout).
  std::vector<Vec3> c;
  std::vector<double> r;
  for (int k = 0; k < 6; ++k)
  {
    c.push_back({-0.0160 + 0.0064 * k, 0, 0});
    r.push_back(k == 0 || k == 5 ? 0.0214 : 0.0240);
  }
  const ClumpShape a = clump_mass_properties(c, r, 1080, 1e-6);
  EXPECT_LT(a.resolution, 8192) << "converged";
  const Quaternion q = Quaternion::about(normalized(Vec3{0.3, -1, 2}), 1.1);
  std::vector<Vec3> cr;
  for (const Vec3& x : c)
    cr.push_back(q.rotate(x) + Vec3{0.5, 0.1, -0.2});
  const ClumpShape b = clump_mass_properties(cr, r, 1080, 1e-6);
  // Each integration stops when a doubling changes the result by < 1e-6, which bounds its error
  // by ~2e-6 (midpoint rule, O(h^1.5) at the surface): two orientations agree within 5e-6.
  EXPECT_NEAR(b.mass / a.mass, 1.0, 5e-6) << "mass does not depend on the orientation";
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(b.inertia[k] / a.inertia[k], 1.0, 1e-5);
  EXPECT_GT(a.inertia[2], a.inertia[0]);
}

TEST(RigidBody, TorqueFreeAsymmetricTopConservesAndFlips)
{
  // I = (1, 2, 3) kg m^2, spun mostly about the intermediate axis: |L| and the energy are
  // conserved to 1e-6 relative over 1e5 steps and the spin about axis 2 reverses (Dzhanibekov).
  const Vec3 I{1, 2, 3};
  Quaternion q;
  Vec3 L{1e-3, 2.0, 1e-3}; // body frame
  const Vec3 Lw0 = q.rotate(L);
  auto energy = [&](const Vec3& l) { return 0.5 * (l.x * l.x / I.x + l.y * l.y / I.y + l.z * l.z / I.z); };
  const double T0 = energy(L);
  const double dt = 1e-3;
  int flips = 0;
  double sign = 1, max_dT = 0, max_dL = 0;
  for (int k = 0; k < 100000; ++k)
  {
    rotate_free(q, L, I, dt);
    max_dT = std::max(max_dT, std::abs(energy(L) - T0) / T0);
    max_dL = std::max(max_dL, norm(q.rotate(L) - Lw0) / norm(Lw0));
    if (L.y * sign < 0)
      ++flips, sign = -sign;
  }
  EXPECT_LT(max_dT, 1e-6) << "kinetic energy";
  EXPECT_LT(max_dL, 1e-6) << "world angular momentum";
  EXPECT_GE(flips, 2) << "the intermediate axis is unstable";
  std::printf("  max |dT|/T = %.2e, max |dL|/|L| = %.2e, %d flips in 100 s\n", max_dT, max_dL, flips);
}

TEST(RigidBody, StableAxesDoNotFlip)
{
  const Vec3 I{1, 2, 3};
  for (int axis : {0, 2})
  {
    Quaternion q;
    Vec3 L{1e-3, 1e-3, 1e-3};
    L[axis] = 2.0;
    for (int k = 0; k < 100000; ++k)
    {
      rotate_free(q, L, I, 1e-3);
      ASSERT_GT(L[axis], 1.9) << "rotation about the axis of the " << (axis == 0 ? "smallest" : "largest")
                              << " moment is stable";
    }
  }
}
