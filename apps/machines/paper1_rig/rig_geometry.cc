#include "machines/paper1_rig/rig_geometry.h"
#include "util/angles.h"

#include "util/input_error.h"
#include "util/text.h"

#include "dem/rigid_body.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace tuberflow::apps
{
namespace
{
using util::pi;
using util::rad;
} // namespace

RigLayout rig_layout(const Paper1RigSpec& r)
{
  RigLayout g;
  const double a = rad(r.head_angle_deg), b = rad(r.plate_angle_deg);
  g.along = {std::cos(a), 0, std::sin(a)};
  g.up = {-std::sin(a), 0, std::cos(a)};
  g.head_axis = {0, 0, r.base_height};
  g.tail_axis = g.head_axis - r.belt_length * g.along;
  // Plate: upper edge at (offset, top height), sloping down in +x at the plate angle.
  g.plate_down = {std::cos(b), 0, -std::sin(b)};
  const dem::Vec3 top{r.plate_top_offset, 0, r.plate_top_height};
  g.plate_centre = top + (0.5 * r.plate_length) * g.plate_down;
  g.plate_normal = {std::sin(b), 0, std::cos(b)};
  g.plate_low_x = top.x + r.plate_length * std::cos(b);
  g.plate_low_z = top.z - r.plate_length * std::sin(b);
  // Retention box inside; its near side is open (the plate's lower edge reaches over it).
  const double x0 = g.plate_low_x - r.box_overhang;
  g.retention = {{x0, -0.5 * r.box_width, r.box_floor_height},
                 {x0 + r.box_length, 0.5 * r.box_width, r.box_floor_height + r.box_height}};
  // Rolling down the plate (+x on a surface with normal ~ +z) is a positive spin about +y.
  g.spin_axis = {0, 1, 0};
  const double half_y = 0.5 * std::max({r.belt_width, r.box_width, r.plate_width}) + 0.1;
  const double reach = r.sprocket_radius + 0.5 * r.rod_diameter;
  const double x_lo = std::min(g.tail_axis.x - reach - 0.3, x0 - 0.1);
  const double x_hi = std::max(x0 + r.box_length, g.plate_low_x) + 0.1;
  const double z_hi = g.head_axis.z + reach + r.side_wall_height + 0.6;
  g.domain = {{x_lo, -half_y, 0.0}, {x_hi, half_y, z_hi}};
  return g;
}

dem::Wall strap_wall(const Paper1RigSpec& r, int material)
{
  const std::string key = "Paper1 rig/strap surface file = '" + r.strap_surface_file + "'";
  dem::MeshGeometry m;
  try
  {
    m = dem::read_stl(r.strap_surface_file);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(key + ": " + e.what());
  }
  dem::Vec3 lo, hi;
  m.bounds(lo, hi);
  // The strap is clamped at both sprockets: it starts at the tail's (1 mm) and its unstretched
  // length is at most the strand's (the part's pre-stretch brings its end to the head's).
  constexpr double fit = 1e-3;           // [m]
  constexpr double least_length = 0.9;   // of the strand: a pre-stretch below 11 %
  if (std::abs(lo.x) > fit || hi.x > r.belt_length + fit || hi.x < least_length * r.belt_length ||
      std::abs(hi.z) > fit)
    throw InputError(key + ": the strap spans x = " + util::num(lo.x) + " .. " + util::num(hi.x) +
                     " m with its top at z = " + util::num(hi.z) + " m; it must start at x = 0 "
                     "and reach 0.9 to 1 x belt length = " + util::num(r.belt_length) +
                     " m (unstretched), with its top face at z = 0 (within 1 mm)");
  if (hi.y - lo.y > r.belt_width + fit)
    throw InputError(key + ": the strap is " + util::num(hi.y - lo.y) +
                     " m wide, wider than the belt (" + util::num(r.belt_width) + " m)");
  const RigLayout g = rig_layout(r);
  // Body x -> along, y -> y, z -> up (a proper rotation: y x up = along); origin at the tail
  // sprocket's upper tangent point lowered by a rod radius (the rods' lowest line).
  dem::Kinematics placed;
  placed.placed = true;
  const dem::Vec3 ey{0, 1, 0};
  for (int i = 0; i < 3; ++i)
    placed.placement_R.m[i][0] = g.along[i], placed.placement_R.m[i][1] = ey[i],
    placed.placement_R.m[i][2] = g.up[i];
  placed.placement_c = g.tail_axis + (r.sprocket_radius - 0.5 * r.rod_diameter) * g.up;
  dem::Wall w(Paper1RigSpec::strap_wall, std::move(m), material, placed);
  w.collides = false;
  return w;
}

RigWalls rig_walls(const Paper1RigSpec& r, int belt_material, int plate_material, int box_material)
{
  const RigLayout g = rig_layout(r);
  RigWalls out;
  const double rod_r = 0.5 * r.rod_diameter;
  dem::RodBeltGeometry belt;
  belt.path.c1 = g.tail_axis;
  belt.path.c2 = g.head_axis;
  belt.path.plane_normal = {0, -1, 0}; // upper strand on the +up side: (0,-1,0) x along = up
  belt.path.radius = r.sprocket_radius;
  // rod speed along the path, v_rod = (1 - s) v_B: slip s of the belt on its drive
  belt.path.speed = (1 - r.belt_slip) * r.belt_speed;
  belt.rod_radius = rod_r;
  belt.half_width = 0.5 * r.belt_width;
  belt.n_rods = std::max(3, static_cast<int>(std::lround(belt.path.length() / r.rod_pitch)));
  belt.start_time = r.start_delay;
  out.walls.emplace_back("belt", belt, belt_material, dem::Kinematics{});

  // Side walls from below the sprockets to side_wall_height above the rods.
  const dem::Vec3 mid = 0.5 * (g.tail_axis + g.head_axis);
  const double bottom = -(r.sprocket_radius + rod_r),
               top = r.sprocket_radius + rod_r + r.side_wall_height;
  for (int side : {-1, 1})
  {
    dem::PlateGeometry w;
    w.normal = {0, -static_cast<double>(side), 0};
    w.u_axis = g.along;
    w.centre = mid + (0.5 * (top + bottom)) * g.up + dem::Vec3{0, side * 0.5 * r.belt_width, 0};
    w.half_u = 0.5 * r.belt_length + r.sprocket_radius + rod_r;
    w.half_v = 0.5 * (top - bottom);
    out.walls.emplace_back(side < 0 ? "belt_side_left" : "belt_side_right", w, belt_material,
                           dem::Kinematics{});
  }

  dem::PlateGeometry plate;
  plate.centre = g.plate_centre;
  plate.normal = g.plate_normal;
  plate.u_axis = g.plate_down;
  plate.half_u = 0.5 * r.plate_length;
  plate.half_v = 0.5 * r.plate_width;
  if (out.walls.size() != static_cast<std::size_t>(RigWalls::plate_wall))
    throw std::logic_error("rig_walls: the impact plate must be wall RigWalls::plate_wall");
  out.walls.emplace_back("impact_plate", plate, plate_material, dem::Kinematics{});

  const dem::Box& b = g.retention;
  const dem::Vec3 c = 0.5 * (b.lo + b.hi), e = b.hi - b.lo;
  auto box_plate = [&](const char* name, const dem::Vec3& centre, const dem::Vec3& n,
                       const dem::Vec3& u, double hu, double hv)
  {
    dem::PlateGeometry p;
    p.centre = centre, p.normal = n, p.u_axis = u, p.half_u = hu, p.half_v = hv;
    out.walls.emplace_back(name, p, box_material, dem::Kinematics{});
  };
  box_plate("box_floor", {c.x, c.y, b.lo.z}, {0, 0, 1}, {1, 0, 0}, 0.5 * e.x, 0.5 * e.y);
  box_plate("box_far_wall", {b.hi.x, c.y, c.z}, {-1, 0, 0}, {0, 1, 0}, 0.5 * e.y, 0.5 * e.z);
  box_plate("box_side_left", {c.x, b.lo.y, c.z}, {0, 1, 0}, {1, 0, 0}, 0.5 * e.x, 0.5 * e.z);
  box_plate("box_side_right", {c.x, b.hi.y, c.z}, {0, -1, 0}, {1, 0, 0}, 0.5 * e.x, 0.5 * e.z);
  return out;
}

namespace
{
/// The reference tuber, scaled to each tuber's mass: the six-sphere clump of Table 1 at the
/// reference mass, or one sphere of the mean mass.
dem::ClumpShape reference_shape(const Paper1RigSpec& r, const dem::TuberModel& model,
                                double density)
{
  dem::ClumpShape mean;
  if (r.shape == Paper1RigSpec::Shape::clump)
  {
    try
    {
      dem::TuberModel reference = model;
      reference.mean_mass = r.reference_mass;
      return dem::mean_tuber(reference);
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError(std::string("Paper1 rig: ") + e.what());
    }
  }
  const double R = std::cbrt(3.0 * model.mean_mass / (4.0 * pi * density));
  mean.offsets = {{0, 0, 0}};
  mean.radii = {R};
  mean.mass = model.mean_mass;
  mean.volume = model.mean_mass / density;
  const double I = 0.4 * model.mean_mass * R * R;
  mean.inertia = {I, I, I};
  return mean;
}

/// Compact placement: one tuber per square cell of the largest tuber's length (any heading fits),
/// rows along the belt, layers one above the other (odd layers shifted by half a cell, into the
/// hollows).
struct Placement
{
  double d_along = 0, d_across = 0, diameter = 0, base = 0;
  int n_across = 0, per_layer = 0;
};

Placement placement(const Paper1RigSpec& r, const dem::ClumpShape& mean, double largest_mass)
{
  // Room for the largest tuber (masses are truncated at 2 sigma, then shifted to the set's mean).
  const double s_max = std::cbrt(largest_mass / mean.mass);
  double x_min = 0, x_max = 0, r_max = 0;
  for (std::size_t m = 0; m < mean.offsets.size(); ++m)
  {
    x_min = std::min(x_min, mean.offsets[m].x - mean.radii[m]);
    x_max = std::max(x_max, mean.offsets[m].x + mean.radii[m]);
    r_max = std::max(r_max, mean.radii[m]);
  }
  const double length = s_max * (x_max - x_min);
  Placement p;
  p.diameter = s_max * 2 * r_max;
  p.d_along = length + r.placement_gap, p.d_across = length + r.placement_gap;
  p.n_across = static_cast<int>(std::floor(r.belt_width / p.d_across));
  const int n_along = static_cast<int>(std::floor(r.fill_length / p.d_along - 0.5));
  if (p.n_across < 1 || n_along < 1)
    throw InputError("Paper1 rig: the fill region (fill length " + std::to_string(r.fill_length) +
                     " m x belt width " + std::to_string(r.belt_width) +
                     " m) cannot hold one row of tubers " + std::to_string(length) + " m long");
  p.per_layer = p.n_across * n_along;
  const int layers = (r.tuber_count + p.per_layer - 1) / p.per_layer;
  if (layers * (p.diameter + r.placement_gap) > r.side_wall_height + 0.5 * p.diameter)
    throw InputError(
        "Paper1 rig: " + std::to_string(r.tuber_count) + " tubers need " + std::to_string(layers) +
        " layers on the fill region, higher than the side walls; increase Paper1 rig/fill length");
  p.base = r.sprocket_radius + 0.5 * r.rod_diameter + 0.5 * p.diameter + r.placement_gap;
  return p;
}
} // namespace

std::pair<dem::BodyStore, dem::ParticleStore> rig_tubers(const Paper1RigSpec& r, int material,
                                                         double density, dem::GlobalId first_body,
                                                         dem::GlobalId first_sphere)
{
  const RigLayout g = rig_layout(r);
  dem::TuberModel model = r.tuber;
  model.density = density;
  const dem::ClumpShape mean = reference_shape(r, model, density);
  const auto masses = dem::tuber_masses(r.tuber_count, model.mean_mass, model.mass_std, r.seed);
  const Placement p = placement(r, mean, *std::max_element(masses.begin(), masses.end()));
  // Random heading in the belt plane and random roll about the long axis.
  std::mt19937_64 rng(r.seed + 7919);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * pi);
  // Body x (long axis) -> the belt plane: first roll about x, then heading about the belt normal,
  // then the belt's inclination about y.
  const dem::Quaternion incline = dem::Quaternion::about({0, 1, 0}, -rad(r.head_angle_deg));

  dem::BodyStore bodies;
  dem::ParticleStore members;
  dem::GlobalId sphere_id = first_sphere;
  for (int k = 0; k < r.tuber_count; ++k)
  {
    const int layer = k / p.per_layer, in_layer = k % p.per_layer;
    const int row = in_layer / p.n_across, col = in_layer % p.n_across;
    const double xi = r.fill_start + (row + 0.5 + 0.5 * (layer % 2)) * p.d_along;
    const double eta = (col - 0.5 * (p.n_across - 1)) * p.d_across;
    const double zeta = p.base + layer * (p.diameter + r.placement_gap);
    const dem::Vec3 x = g.tail_axis + xi * g.along + dem::Vec3{0, eta, 0} + zeta * g.up;
    const double roll = angle(rng), heading = angle(rng);
    dem::Quaternion q = incline * dem::Quaternion::about({0, 0, 1}, heading) *
                        dem::Quaternion::about({1, 0, 0}, roll);
    q.normalize();
    const dem::ClumpShape t = dem::scale_to_mass(mean, masses[k]);
    const dem::GlobalId id = first_body + k;
    bodies.push_back(id, t.mass, t.inertia, x, {}, q, {});
    for (std::size_t m = 0; m < t.offsets.size(); ++m)
    {
      members.push_back_sphere(sphere_id++, material, t.radii[m], t.mass,
                               x + q.rotate(t.offsets[m]), {}, {});
      members.clump.back() = id;
      members.body_offset.back() = t.offsets[m];
    }
  }
  members.n_owned = members.size();
  return {bodies, members};
}
} // namespace tuberflow::apps
