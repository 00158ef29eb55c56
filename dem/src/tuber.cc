#include "dem/tuber.h"

#include "dem/memo.h"

#include <algorithm>
#include <array>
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
/// Exact volume of the union of spheres centred on one line (x positions c, radii r): the cross
/// section at x is the disc of radius^2 = max_i (r_i^2 - (x - c_i)^2), a single parabola between
/// consecutive breakpoints (sphere ends and pairwise parabola crossings), integrated in closed form.
double collinear_union_volume(const std::vector<double>& c, const std::vector<double>& r)
{
  constexpr double pi = 3.14159265358979323846;
  std::vector<double> x;
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    x.push_back(c[i] - r[i]), x.push_back(c[i] + r[i]);
    for (std::size_t j = i + 1; j < c.size(); ++j)
      if (c[j] != c[i]) // r_i^2 - (x - c_i)^2 = r_j^2 - (x - c_j)^2
        x.push_back((r[i] * r[i] - r[j] * r[j] + c[j] * c[j] - c[i] * c[i]) / (2 * (c[j] - c[i])));
  }
  std::sort(x.begin(), x.end());
  double v = 0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k)
  {
    const double a = x[k], b = x[k + 1], mid = 0.5 * (a + b);
    int best = -1;
    double best_r2 = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (const double r2 = r[i] * r[i] - (mid - c[i]) * (mid - c[i]); r2 > best_r2)
        best_r2 = r2, best = static_cast<int>(i);
    if (best < 0)
      continue;
    // pi * integral_a^b (r^2 - (x - c)^2) dx
    const double ci = c[best], ri = r[best];
    v += pi * (ri * ri * (b - a) - (std::pow(b - ci, 3) - std::pow(a - ci, 3)) / 3.0);
  }
  return v;
}
} // namespace

namespace
{
ClumpShape solve_mean_tuber(const TuberModel& m);
}

ClumpShape mean_tuber(const TuberModel& m)
{
  // A pure function of the model's length, tip radius, mean mass and density whose converged
  // integration costs ~0.15 s: remembered for the process (a sweep or validation loop builds
  // hundreds of cases of the same tuber in one process; the shape is the same bits either way).
  static Memo<std::array<double, 4>, ClumpShape> known;
  return known.get({m.length, m.tip_radius, m.mean_mass, m.density}, [&] { return solve_mean_tuber(m); });
}

namespace
{
ClumpShape solve_mean_tuber(const TuberModel& m)
{
  if (!(m.length > 2 * m.tip_radius))
    throw std::invalid_argument("tuber length must exceed twice the tip radius");
  const std::vector<Vec3> c = centres(m);
  auto shape_for = [&](double r_inner) {
    return clump_mass_properties(c, {m.tip_radius, r_inner, r_inner, r_inner, r_inner, m.tip_radius},
                                 m.density, 1e-6);
  };
  // The inner radius solves mass(r_inner) = mean_mass, by bisection on the exact union volume of
  // the collinear spheres (cheap); the mass properties then come from the converged integration.
  std::vector<double> cx;
  for (const auto& p : c)
    cx.push_back(p.x);
  auto mass_for = [&](double r_inner) {
    return m.density * collinear_union_volume(cx, {m.tip_radius, r_inner, r_inner, r_inner, r_inner, m.tip_radius});
  };
  // The inner radius must keep the tips as the ends: r_inner + |x| <= length / 2.
  double lo = 0.5 * m.tip_radius, hi = 0.5 * m.length - std::abs(c[1].x);
  if (mass_for(hi) < m.mean_mass || mass_for(lo) > m.mean_mass)
    throw std::invalid_argument("no six-sphere tuber of this length and tip radius has the requested mass");
  for (int it = 0; it < 60; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    (mass_for(mid) < m.mean_mass ? lo : hi) = mid;
  }
  return shape_for(0.5 * (lo + hi));
}
} // namespace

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
