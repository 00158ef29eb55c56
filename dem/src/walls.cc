#include "dem/walls.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace tuberflow::dem
{
namespace
{
/// ceil(x) and floor(x) as integers, |x| < 2^62: the same values as std::ceil and std::floor
/// without their libm call (the x86-64 baseline has no rounding instruction), for the rod
/// windows of every sphere near a rod belt in every step.
inline long long integer_ceil(double x)
{
  const long long t = static_cast<long long>(x); // towards zero
  return t + (static_cast<double>(t) < x ? 1 : 0);
}
inline long long integer_floor(double x)
{
  const long long t = static_cast<long long>(x);
  return t - (static_cast<double>(t) > x ? 1 : 0);
}
/// kk mod n in [0, n).
inline int wrapped(long long kk, int n)
{
  const long long k = kk % n;
  return static_cast<int>(k < 0 ? k + n : k);
}
double clamp(double v, double lo, double hi) { return std::max(lo, std::min(v, hi)); }

/// Fills the hit from the closest point q of a solid touched from outside (q != p); the callers
/// handle a centre inside the solid themselves.
bool finish(const Vec3& p, const Vec3& q, double reach, WallHit& h)
{
  const Vec3 d = p - q;
  const double dist = norm(d);
  if (dist >= reach)
    return false;
  h.point = q;
  h.normal = (1.0 / dist) * d;
  h.distance = dist;
  return true;
}
} // namespace

bool PlaneGeometry::closest(const Vec3& p, double reach, WallHit& h) const
{
  const double d = dot(p - point, normal);
  if (d >= reach)
    return false;
  h.distance = d;
  h.normal = normal;
  h.point = p - d * normal;
  h.element = 0;
  return true;
}

bool PlateGeometry::closest(const Vec3& p, double reach, WallHit& h) const
{
  const Vec3 v_axis = cross(normal, u_axis);
  const Vec3 r = p - centre;
  const double w = dot(r, normal);
  if (std::abs(w) >= reach)
    return false;
  const Vec3 q =
      centre + clamp(dot(r, u_axis), -half_u, half_u) * u_axis + clamp(dot(r, v_axis), -half_v, half_v) * v_axis;
  const Vec3 d = p - q;
  const double dist = norm(d);
  if (dist >= reach)
    return false;
  h.point = q;
  h.distance = dist;
  h.normal = dist > 0 ? (1.0 / dist) * d : normal;
  h.element = 0;
  return true;
}

bool CylinderGeometry::closest(const Vec3& p, double reach, WallHit& h) const
{
  const Vec3 r = p - centre;
  const double s = dot(r, axis);
  const Vec3 rho = r - s * axis;
  const double rho_abs = norm(rho);
  h.element = 0;
  if (std::abs(s) <= half_length && rho_abs <= radius)
  {
    // Centre inside the solid: leave through the nearer of mantle and cap.
    const double to_mantle = radius - rho_abs, to_cap = half_length - std::abs(s);
    if (to_mantle <= to_cap && rho_abs > 0)
    {
      h.normal = (1.0 / rho_abs) * rho;
      h.point = centre + s * axis + radius * h.normal;
      h.distance = -to_mantle;
    }
    else
    {
      h.normal = (s >= 0 ? 1.0 : -1.0) * axis;
      h.point = p + to_cap * h.normal;
      h.distance = -to_cap;
    }
    return true;
  }
  const Vec3 rho_c = rho_abs > radius ? (radius / rho_abs) * rho : rho;
  return finish(p, centre + clamp(s, -half_length, half_length) * axis + rho_c, reach, h);
}

int BoxGeometry::closest_all(const Vec3& p, double reach, WallHit* hits) const
{
  int n = 0;
  if (inside)
  {
    for (int d = 0; d < 3; ++d)
    {
      const double to_lo = p[d] - lo[d], to_hi = hi[d] - p[d];
      if (to_lo < reach)
      {
        WallHit& h = hits[n++];
        h.normal = {};
        h.normal[d] = 1;
        h.distance = to_lo;
        h.point = p;
        h.point[d] = lo[d];
        h.element = 2 * d;
      }
      if (to_hi < reach)
      {
        WallHit& h = hits[n++];
        h.normal = {};
        h.normal[d] = -1;
        h.distance = to_hi;
        h.point = p;
        h.point[d] = hi[d];
        h.element = 2 * d + 1;
      }
    }
    return n;
  }
  Vec3 q;
  bool in = true;
  for (int d = 0; d < 3; ++d)
  {
    q[d] = clamp(p[d], lo[d], hi[d]);
    in = in && q[d] == p[d];
  }
  WallHit& h = hits[0];
  h.element = 0;
  if (in)
  {
    // Centre inside the block: push out through the nearest face.
    double best = 1e300;
    for (int d = 0; d < 3; ++d)
      for (int side = 0; side < 2; ++side)
      {
        const double dist = side == 0 ? p[d] - lo[d] : hi[d] - p[d];
        if (dist < best)
        {
          best = dist;
          h.normal = {};
          h.normal[d] = side == 0 ? -1 : 1;
          h.point = p;
          h.point[d] = side == 0 ? lo[d] : hi[d];
          h.distance = -dist;
        }
      }
    return 1;
  }
  return finish(p, q, reach, h) ? 1 : 0;
}

void MeshGeometry::bounds(Vec3& lo, Vec3& hi) const
{
  lo = vertices.empty() ? Vec3{} : vertices.front(), hi = lo;
  for (const Vec3& v : vertices)
  {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
  }
}

bool MeshGeometry::touches(const Vec3& x, double r, const Vec3& lo, const Vec3& hi) const
{
  if (x.x < lo.x - r || x.y < lo.y - r || x.z < lo.z - r || x.x > hi.x + r || x.y > hi.y + r ||
      x.z > hi.z + r)
    return false;
  for (std::int32_t t = 0; t < static_cast<std::int32_t>(triangles.size()); ++t)
    if (std::abs(closest_on_triangle(x, t).distance) < r)
      return true;
  return false;
}

WallHit MeshGeometry::closest_on_triangle(const Vec3& p, std::int32_t t) const
{
  const Vec3& a = vertices[triangles[t][0]];
  const Vec3& b = vertices[triangles[t][1]];
  const Vec3& c = vertices[triangles[t][2]];
  WallHit h;
  h.element = t;
  h.face = false;
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    h.point = a, h.bary = {1, 0, 0};
  else
  {
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
    if (d3 >= 0 && d4 <= d3)
      h.point = b, h.bary = {0, 1, 0};
    else if (vc <= 0 && d1 >= 0 && d3 <= 0)
    {
      const double v = d1 / (d1 - d3);
      h.point = a + v * ab, h.bary = {1 - v, v, 0};
    }
    else if (d6 >= 0 && d5 <= d6)
      h.point = c, h.bary = {0, 0, 1};
    else if (vb <= 0 && d2 >= 0 && d6 <= 0)
    {
      const double w = d2 / (d2 - d6);
      h.point = a + w * ac, h.bary = {1 - w, 0, w};
    }
    else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    {
      const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      h.point = b + w * (c - b), h.bary = {0, 1 - w, w};
    }
    else
    {
      const double denom = 1.0 / (va + vb + vc);
      const double v = vb * denom, w = vc * denom;
      h.point = a + v * ab + w * ac, h.bary = {1 - v - w, v, w};
      h.face = true;
    }
  }
  const Vec3 d = p - h.point;
  h.distance = norm(d);
  const Vec3 tri_n = normalized(cross(ab, ac));
  if (h.distance > 0)
    h.normal = (1.0 / h.distance) * d;
  else
    h.normal = tri_n;
  return h;
}

// ------------------------------------------------------------------------------------------------
MeshGeometry read_stl(const std::string& filename, double scale)
{
  std::ifstream in(filename, std::ios::binary);
  if (!in)
    throw std::invalid_argument("cannot open mesh file '" + filename + "'");
  std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<Vec3> corners;
  std::uint32_t n_binary = 0;
  if (content.size() >= 84)
    std::memcpy(&n_binary, content.data() + 80, 4);
  const bool binary = content.size() >= 84 && content.size() == 84 + 50 * std::size_t(n_binary);
  if (binary)
  {
    for (std::uint32_t t = 0; t < n_binary; ++t)
      for (int k = 0; k < 3; ++k)
      {
        float xyz[3];
        std::memcpy(xyz, content.data() + 84 + 50 * std::size_t(t) + 12 + 12 * k, 12);
        corners.push_back({xyz[0], xyz[1], xyz[2]});
      }
  }
  else
  {
    if (content.compare(0, 5, "solid") != 0)
      throw std::invalid_argument("mesh file '" + filename +
                                  "' is neither binary STL (size 84 + 50 n) nor ASCII STL");
    std::istringstream s(content);
    std::string word;
    while (s >> word)
      if (word == "vertex")
      {
        Vec3 v;
        if (!(s >> v.x >> v.y >> v.z))
          throw std::invalid_argument("mesh file '" + filename + "': malformed vertex line");
        corners.push_back(v);
      }
    if (corners.size() % 3 != 0)
      throw std::invalid_argument("mesh file '" + filename + "': facet with other than 3 vertices");
  }
  if (corners.empty())
    throw std::invalid_argument("mesh file '" + filename + "' holds no triangles");

  MeshGeometry m;
  std::map<std::array<double, 3>, std::int32_t> index;
  for (std::size_t t = 0; t < corners.size() / 3; ++t)
  {
    std::array<std::int32_t, 3> tri{};
    for (int k = 0; k < 3; ++k)
    {
      const Vec3 v = scale * corners[3 * t + k];
      const auto [it, inserted] =
          index.emplace(std::array<double, 3>{v.x, v.y, v.z}, static_cast<std::int32_t>(m.body_vertices.size()));
      if (inserted)
        m.body_vertices.push_back(v);
      tri[k] = it->second;
    }
    if (tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2])
      m.triangles.push_back(tri);
  }
  m.vertices = m.body_vertices;
  m.vertex_velocities.assign(m.vertices.size(), {});
  m.vertex_forces.assign(m.vertices.size(), {});
  return m;
}

