#include "machines/paper2_agglomerate/agglomerate_geometry.h"
#include "util/text.h"
#include "util/angles.h"

#include "util/input_error.h"

#include "dem/rigid_body.h"
#include "dem/tuber.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace tuberflow::apps
{
namespace
{
using util::pi;
/// Room around the trough in the simulation box (particles leaving the box are removed) [m].
constexpr double domain_margin = 0.05;

using util::num;
} // namespace

dem::Box agglomerate_domain(const Paper2AgglomerateSpec& a)
{
  return {{-domain_margin, -0.5 * a.trough_width - domain_margin, -domain_margin},
          {a.trough_length + domain_margin, 0.5 * a.trough_width + domain_margin,
           a.trough_height + domain_margin}};
}

std::vector<dem::Wall> trough_walls(const Paper2AgglomerateSpec& a, int material)
{
  const double L = a.trough_length, hw = 0.5 * a.trough_width;
  const dem::Kinematics still;
  std::vector<dem::Wall> w;
  w.emplace_back("trough_floor", dem::PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, material, still);
  w.emplace_back("trough_x0", dem::PlaneGeometry{{0, 0, 0}, {1, 0, 0}}, material, still);
  w.emplace_back("trough_x1", dem::PlaneGeometry{{L, 0, 0}, {-1, 0, 0}}, material, still);
  w.emplace_back("trough_y0", dem::PlaneGeometry{{0, -hw, 0}, {0, 1, 0}}, material, still);
  w.emplace_back("trough_y1", dem::PlaneGeometry{{0, hw, 0}, {0, -1, 0}}, material, still);
  return w;
}

dem::Wall load_plane(const Paper2AgglomerateSpec&, int material, double z)
{
  // A half-space (not a thin mesh): a sphere pressed beyond it is still pushed back, never through.
  return dem::Wall("load_plane", dem::PlaneGeometry{{0, 0, z}, {0, 0, -1}}, material,
                   dem::Kinematics{});
}

void drive_load_plane(dem::Wall& plane, double z, double v_down)
{
  std::get<dem::PlaneGeometry>(plane.geometry()).point = {0, 0, z};
  plane.driven_velocity = {0, 0, -v_down};
}

namespace
{
const std::string sec = "Paper2 agglomerate/";

/// The soil lattice: sites 2 R (1 + gap/2) apart, the first `first` from the walls, jittered by
/// up to gap R / 4 per axis; potatoes and walls are kept `clearance` = gap R / 2 from the soil.
struct SoilLattice
{
  double R, clearance, spacing, jitter, first;
  dem::Vec3 lo;
  long n[3];
  long per_layer;
};

SoilLattice soil_lattice(const Paper2AgglomerateSpec& a)
{
  SoilLattice L;
  L.R = a.soil_radius;
  L.clearance = 0.5 * a.placement_gap * L.R; // smallest placed gap to walls and potatoes
  L.spacing = 2.0 * L.R * (1.0 + 0.5 * a.placement_gap);
  L.jitter = 0.25 * a.placement_gap * L.R;
  L.first = L.R + 0.5 * a.placement_gap * L.R; // first site's distance from a wall
  L.lo = {0, -0.5 * a.trough_width, 0};
  const dem::Vec3 extent{a.trough_length, a.trough_width, a.trough_height};
  for (int d = 0; d < 3; ++d)
    L.n[d] = static_cast<long>(std::floor((extent[d] - 2.0 * L.first) / L.spacing)) + 1;
  L.per_layer = L.n[0] * L.n[1];
  return L;
}

/// The potatoes' member spheres, to keep the soil sites clear of them.
struct PlacedSpheres
{
  std::vector<dem::Vec3> x;
  std::vector<double> r;
  std::vector<int> potato;
};

/// The Paper 1 tuber at the reference mass (scaled to each potato's mass).
dem::ClumpShape reference_potato(const Paper2AgglomerateSpec& a, double density)
{
  dem::TuberModel model;
  model.length = a.tuber_length;
  model.tip_radius = a.tuber_tip_radius;
  model.mean_mass = a.tuber_reference_mass;
  model.density = density;
  try
  {
    return dem::mean_tuber(model);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(sec + "tuber length / tip radius / reference mass: " + e.what());
  }
}

/// Checks member sphere (x, r) of potato k (m kg, shape t) against the trough and the others.
void check_potato_sphere(const Paper2AgglomerateSpec& a, const SoilLattice& L,
                         const PlacedSpheres& placed, int k, double m, const dem::ClumpShape& t,
                         const dem::Vec3& x, double r)
{
  const bool inside = x.x - r >= L.clearance && x.x + r <= a.trough_length - L.clearance &&
                      std::abs(x.y) + r <= 0.5 * a.trough_width - L.clearance &&
                      x.z + r <= a.trough_height;
  if (!inside)
    throw InputError(
        sec + "potato mass max = " + num(a.potato_mass_max) + ": potato " + std::to_string(k + 1) +
        " (" + num(m) + " kg, length " +
        num(t.offsets.empty() ? 0
                              : norm(t.offsets.front() - t.offsets.back()) + 2 * t.radii.front()) +
        " m) does not fit in the trough (length " + num(a.trough_length) + " m / " +
        std::to_string(a.potato_count) + " potatoes, width " + num(a.trough_width) + " m, height " +
        num(a.trough_height) + " m): lower the masses or enlarge the trough");
  for (std::size_t o = 0; o < placed.x.size(); ++o)
    if (placed.potato[o] != k && norm(x - placed.x[o]) < r + placed.r[o] + L.clearance)
      throw InputError(sec + "potato count = " + std::to_string(a.potato_count) + ": potatoes " +
                       std::to_string(placed.potato[o] + 1) + " and " + std::to_string(k + 1) +
                       " overlap in a trough of length " + num(a.trough_length) +
                       " m; use fewer potatoes or a longer trough");
}

/// Potatoes: masses uniform in [min, max], random orientations, centres equally spaced along x on
/// the trough's mid-line at potato_height_fraction of the soil's estimated fill height.
void place_potatoes(const Paper2AgglomerateSpec& a, const SoilLattice& L, int material,
                    double density, std::mt19937_64& rng, AgglomerateFill& out,
                    PlacedSpheres& placed)
{
  const dem::ClumpShape mean =
      a.potato_count > 0 ? reference_potato(a, density) : dem::ClumpShape{};
  std::uniform_real_distribution<double> mass_dist(a.potato_mass_min, a.potato_mass_max);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double fill_estimate =
      std::min(std::ceil(double(a.soil_count) / double(L.per_layer)) * L.spacing, a.trough_height);
  dem::GlobalId sphere_id = a.soil_count + 1;
  for (int k = 0; k < a.potato_count; ++k)
  {
    const double m = a.potato_mass_min == a.potato_mass_max ? a.potato_mass_min : mass_dist(rng);
    dem::Quaternion q{n01(rng), n01(rng), n01(rng), n01(rng)}; // uniform random orientation
    q.normalize();
    const dem::ClumpShape t = dem::scale_to_mass(mean, m);
    double below = 0; // depth of the lowest sphere bottom below the centre
    for (std::size_t s = 0; s < t.offsets.size(); ++s)
      below = std::max(below, t.radii[s] - q.rotate(t.offsets[s]).z);
    const double z = std::max(a.potato_height_fraction * fill_estimate, below + L.clearance);
    const dem::Vec3 X{a.trough_length * (k + 0.5) / a.potato_count, 0.0, z};
    for (std::size_t s = 0; s < t.offsets.size(); ++s)
    {
      const dem::Vec3 x = X + q.rotate(t.offsets[s]);
      const double r = t.radii[s];
      check_potato_sphere(a, L, placed, k, m, t, x, r);
      placed.x.push_back(x), placed.r.push_back(r), placed.potato.push_back(k);
      out.potato_spheres.push_back_sphere(sphere_id++, material, r, t.mass, x, {}, {});
      out.potato_spheres.clump.back() = k + 1;
      out.potato_spheres.body_offset.back() = t.offsets[s];
      out.fill_top = std::max(out.fill_top, x.z + r);
    }
    out.potatoes.push_back(k + 1, t.mass, t.inertia, X, {}, q, {});
    out.potato_masses.push_back(m);
  }
  out.potato_spheres.n_owned = out.potato_spheres.size();
}

/// Soil: lattice sites from the floor up, skipping those too close to a potato.
void place_soil(const Paper2AgglomerateSpec& a, const SoilLattice& L, int material, double density,
                std::mt19937_64& rng, const PlacedSpheres& placed, AgglomerateFill& out)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double R = L.R;
  const double mass = 4.0 / 3.0 * pi * R * R * R * density;
  out.soil.reserve(static_cast<std::size_t>(a.soil_count));
  dem::GlobalId id = 1;
  for (long site = 0; site < L.per_layer * L.n[2] && id <= a.soil_count; ++site)
  {
    const long i = site % L.n[0], j = (site / L.n[0]) % L.n[1], l = site / L.per_layer;
    dem::Vec3 x{L.lo.x + L.first + i * L.spacing, L.lo.y + L.first + j * L.spacing,
                L.lo.z + L.first + l * L.spacing};
    x += dem::Vec3{L.jitter * u(rng), L.jitter * u(rng), L.jitter * u(rng)};
    bool free = true;
    for (std::size_t o = 0; o < placed.x.size() && free; ++o)
      free = norm(x - placed.x[o]) >= R + placed.r[o] + L.clearance;
    if (!free)
      continue;
    out.soil.push_back_sphere(id++, material, R, mass, x, {}, {});
    out.fill_top = std::max(out.fill_top, x.z + R);
  }
  if (id <= a.soil_count)
    throw InputError(sec + "soil count = " + std::to_string(a.soil_count) +
                     " does not fit: the trough (" + num(a.trough_length) + " x " +
                     num(a.trough_width) + " x " + num(a.trough_height) + " m) holds only " +
                     std::to_string(id - 1) + " soil spheres of radius " + num(R) +
                     " m on the placement lattice (spacing " + num(L.spacing) + " m) around the " +
                     std::to_string(a.potato_count) +
                     " potatoes; reduce the soil count or raise the trough height");
  out.soil.n_owned = out.soil.size();
}
} // namespace

AgglomerateFill make_agglomerate_fill(const Paper2AgglomerateSpec& a, int soil_material,
                                      double soil_density, int potato_material,
                                      double potato_density)
{
  AgglomerateFill out;
  const SoilLattice L = soil_lattice(a);
  std::mt19937_64 rng(a.seed);
  PlacedSpheres placed;
  place_potatoes(a, L, potato_material, potato_density, rng, out, placed);
  place_soil(a, L, soil_material, soil_density, rng, placed, out);
  return out;
}
} // namespace tuberflow::apps
