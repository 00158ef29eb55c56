// The Paper 1 tuber (Table 1) and its size spread (Eq. 1).
#include "test_util.h"

#include "dem/tuber.h"

#include <cmath>
#include <numeric>

using namespace tuberflow::dem;

namespace
{
/// Extent of the clump along its principal x axis (the long axis).
double length(const ClumpShape& s)
{
  double lo = 1e9, hi = -1e9;
  for (std::size_t k = 0; k < s.offsets.size(); ++k)
  {
    lo = std::min(lo, s.offsets[k].x - s.radii[k]);
    hi = std::max(hi, s.offsets[k].x + s.radii[k]);
  }
  return hi - lo;
}
} // namespace

TEST(Tuber, MeanTuberHasTheMassLengthAndTipRadiusOfTable1)
{
  const TuberModel m;
  const ClumpShape t = mean_tuber(m);
  EXPECT_NEAR(t.mass / 0.1199, 1.0, 1e-5) << "119.9 g";
  EXPECT_NEAR(length(t), 0.0748, 1e-6) << "74.8 mm";
  EXPECT_NEAR(t.radii.front(), 0.0214, 1e-12) << "tip radius 21.4 mm";
  EXPECT_EQ(t.offsets.size(), 6u);
  EXPECT_LT(t.inertia[0], t.inertia[1]) << "elongated: smallest moment about the long axis";
  std::printf("  mean tuber: inner radius %.2f mm, I = (%.3e, %.3e, %.3e) kg m^2\n", 1e3 * t.radii[1],
              t.inertia[0], t.inertia[1], t.inertia[2]);
}

TEST(Tuber, MassScalingReproducesTheSpreadOfTable1ViaEquation1)
{
  // sigma_{l,r} = mu_{l,r} ((1 +- sigma_m / mu_m)^(1/3) - 1): Table 1 gives length 74.8 +5.8/-6.8 mm
  // and tip radius 21.4 +1.7/-2.0 mm for sigma_m = 30 g.
  const TuberModel m;
  const ClumpShape t = mean_tuber(m);
  const ClumpShape heavy = scale_to_mass(t, m.mean_mass + m.mass_std);
  const ClumpShape light = scale_to_mass(t, m.mean_mass - m.mass_std);
  EXPECT_NEAR(1e3 * (length(heavy) - length(t)), 5.8, 0.05);
  EXPECT_NEAR(1e3 * (length(light) - length(t)), -6.8, 0.05);
  EXPECT_NEAR(1e3 * (heavy.radii.front() - t.radii.front()), 1.7, 0.05);
  EXPECT_NEAR(1e3 * (light.radii.front() - t.radii.front()), -2.0, 0.05);
  // Scaling is exact: the scaled clump's own integration gives the same mass and inertia.
  std::vector<Vec3> c;
  for (const Vec3& o : heavy.offsets)
    c.push_back(o);
  const ClumpShape direct = clump_mass_properties(c, heavy.radii, m.density);
  EXPECT_NEAR(direct.mass / heavy.mass, 1.0, 5e-6);
  EXPECT_NEAR(direct.inertia[2] / heavy.inertia[2], 1.0, 5e-5);
}

TEST(Tuber, PotatoSetsAreReproducibleWithTheirAverageMass)
{
  const std::vector<double> a = tuber_masses(158, 0.1262, 0.030, 42), b = tuber_masses(158, 0.1262, 0.030, 42);
  EXPECT_EQ(a, b) << "same seed, same set";
  EXPECT_NE(a, tuber_masses(158, 0.1262, 0.030, 43));
  const double mean = std::accumulate(a.begin(), a.end(), 0.0) / a.size();
  EXPECT_NEAR(mean, 0.1262, 1e-12) << "the set's average mass of Table 2";
  double var = 0;
  for (double x : a)
    var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / (a.size() - 1));
  EXPECT_NEAR(sd / 0.030, 0.88, 0.15) << "truncation at 2 sigma leaves ~0.88 sigma";
  for (double x : a)
    EXPECT_GT(x, 0.1262 - 2.2 * 0.030);
}