void RodBeltGeometry::rod_state(const ChainPath::Frame& f, int k, Vec3& centre, Vec3& velocity,
                                Vec3& omega) const
{
  const double s = path.phase + offset + k * (f.total / n_rods); // f.total / n_rods = pitch()
  Vec3 tangent;
  path.at(f, s, centre, tangent);
  velocity = moving ? path.speed * tangent : Vec3{};
  omega = moving ? path.angular_velocity(f, s) : Vec3{};
  if (!rod_offset.empty()) // carried on a deformable strap (DemSolver::carry_rods)
  {
    centre += rod_offset[k];
    velocity += rod_offset_velocity[k];
  }
}

int RodBeltGeometry::closest_all(const Vec3& p, double reach, WallHit* hits, int max_hits) const
{
  // A rod can touch the sphere only if its centre is within D = reach + rod_radius of p.
  const double D = reach + rod_radius;
  const ChainPath::Frame f = current_frame(); // once per query, not once per rod
  const double h = f.total / n_rods;          // pitch()
  const double base = path.phase + offset;
  int n = 0;
  const auto test = [&](int k) { // rod k in [0, n_rods)
    Vec3 c, v, w;
    rod_state(f, k, c, v, w);
    CylinderGeometry rod{c, path.plane_normal, rod_radius, half_width};
    WallHit& hit = hits[n];
    if (rod.closest(p, reach, hit))
    {
      hit.element = k;
      hit.velocity = v + cross(w, hit.point - c);
      hit.omega = w;
      ++n;
    }
  };
  // Compliant belt: the upper strand's rods (arc length 0 <= s < L) may be displaced along the
  // strand's normal m by up to max_offset, never along it, so a rod within D of p has its
  // station within D of p's, sigma_p = (p - c1).u. They are found from that window; the rest of
  // the chain (arcs, lower strand) as for a rigid belt below, skipping the upper strand.
  const bool compliant = !rod_offset.empty();
  bool rigid_part_near = true;
  if (compliant)
  {
    const double sigma = dot(p - path.c1, f.u), height = dot(p - path.c1, f.m);
    if (std::abs(height - path.radius) <= D + max_offset && sigma > -D && sigma < f.L + D)
    {
      const long long k_lo = integer_ceil((std::max(sigma - D, 0.0) - base) / h);
      const long long k_hi = integer_floor((std::min(sigma + D, f.L) - base) / h);
      int k = wrapped(k_lo, n_rods);
      for (long long kk = k_lo; kk <= k_hi && n < max_hits; ++kk, k = k + 1 == n_rods ? 0 : k + 1)
      {
        if (base + static_cast<double>(kk) * h >= f.L) // s = L is the arc's (below)
          continue;
        // The rod's centre is at height R + offset_k along m: farther than D in height alone
        // (the common case on a sagging strap, whose max_offset widened the gate above) is no hit.
        if (std::abs(height - path.radius - dot(rod_offset[k], f.m)) > D)
          continue;
        test(k);
      }
    }
    // No arc or lower-strand rod within D: the point is farther than D from both sprockets'
    // arcs along the strand and above the lower strand by more than D.
    rigid_part_near = !(sigma >= D && sigma <= f.L - D && height >= D - path.radius);
  }
  if (!rigid_part_near)
    return n;
  // Rigid chain. Points outside the (convex) stadium: the nearest-point projection onto it is
  // non-expansive, so a rod within D of p lies within D of p's projection, i.e. within pi/2 D of
  // its arc length. Inside the stadium (a particle pushed through the belt) every rod is checked.
  double s = 0, dist = 0;
  path.project(f, p, s, dist);
  if (dist > D || dist < -D)
    return n;
  const double half_window = dist >= 0 ? 0.5 * 3.14159265358979323846 * D : f.total;
  long long k_lo = integer_ceil((s - half_window - base) / h);
  long long k_hi = integer_floor((s + half_window - base) / h);
  if (k_hi - k_lo + 1 > n_rods)
    k_lo = 0, k_hi = n_rods - 1;
  int k = wrapped(k_lo, n_rods);
  for (long long kk = k_lo; kk <= k_hi && n < max_hits; ++kk, k = k + 1 == n_rods ? 0 : k + 1)
  {
    if (compliant)
    {
      const double sk = std::fmod(base + static_cast<double>(kk) * h, f.total);
      const double sp = sk < 0 ? sk + f.total : sk;
      if (sp < f.L) // the upper strand: found above
        continue;
    }
    test(k);
  }
  return n;
}

