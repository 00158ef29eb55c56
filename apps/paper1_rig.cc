#include "paper1_rig.h"

#include "cli.h"
#include "prm_util.h"

#include "dem/rigid_body.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace tuberflow::apps
{
using prm::ParameterHandler;
namespace Patterns = prm::Patterns;
namespace
{
constexpr double pi = 3.14159265358979323846;
double rad(double deg) { return deg * pi / 180.0; }
} // namespace

void declare_rig(ParameterHandler& prm)
{
  prm.enter_subsection("Paper1 rig");
  prm.declare_entry("enable", "false", Patterns::Bool(),
                    "Generate the Paper 1 validation rig (belt, plate, box, tubers, sensors). The "
                    "rig sets the domain itself and needs no Walls or Insertion entries.");
  prm.declare_entry("belt speed", "0.333333333333", Patterns::Double(0.01, 5),
                    "v_B: belt speed [m/s] (Table 2: 20 and 60 m/min = 0.333 and 1 m/s).");
  prm.declare_entry("head angle", "20", Patterns::Double(0, 45),
                    "alpha_B: inclination of the conveyor head [deg] (Table 2: 20 to 27.5 deg).");
  prm.declare_entry("base height", "1.05", Patterns::Double(0.3, 3),
                    "H_B: height of the discharge sprocket axis above the floor [m] (Table 2: "
                    "L = 1.05 m, H = 1.17 m).");
  prm.declare_entry("potato set", "1", Patterns::Anything(), "Label of the potato set (tables, plots).");
  prm.declare_entry("tuber count", "140", Patterns::Integer(1, 5000), "Tubers in the set (Table 2).");
  prm.declare_entry("tuber mean mass", "0.1199", Patterns::Double(0.01, 2),
                    "Average tuber mass of the set [kg] (Table 2; Table 1: 0.1199 kg).");
  prm.declare_entry("tuber mass std", "0.030", Patterns::Double(0, 1),
                    "sigma_m: standard deviation of the tuber mass [kg] (Table 1: 0.030 kg).");
  prm.declare_entry("tuber length", "0.0748", Patterns::Double(0.01, 0.5),
                    "Tuber length at the reference mass [m] (Table 1: 74.8 mm).");
  prm.declare_entry("tuber tip radius", "0.0214", Patterns::Double(0.005, 0.2),
                    "Tip radius at the reference mass [m] (Table 1: 21.4 mm).");
  prm.declare_entry("tuber reference mass", "0.1199", Patterns::Double(0.01, 2),
                    "Mass of the tuber with that length and tip radius [kg] (Table 1: 119.9 g); "
                    "every tuber is this shape scaled to its own mass (Eq. 1).");
  prm.declare_entry("tuber shape", "clump", Patterns::Selection("clump|sphere"),
                    "clump: six-sphere tuber of Table 1; sphere: one sphere of the same mass.");
  prm.declare_entry("seed", "1", Patterns::Integer(0), "Seed of the tuber masses and orientations.");
  prm.declare_entry("tuber material", "potato", Patterns::Anything(), "Material of the tubers (Materials/names).");
  prm.declare_entry("belt material", "steel", Patterns::Anything(), "Material of the rods and side walls.");
  prm.declare_entry("plate material", "steel", Patterns::Anything(), "Material of the impact plate.");
  prm.declare_entry("box material", "steel", Patterns::Anything(), "Material of the retention box.");
  prm.declare_entry("rod diameter", "0.011", Patterns::Double(0.001, 0.1), "Steel rod diameter [m].");
  prm.declare_entry("rod pitch", "0.02785", Patterns::Double(0.005, 0.2),
                    "Rod spacing [m] (paper: 27.85 mm); rounded so that the chain closes.");
  prm.declare_entry("belt width", "0.6", Patterns::Double(0.1, 3), "Rod length = clear belt width [m].");
  prm.declare_entry("belt length", "1.8", Patterns::Double(0.3, 10),
                    "Distance of the tail and discharge sprocket axes along the incline [m].");
  prm.declare_entry("sprocket radius", "0.06", Patterns::Double(0.01, 0.5), "Pitch radius of both sprockets [m].");
  prm.declare_entry("side wall height", "0.25", Patterns::Double(0.01, 2),
                    "Height of the belt's side walls above the rods [m].");
  prm.declare_entry("start delay", "0.2", Patterns::Double(0, 10),
                    "The belt starts after this time, when the placed tubers have settled [s].");
  prm.declare_entry("fill start", "0.1", Patterns::Double(0, 10),
                    "Tubers are placed from this distance past the tail sprocket axis [m].");
  prm.declare_entry("fill length", "0.8", Patterns::Double(0.05, 10),
                    "... over this length of belt, in as many layers as needed [m].");
  prm.declare_entry("placement gap", "0.004", Patterns::Double(0, 0.1), "Clearance between placed tubers [m].");
  prm.declare_entry("plate angle", "45", Patterns::Double(5, 85), "Impact plate inclination [deg] (paper: 45).");
  prm.declare_entry("plate length", "0.6", Patterns::Double(0.05, 5), "Impact plate length along its slope [m].");
  prm.declare_entry("plate width", "0.8", Patterns::Double(0.05, 5), "Impact plate width (y) [m].");
  prm.declare_entry("plate top height", "0.55", Patterns::Double(0.05, 3),
                    "Height of the plate's upper edge above the floor [m].");
  prm.declare_entry("plate top offset", "-0.05", Patterns::Double(-2, 2),
                    "x of the plate's upper edge; the discharge sprocket axis is at x = 0 [m].");
  prm.declare_entry("box length", "0.8", Patterns::Double(0.05, 5), "Retention box inside length (x) [m].");
  prm.declare_entry("box width", "0.9", Patterns::Double(0.05, 5), "Retention box inside width (y) [m].");
  prm.declare_entry("box height", "0.3", Patterns::Double(0.02, 3), "Retention box wall height [m].");
  prm.declare_entry("box floor height", "0.02", Patterns::Double(0.001, 2),
                    "Box floor above the floor z = 0 (the domain's bottom, where fallen tubers leave) [m].");
  prm.declare_entry("box overhang", "0.15", Patterns::Double(0, 5),
                    "The box starts this far (x) before the plate's lower edge [m].");
  prm.declare_entry("check interval", "0.05", Patterns::Double(1e-4, 10),
                    "Time between checks whether every tuber is retained or gone [s].");
  prm.leave_subsection();
}

Paper1RigSpec read_rig(Section& s)
{
  Paper1RigSpec r;
  s.enter("Paper1 rig");
  r.enabled = s.boolean("enable");
  r.belt_speed = s.real("belt speed");
  r.head_angle_deg = s.real("head angle");
  r.base_height = s.real("base height");
  r.potato_set = s.text("potato set");
  r.tuber_count = static_cast<int>(s.integer("tuber count"));
  r.tuber.mean_mass = s.real("tuber mean mass");
  r.tuber.mass_std = s.real("tuber mass std");
  r.tuber.length = s.real("tuber length");
  r.tuber.tip_radius = s.real("tuber tip radius");
  r.reference_mass = s.real("tuber reference mass");
  r.shape = s.text("tuber shape") == "sphere" ? Paper1RigSpec::Shape::sphere : Paper1RigSpec::Shape::clump;
  r.seed = static_cast<std::uint64_t>(s.integer("seed"));
  r.tuber_material = s.text("tuber material");
  r.belt_material = s.text("belt material");
  r.plate_material = s.text("plate material");
  r.box_material = s.text("box material");
  r.rod_diameter = s.real("rod diameter");
  r.rod_pitch = s.real("rod pitch");
  r.belt_width = s.real("belt width");
  r.belt_length = s.real("belt length");
  r.sprocket_radius = s.real("sprocket radius");
  r.side_wall_height = s.real("side wall height");
  r.start_delay = s.real("start delay");
  r.fill_start = s.real("fill start");
  r.fill_length = s.real("fill length");
  r.placement_gap = s.real("placement gap");
  r.plate_angle_deg = s.real("plate angle");
  r.plate_length = s.real("plate length");
  r.plate_width = s.real("plate width");
  r.plate_top_height = s.real("plate top height");
  r.plate_top_offset = s.real("plate top offset");
  r.box_length = s.real("box length");
  r.box_width = s.real("box width");
  r.box_height = s.real("box height");
  r.box_floor_height = s.real("box floor height");
  r.box_overhang = s.real("box overhang");
  r.check_interval = s.real("check interval");
  if (r.enabled)
  {
    if (!(r.tuber.mass_std < 0.5 * r.tuber.mean_mass))
      throw InputError(s.path("tuber mass std") + " = " + s.text("tuber mass std") +
                       " must be below half the mean mass (" + s.text("tuber mean mass") + ")");
    if (!(r.tuber.length > 2 * r.tuber.tip_radius))
      throw InputError(s.path("tuber length") + " = " + s.text("tuber length") +
                       " must exceed twice the tip radius (" + s.text("tuber tip radius") + ")");
    if (!(r.rod_pitch > r.rod_diameter))
      throw InputError(s.path("rod pitch") + " = " + s.text("rod pitch") +
                       " must exceed the rod diameter (" + s.text("rod diameter") + ")");
    if (r.fill_start + r.fill_length > r.belt_length)
      throw InputError(s.path("fill length") + " = " + s.text("fill length") + " plus fill start (" +
                       s.text("fill start") + ") exceeds the belt length (" + s.text("belt length") + ")");
    const double tail_z = r.base_height - r.belt_length * std::sin(rad(r.head_angle_deg));
    if (tail_z - r.sprocket_radius <= 0)
      throw InputError(s.path("belt length") + " = " + s.text("belt length") + ": at a head angle of " +
                       s.text("head angle") + " deg the tail sprocket would be below the floor");
    if (r.plate_top_height >= r.base_height)
      throw InputError(s.path("plate top height") + " = " + s.text("plate top height") +
                       " must be below the base height (" + s.text("base height") + ")");
  }
  s.leave();
  return r;
}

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
  belt.path.speed = r.belt_speed;
  belt.rod_radius = rod_r;
  belt.half_width = 0.5 * r.belt_width;
  belt.n_rods = std::max(3, static_cast<int>(std::lround(belt.path.length() / r.rod_pitch)));
  belt.start_time = r.start_delay;
  out.walls.emplace_back("belt", belt, belt_material, dem::Kinematics{});

  // Side walls from below the sprockets to side_wall_height above the rods.
  const dem::Vec3 mid = 0.5 * (g.tail_axis + g.head_axis);
  const double bottom = -(r.sprocket_radius + rod_r), top = r.sprocket_radius + rod_r + r.side_wall_height;
  for (int side : {-1, 1})
  {
    dem::PlateGeometry w;
    w.normal = {0, -static_cast<double>(side), 0};
    w.u_axis = g.along;
    w.centre = mid + (0.5 * (top + bottom)) * g.up + dem::Vec3{0, side * 0.5 * r.belt_width, 0};
    w.half_u = 0.5 * r.belt_length + r.sprocket_radius + rod_r;
    w.half_v = 0.5 * (top - bottom);
    out.walls.emplace_back(side < 0 ? "belt_side_left" : "belt_side_right", w, belt_material, dem::Kinematics{});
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
  auto box_plate = [&](const char* name, const dem::Vec3& centre, const dem::Vec3& n, const dem::Vec3& u,
                       double hu, double hv) {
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

std::pair<dem::BodyStore, dem::ParticleStore> rig_tubers(const Paper1RigSpec& r, int material,
                                                         double density, dem::GlobalId first_body,
                                                         dem::GlobalId first_sphere)
{
  const RigLayout g = rig_layout(r);
  dem::TuberModel model = r.tuber;
  model.density = density;
  dem::ClumpShape mean; // the reference tuber, scaled to each tuber's mass below
  if (r.shape == Paper1RigSpec::Shape::clump)
  {
    try
    {
      dem::TuberModel reference = model;
      reference.mean_mass = r.reference_mass;
      mean = dem::mean_tuber(reference);
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError(std::string("Paper1 rig: ") + e.what());
    }
  }
  else
  {
    const double R = std::cbrt(3.0 * model.mean_mass / (4.0 * pi * density));
    mean.offsets = {{0, 0, 0}};
    mean.radii = {R};
    mean.mass = model.mean_mass;
    mean.volume = model.mean_mass / density;
    const double I = 0.4 * model.mean_mass * R * R;
    mean.inertia = {I, I, I};
  }
  const auto masses = dem::tuber_masses(r.tuber_count, model.mean_mass, model.mass_std, r.seed);
  // Room for the largest tuber (masses are truncated at 2 sigma, then shifted to the set's mean).
  const double s_max = std::cbrt(*std::max_element(masses.begin(), masses.end()) / mean.mass);
  double x_min = 0, x_max = 0, r_max = 0;
  for (std::size_t m = 0; m < mean.offsets.size(); ++m)
  {
    x_min = std::min(x_min, mean.offsets[m].x - mean.radii[m]);
    x_max = std::max(x_max, mean.offsets[m].x + mean.radii[m]);
    r_max = std::max(r_max, mean.radii[m]);
  }
  const double length = s_max * (x_max - x_min), diameter = s_max * 2 * r_max;
  // Compact placement: one tuber per square cell of the largest tuber's length (any heading fits),
  // random heading in the belt plane and random roll about the long axis; rows along the belt,
  // layers one above the other (odd layers shifted by half a cell, into the hollows).
  const double d_along = length + r.placement_gap, d_across = length + r.placement_gap;
  const int n_across = static_cast<int>(std::floor(r.belt_width / d_across));
  const int n_along = static_cast<int>(std::floor(r.fill_length / d_along - 0.5));
  if (n_across < 1 || n_along < 1)
    throw InputError("Paper1 rig: the fill region (fill length " + std::to_string(r.fill_length) +
                     " m x belt width " + std::to_string(r.belt_width) + " m) cannot hold one row of tubers " +
                     std::to_string(length) + " m long");
  const int per_layer = n_across * n_along;
  const int layers = (r.tuber_count + per_layer - 1) / per_layer;
  if (layers * (diameter + r.placement_gap) > r.side_wall_height + 0.5 * diameter)
    throw InputError("Paper1 rig: " + std::to_string(r.tuber_count) + " tubers need " + std::to_string(layers) +
                     " layers on the fill region, higher than the side walls; increase Paper1 rig/fill length");
  const double base = r.sprocket_radius + 0.5 * r.rod_diameter + 0.5 * diameter + r.placement_gap;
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
    const int layer = k / per_layer, in_layer = k % per_layer;
    const int row = in_layer / n_across, col = in_layer % n_across;
    const double xi = r.fill_start + (row + 0.5 + 0.5 * (layer % 2)) * d_along;
    const double eta = (col - 0.5 * (n_across - 1)) * d_across;
    const double zeta = base + layer * (diameter + r.placement_gap);
    const dem::Vec3 x = g.tail_axis + xi * g.along + dem::Vec3{0, eta, 0} + zeta * g.up;
    const double roll = angle(rng), heading = angle(rng);
    dem::Quaternion q = incline * dem::Quaternion::about({0, 0, 1}, heading) * dem::Quaternion::about({1, 0, 0}, roll);
    q.normalize();
    const dem::ClumpShape t = dem::scale_to_mass(mean, masses[k]);
    const dem::GlobalId id = first_body + k;
    bodies.push_back(id, t.mass, t.inertia, x, {}, q, {});
    for (std::size_t m = 0; m < t.offsets.size(); ++m)
    {
      members.push_back_sphere(sphere_id++, material, t.radii[m], t.mass, x + q.rotate(t.offsets[m]), {}, {});
      members.clump.back() = id;
      members.body_offset.back() = t.offsets[m];
    }
  }
  members.n_owned = members.size();
  return {bodies, members};
}
} // namespace tuberflow::apps
