#include "dem/tuber.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace tuberflow::dem
{
namespace
{
std::vector<Vec3> centres(const TuberModel& m)
{
  const double half = 0.5 * m.length - m.tip_radius; // end-sphere centres at +-half
  std::vector<Vec3> c;
  for (int k = 0; k < 6; ++k)
    c.push_back({-half + 2.0 * half * k / 5.0, 0, 0});
  return c;
}
} // namespace

ClumpShape mean_tuber(const TuberModel& m)
{
  if (!(m.length > 2 * m.tip_radius))
    throw std::invalid_argument("tuber length must exceed twice the tip radius");
  const std::vector<Vec3> c = centres(m);
  auto shape_for = [&](double r_inner) {
    return clump_mass_properties(c, {m.tip_radius, r_inner, r_inner, r_inner, r_inner, m.tip_radius},
                                 m.density, 1e-6);
  };
  // The inner radius must keep the tips as the ends: r_inner + |x| <= length / 2.
  double lo = 0.5 * m.tip_radius, hi = 0.5 * m.length - std::abs(c[1].x);
  if (shape_for(hi).mass < m.mean_mass || shape_for(lo).mass > m.mean_mass)
    throw std::invalid_argument("no six-sphere tuber of this length and tip radius has the requested mass");
  for (int it = 0; it < 40; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    (shape_for(mid).mass < m.mean_mass ? lo : hi) = mid;
  }
  return shape_for(0.5 * (lo + hi));
}

ClumpShape scale_to_mass(const ClumpShape& shape, double mass)
{
  const double s = std::cbrt(mass / shape.mass);
  ClumpShape out = shape;
  for (auto& o : out.offsets)
    o *= s;
  for (auto& r : out.radii)
    r *= s;
  out.volume *= s * s * s;
  out.mass = mass;
  out.inertia *= s * s * s * s * s;
  out.centre_of_mass *= s;
  return out;
}

std::vector<double> tuber_masses(int count, double mean, double std, std::uint64_t seed)
{
  if (count <= 0 || !(mean > 0) || !(std >= 0))
    throw std::invalid_argument("tuber_masses: count > 0, mean > 0 and std >= 0 required");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> m(count);
  double sum = 0;
  for (double& x : m)
  {
    double z;
    do
      z = normal(rng);
    while (std::abs(z) > 2.0);
    x = mean + std * z;
    sum += x;
  }
  const double shift = mean - sum / count;
  for (double& x : m)
    x += shift;
  return m;
}
} // namespace tuberflow::dem