// ------------------------------------------------------------------------------------------------
Wall::Wall(std::string name, WallGeometry geometry, int material, Kinematics motion)
    : name_(std::move(name)), geometry_(std::move(geometry)), material_(material),
      motion_(std::move(motion))
{
  if (is_mesh())
  {
    auto& m = mesh();
    if (m.vertices.size() != m.body_vertices.size())
      m.vertices = m.body_vertices;
    m.vertex_velocities.assign(m.vertices.size(), {});
    m.vertex_forces.assign(m.vertices.size(), {});
  }
  move_to(0.0);
  mark_reference();
}

void Wall::move_to(double t)
{
  pose_ = motion_.at(t);
  if (auto* belt = std::get_if<RodBeltGeometry>(&geometry_))
  {
    belt->offset = belt->path.speed * std::max(t - belt->start_time, 0.0);
    belt->moving = t >= belt->start_time;
    belt->frame = belt->path.frame(), belt->framed = true;
  }
  update_bounds();
  if (is_mesh() && !mesh().externally_driven && !(static_mesh() && static_mesh_placed_))
  {
    // x_k = R X_k + c and the rigid velocity v_c + omega x (x_k - c) of the vertices. The
    // conveyor's surface velocity is not part of it: the contact adds it (wall_forces()).
    auto& m = mesh();
    for (std::size_t k = 0; k < m.vertices.size(); ++k)
    {
      m.vertices[k] = pose_.to_world(m.body_vertices[k]);
      m.vertex_velocities[k] = pose_.velocity(m.vertices[k]);
    }
    static_mesh_placed_ = static_mesh();
  }
}

