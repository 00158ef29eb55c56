#include "machines/paper2_separator/separator_geometry.h"
#include "util/angles.h"

#include "util/input_error.h"

#include <algorithm>
#include <cmath>

namespace tuberflow::apps
{
namespace
{
using util::pi;
constexpr double standard_gravity = 9.81; ///< [m/s^2]
using util::rad;
/// Free space kept around the machine inside the simulation box [m].
constexpr double domain_margin = 0.1;
} // namespace

dem::Vec3 SeparatorLayout::to_world(const dem::Vec3& x) const
{
  const dem::Vec3 d = x - head_axis;
  return {dem::dot(d, world_forward), d.y, dem::dot(d, world_up)};
}

SeparatorLayout separator_layout(const Paper2SeparatorSpec& r)
{
  SeparatorLayout g;
  const double th = rad(r.tilt_angle_deg);
  g.gravity = {-standard_gravity * std::sin(th), 0, -standard_gravity * std::cos(th)};
  g.world_up = {std::sin(th), 0, std::cos(th)};
  g.world_forward = {std::cos(th), 0, -std::sin(th)};
  g.tail_axis = {0, 0, -r.sprocket_radius};
  g.head_axis = {r.chain_length, 0, -r.sprocket_radius};
  const double bar_r = 0.5 * r.bar_diameter;
  g.bar_top = bar_r;
  // Lower strand of the overburden: root at z_o - R, tooth tips a further blade reach down.
  const double teeth = r.blade_height + r.tooth_height;
  g.blade_reach = r.overburden_radius + teeth;
  const double z_o = g.bar_top + r.blade_clearance + g.blade_reach;
  g.overburden_axis_in = {r.overburden_inlet, 0, z_o};
  g.overburden_axis_out = {r.overburden_inlet + r.overburden_length, 0, z_o};
  g.blade_width = r.chain_width - 2 * r.blade_side_gap;
  g.overburden_loop = 2 * pi * r.overburden_radius + 2 * r.overburden_length;
  g.n_blades = std::max(1, static_cast<int>(std::lround(g.overburden_loop / r.blade_spacing)));
  g.blade_period = g.overburden_loop / r.blade_speed;
  g.removal_z = -bar_r - r.removal_depth;
  g.tail_x = -r.sprocket_radius - bar_r;
  const double half_w = 0.5 * r.collector_width;
  g.collector = {{-r.collector_back, -half_w, -r.collector_depth},
                 {r.collector_front, half_w, -r.collector_depth + r.collector_height}};
  // Domain: the chain with its sprockets, the blades' sweep at the inlet, the collector's corners.
  dem::Vec3 lo{-r.sprocket_radius - bar_r, -0.5 * r.chain_width, -2 * r.sprocket_radius - bar_r};
  dem::Vec3 hi{r.chain_length + r.sprocket_radius + bar_r, 0.5 * r.chain_width, z_o};
  lo.x = std::min(lo.x, r.overburden_inlet - g.blade_reach);
  lo.z = std::min(lo.z, g.removal_z);
  for (int c = 0; c < 8; ++c)
  {
    const dem::Vec3 w{(c & 1) ? g.collector.hi.x : g.collector.lo.x,
                      (c & 2) ? g.collector.hi.y : g.collector.lo.y,
                      (c & 4) ? g.collector.hi.z : g.collector.lo.z};
    const dem::Vec3 x =
        g.head_axis + w.x * g.world_forward + dem::Vec3{0, w.y, 0} + w.z * g.world_up;
    for (int k = 0; k < 3; ++k)
      lo[k] = std::min(lo[k], x[k]), hi[k] = std::max(hi[k], x[k]);
  }
  for (int k = 0; k < 3; ++k)
    lo[k] -= domain_margin, hi[k] += domain_margin;
  g.domain = {lo, hi};
  g.agglomerate_shift = {r.agglomerate_start, 0, g.bar_top + r.placement_gap};
  return g;
}

BladeProfile blade_profile(const Paper2SeparatorSpec& r, double width)
{
  BladeProfile b;
  auto vertex = [&](double y, double rr)
  {
    b.y.push_back(y), b.r.push_back(rr);
    return static_cast<int>(b.y.size()) - 1;
  };
  auto quad = [&](int a, int c, int d, int e) {
    b.triangles.push_back({a, c, d}), b.triangles.push_back({a, d, e});
  };
  const double h = r.blade_height, ht = r.tooth_height, p = r.tooth_pitch;
  { // the body (vertices 0-3, in this order)
    const int a = vertex(-0.5 * width, 0), c = vertex(0.5 * width, 0);
    const int d = vertex(0.5 * width, h), e = vertex(-0.5 * width, h);
    quad(a, c, d, e);
  }
  b.teeth = static_cast<int>(std::floor(width / p));
  const double y0 = -0.5 * b.teeth * p; // the row of teeth is centred on the blade
  const double w = r.tooth_width_fraction * p;
  const double slant =
      r.rack_type == RackType::oblique ? ht * std::tan(rad(r.oblique_tooth_angle_deg)) : 0.0;
  for (int k = 0; k < b.teeth; ++k)
  {
    const double c = y0 + (k + 0.5) * p;
    if (r.rack_type == RackType::triangular) // saw tooth over the whole pitch, apex in the middle
    {
      const int left = vertex(c - 0.5 * p, h), right = vertex(c + 0.5 * p, h),
                apex = vertex(c, h + ht);
      b.triangles.push_back({left, right, apex});
    }
    else // rectangle, its top shifted by the slant (oblique) or not (rectangular)
    {
      const int base_left = vertex(c - 0.5 * (w + slant), h),
                base_right = vertex(c + 0.5 * (w - slant), h);
      const int top_right = vertex(c + 0.5 * (w + slant), h + ht),
                top_left = vertex(c - 0.5 * (w - slant), h + ht);
      quad(base_left, base_right, top_right, top_left);
    }
  }
  return b;
}

dem::Kinematics blade_motion(const Paper2SeparatorSpec& r, const SeparatorLayout& g, int k)
{
  using Seg = dem::MotionSegment;
  const double v = r.blade_speed, R = r.overburden_radius;
  const double t_turn = pi * R / v, t_run = r.overburden_length / v;
  // Rotations about -y: the top of the inlet sprocket goes down in front of it (-x side) and the
  // root then moves in +x at omega R = v_b; the body point on the inlet axis is carried to the
  // outlet axis by the first two segments, so both turns name it as their axis point.
  const dem::Vec3 axis{0, -1, 0};
  dem::Kinematics m;
  m.type = dem::Kinematics::Type::sequence;
  m.cyclic = true;
  m.start_time = -static_cast<double>(k) * g.blade_period / g.n_blades - r.blade_phase / v;
  Seg turn;
  turn.type = Seg::Type::rotate;
  turn.duration = t_turn;
  turn.axis_point = g.overburden_axis_in;
  turn.axis = axis;
  turn.angular_speed = v / R; // Sec. 2.2.4: rotation speed = translational speed / radius
  Seg run;
  run.type = Seg::Type::translate;
  run.duration = t_run;
  run.velocity = {v, 0, 0};
  Seg back = run;
  back.velocity = {-v, 0, 0};
  m.segments = {turn, run, turn, back};
  return m;
}

dem::MeshGeometry blade_mesh(const Paper2SeparatorSpec& r, const SeparatorLayout& g)
{
  // Blades, parked on the top of the inlet sprocket pointing away from it (+z), in the plane
  // x = inlet axis; body coordinates = these world coordinates.
  const double root = g.overburden_axis_in.z + r.overburden_radius;
  if (r.blade_surface_file.empty())
  {
    const BladeProfile prof = blade_profile(r, g.blade_width);
    dem::MeshGeometry blade;
    for (std::size_t v = 0; v < prof.y.size(); ++v)
      blade.body_vertices.push_back({g.overburden_axis_in.x, prof.y[v], root + prof.r[v]});
    for (const auto& t : prof.triangles)
      blade.triangles.push_back({t[0], t[1], t[2]});
    return blade;
  }
  dem::MeshGeometry blade;
  try
  {
    blade = dem::read_stl(r.blade_surface_file);
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError("Paper2 separator/blade surface file = '" + r.blade_surface_file + "': " +
                     e.what());
  }
  // Radially (+z from the inlet axis) within the blade's reach, and between the side walls (a
  // relative tolerance for the STL's single-precision coordinates); its thickness along x is free.
  constexpr double stl_tolerance = 1e-6;
  for (const dem::Vec3& x : blade.body_vertices)
  {
    const double radius = x.z - g.overburden_axis_in.z;
    if (radius < r.overburden_radius * (1 - stl_tolerance) ||
        radius > g.blade_reach * (1 + stl_tolerance) ||
        std::abs(x.y) > 0.5 * r.chain_width * (1 + stl_tolerance))
      throw InputError("Paper2 separator/blade surface file = '" + r.blade_surface_file +
                       "': vertex (" + std::to_string(x.x) + ", " + std::to_string(x.y) + ", " +
                       std::to_string(x.z) + ") m is " + std::to_string(radius) +
                       " m radially from the inlet axis and " + std::to_string(std::abs(x.y)) +
                       " m from the centre line (allowed: " +
                       std::to_string(r.overburden_radius) + " to " +
                       std::to_string(g.blade_reach) + " m, at most " +
                       std::to_string(0.5 * r.chain_width) + " m)");
  }
  return blade;
}

BladesAt::BladesAt(const Paper2SeparatorSpec& r, const SeparatorLayout& g, double t)
{
  const dem::MeshGeometry body = blade_mesh(r, g);
  for (int k = 0; k < g.n_blades; ++k)
  {
    const dem::Pose pose = blade_motion(r, g, k).at(t);
    dem::MeshGeometry m = body;
    m.vertices.clear();
    for (const dem::Vec3& v : body.body_vertices)
      m.vertices.push_back(pose.to_world(v));
    dem::Vec3 lo, hi;
    m.bounds(lo, hi);
    blades_.push_back(std::move(m));
    lo_.push_back(lo), hi_.push_back(hi);
  }
}

bool BladesAt::touches(const dem::Vec3& x, double radius) const
{
  for (std::size_t k = 0; k < blades_.size(); ++k)
    if (blades_[k].touches(x, radius, lo_[k], hi_[k]))
      return true;
  return false;
}

SeparatorWalls separator_walls(const Paper2SeparatorSpec& r, int chain_material, int blade_material,
                               int frame_material)
{
  const SeparatorLayout g = separator_layout(r);
  SeparatorWalls out;
  const double bar_r = 0.5 * r.bar_diameter;
  dem::RodBeltGeometry chain;
  chain.path.c1 = g.tail_axis;
  chain.path.c2 = g.head_axis;
  chain.path.plane_normal = {0, -1, 0}; // upper strand on +z: (0,-1,0) x (1,0,0) = (0,0,1)
  chain.path.radius = r.sprocket_radius;
  chain.path.speed = r.chain_speed;
  chain.rod_radius = bar_r;
  chain.half_width = 0.5 * r.chain_width;
  chain.n_rods = std::max(3, static_cast<int>(std::lround(chain.path.length() / r.bar_pitch)));
  out.walls.emplace_back("lift_chain", chain, chain_material, dem::Kinematics{});

  const double bottom = -2 * r.sprocket_radius - bar_r, top = r.side_wall_height;
  for (int side : {-1, 1})
  {
    dem::PlateGeometry w;
    w.normal = {0, -static_cast<double>(side), 0};
    w.u_axis = {1, 0, 0};
    w.centre = {0.5 * r.chain_length, side * 0.5 * r.chain_width, 0.5 * (top + bottom)};
    w.half_u = 0.5 * r.chain_length + r.sprocket_radius + bar_r;
    w.half_v = 0.5 * (top - bottom);
    out.walls.emplace_back(side < 0 ? "side_wall_left" : "side_wall_right", w, frame_material,
                           dem::Kinematics{});
  }

  const dem::MeshGeometry blade = blade_mesh(r, g);
  if (static_cast<int>(out.walls.size()) != SeparatorWalls::blade_wall0)
    throw std::logic_error(
        "separator_walls: the first blade must be wall SeparatorWalls::blade_wall0");
  for (int k = 0; k < g.n_blades; ++k)
    out.walls.emplace_back("blade_" + std::to_string(k), blade, blade_material,
                           blade_motion(r, g, k));

  // Collection device: level in the world frame under the head axis, open at the top.
  const dem::Box& c = g.collector;
  auto world_point = [&](double f, double y, double u) {
    return g.head_axis + f * g.world_forward + dem::Vec3{0, y, 0} + u * g.world_up;
  };
  const dem::Vec3 mid{0.5 * (c.lo.x + c.hi.x), 0, 0.5 * (c.lo.z + c.hi.z)};
  const dem::Vec3 e = c.hi - c.lo;
  auto plate = [&](const char* name, const dem::Vec3& centre, const dem::Vec3& n,
                   const dem::Vec3& u, double hu, double hv)
  {
    dem::PlateGeometry p;
    p.centre = centre, p.normal = n, p.u_axis = u, p.half_u = hu, p.half_v = hv;
    out.walls.emplace_back(name, p, frame_material, dem::Kinematics{});
  };
  const dem::Vec3 y_axis{0, 1, 0};
  plate("collector_floor", world_point(mid.x, 0, c.lo.z), g.world_up, g.world_forward, 0.5 * e.x,
        0.5 * e.y);
  plate("collector_back", world_point(c.lo.x, 0, mid.z), g.world_forward, y_axis, 0.5 * e.y,
        0.5 * e.z);
  plate("collector_front", world_point(c.hi.x, 0, mid.z), -1.0 * g.world_forward, y_axis, 0.5 * e.y,
        0.5 * e.z);
  plate("collector_left", world_point(mid.x, c.lo.y, mid.z), y_axis, g.world_forward, 0.5 * e.x,
        0.5 * e.z);
  plate("collector_right", world_point(mid.x, c.hi.y, mid.z), -1.0 * y_axis, g.world_forward,
        0.5 * e.x, 0.5 * e.z);
  return out;
}
} // namespace tuberflow::apps