void Wall::set_sphere_candidates(const std::vector<Vec3>& x, const std::vector<double>& radius,
                                 std::size_t n_owned, double margin)
{
  cand_sphere_valid_ = bounded_; // meshes and half-spaces have no finite box
  cand_sphere_.clear();
  if (!cand_sphere_valid_)
    return;
  for (std::size_t i = 0; i < n_owned; ++i)
    if (may_touch(x[i], radius[i] + margin))
      cand_sphere_.push_back(static_cast<std::uint32_t>(i));
  cand_lo_ = bound_lo_, cand_hi_ = bound_hi_, cand_n_owned_ = n_owned;
}

void Wall::update_bounds()
{
  constexpr double unbounded = 1e300;
  bound_lo_ = {-unbounded, -unbounded, -unbounded}, bound_hi_ = {unbounded, unbounded, unbounded};
  bounded_ = false; // set below by the geometries with a finite box
  // Body-frame box of a primitive: centre and half-extents per axis.
  Vec3 centre, half;
  auto abs_extent = [](const Vec3& axis, double h) { return Vec3{std::abs(axis.x) * h, std::abs(axis.y) * h, std::abs(axis.z) * h}; };
  if (const auto* plate = std::get_if<PlateGeometry>(&geometry_))
  {
    const Vec3 v = cross(plate->normal, plate->u_axis);
    centre = plate->centre, half = abs_extent(plate->u_axis, plate->half_u) + abs_extent(v, plate->half_v);
  }
  else if (const auto* cyl = std::get_if<CylinderGeometry>(&geometry_))
  {
    const Vec3 a = cyl->axis;
    const double r = cyl->radius;
    centre = cyl->centre;
    half = abs_extent(a, cyl->half_length) + Vec3{r * std::sqrt(std::max(0.0, 1 - a.x * a.x)),
                                                   r * std::sqrt(std::max(0.0, 1 - a.y * a.y)),
                                                   r * std::sqrt(std::max(0.0, 1 - a.z * a.z))};
  }
  else if (const auto* box = std::get_if<BoxGeometry>(&geometry_))
  {
    if (!box->inside) // a container's interior touches its walls everywhere: no bound
    {
      centre = 0.5 * (box->lo + box->hi), half = 0.5 * (box->hi - box->lo);
    }
    else
      return;
  }
  else if (const auto* belt = std::get_if<RodBeltGeometry>(&geometry_))
  {
    // World coordinates: the stadium of rod centres (both sprocket circles) widened by the rod
    // radius, and half_width along the plane normal.
    const double r = belt->path.radius + belt->rod_radius + belt->offset_bound;
    const Vec3 n = belt->path.plane_normal;
    const Vec3 e{r * std::sqrt(std::max(0.0, 1 - n.x * n.x)), r * std::sqrt(std::max(0.0, 1 - n.y * n.y)),
                 r * std::sqrt(std::max(0.0, 1 - n.z * n.z))};
    const Vec3 w = abs_extent(n, belt->half_width + belt->offset_bound);
    for (int k = 0; k < 3; ++k)
    {
      bound_lo_[k] = std::min(belt->path.c1[k], belt->path.c2[k]) - e[k] - w[k];
      bound_hi_[k] = std::max(belt->path.c1[k], belt->path.c2[k]) + e[k] + w[k];
    }
    bounded_ = true;
    return;
  }
  else
    return; // half-space planes, meshes
  // World box of the rotated body box: |R| half-extents about the moved centre.
  const Vec3 c = pose_.to_world(centre);
  for (int i = 0; i < 3; ++i)
  {
    const double h = std::abs(pose_.R.m[i][0]) * half.x + std::abs(pose_.R.m[i][1]) * half.y +
                     std::abs(pose_.R.m[i][2]) * half.z;
    bound_lo_[i] = c[i] - h, bound_hi_[i] = c[i] + h;
  }
  bounded_ = true;
}

void Wall::set_vertices(const std::vector<Vec3>& x, const std::vector<Vec3>& v)
{
  auto& m = mesh();
  if (x.size() != m.vertices.size() || v.size() != m.vertices.size())
    throw std::invalid_argument("wall '" + name_ + "': set_vertices got " + std::to_string(x.size()) +
                                " positions for a mesh of " + std::to_string(m.vertices.size()) +
                                " vertices");
  m.externally_driven = true;
  m.vertices = x;
  m.vertex_velocities = v;
}

std::vector<Vec3> Wall::reduce_vertex_forces(MPI_Comm comm) const
{
  const auto& local = mesh().vertex_forces;
  std::vector<Vec3> global(local.size());
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(3 * local.size()), MPI_DOUBLE,
                MPI_SUM, comm);
  return global;
}

double Wall::max_displacement_since_reference() const
{
  if (!is_mesh() || static_mesh())
    return 0.0; // a static mesh never leaves its reference
  if (has_step_bound_)
    return step_bound_sum_;
  const auto& m = mesh();
  double d2 = 0;
  for (std::size_t k = 0; k < m.vertices.size(); ++k)
    d2 = std::max(d2, norm2(m.vertices[k] - ref_vertices_[k]));
  return std::sqrt(d2);
}

void Wall::mark_reference()
{
  ref_pose_ = pose_;
  step_bound_sum_ = 0;
  if (is_mesh() && !has_step_bound_)
    ref_vertices_ = mesh().vertices;
}
} // namespace tuberflow::dem
