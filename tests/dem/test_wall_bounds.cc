// Wall::may_touch, the world bounding box screening of the force loop (label unit): for a rotated
// and translated plate, cylinder and solid box and for a rod belt, the box may_touch tests is
// (1) conservative: it contains every point of the surface, sampled independently from the
//     geometry's definition (corners; rim circles; the rods' union over all belt positions), and
// (2) tight: for a translated wall no face of it lies farther out than the sampling error of the
//     surface samples; for a rotated one it is at most the world box of the rotated body-frame
//     box (the bound Wall::update_bounds computes: |R| times the body half-extents);
// (3) the closest-point query (the narrow phase) never finds a contact where may_touch says no.
#include "dem/walls.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

using namespace tuberflow::dem;

namespace
{
constexpr double pi = 3.14159265358979323846;
constexpr int n_circle = 4000; ///< samples per circle: error r (1 - cos(pi / n)) < 3e-7 r

/// A motion that has turned the body by 0.7 rad about an oblique axis through `pivot` at t = 1 s.
Kinematics turned(const Vec3& pivot)
{
  Kinematics k;
  k.type = Kinematics::Type::sequence;
  MotionSegment rot;
  rot.type = MotionSegment::Type::rotate;
  rot.duration = 10;
  rot.axis_point = pivot;
  rot.axis = (1.0 / std::sqrt(14.0)) * Vec3{1, 2, 3};
  rot.angular_speed = 0.7;
  MotionSegment move;
  move.type = MotionSegment::Type::translate;
  move.duration = 10;
  move.velocity = {0.1, -0.2, 0.05};
  k.segments = {move, rot};
  return k;
}

struct Aabb
{
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  void add(const Vec3& x)
  {
    for (int k = 0; k < 3; ++k)
      lo[k] = std::min(lo[k], x[k]), hi[k] = std::max(hi[k], x[k]);
  }
};

/// Unit vectors e1, e2 orthogonal to the unit vector a (and to each other).
void basis(const Vec3& a, Vec3& e1, Vec3& e2)
{
  const Vec3 t = std::abs(a.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  e1 = (1.0 / norm(cross(a, t))) * cross(a, t);
  e2 = cross(a, e1);
}

/// The bounding box may_touch uses, read back through may_touch alone: for each axis and side, a
/// probe point P far outside on that side (other coordinates at the box centre) touches iff
/// r > |P_k - face|; bisection on r finds the face.
Aabb probed(const Wall& w, const Aabb& around)
{
  Aabb out;
  const Vec3 c = 0.5 * (around.lo + around.hi);
  constexpr double far = 10.0; // [m] beyond any face
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side)
    {
      Vec3 P = c;
      P[k] = side ? around.hi[k] + far : around.lo[k] - far;
      double lo = 0, hi = 2 * far + 100;
      EXPECT_TRUE(w.may_touch(P, hi));
      EXPECT_FALSE(w.may_touch(P, 0.0)) << "the probe is outside";
      for (int it = 0; it < 200 && hi - lo > 1e-13; ++it)
      {
        const double r = 0.5 * (lo + hi);
        (w.may_touch(P, r) ? hi : lo) = r;
      }
      (side ? out.hi : out.lo)[k] = side ? P[k] - hi : P[k] + hi;
    }
  return out;
}

/// `surface`: the world box of the surface samples; `outer`: the largest box allowed.
void expect_bounds(const Wall& w, const Aabb& surface, const Aabb& outer, double sampling_error,
                   const char* what)
{
  const Aabb b = probed(w, surface);
  constexpr double round = 1e-12; // [m]
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_LE(b.lo[k], surface.lo[k] + round) << what << ": lower face " << k << " cuts the surface";
    EXPECT_GE(b.hi[k], surface.hi[k] - round) << what << ": upper face " << k << " cuts the surface";
    EXPECT_GE(b.lo[k], outer.lo[k] - sampling_error - round) << what << ": lower face " << k << " loose";
    EXPECT_LE(b.hi[k], outer.hi[k] + sampling_error + round) << what << ": upper face " << k << " loose";
  }
}

/// World boxes of body-frame surface samples under `pose`: of the samples themselves (`surface`)
/// and of the corners of their body-frame box (`outer`, the rotated body box).
struct Boxes
{
  Aabb surface, outer;
};
Boxes world_boxes(const Pose& pose, const std::vector<Vec3>& body)
{
  Boxes out;
  Aabb bb;
  for (const Vec3& x : body)
    bb.add(x), out.surface.add(pose.to_world(x));
  for (int i = 0; i < 8; ++i)
    out.outer.add(pose.to_world({i & 1 ? bb.hi.x : bb.lo.x, i & 2 ? bb.hi.y : bb.lo.y,
                                 i & 4 ? bb.hi.z : bb.lo.z}));
  return out;
}

/// Random spheres around the wall: whenever the narrow phase `touches(x, r)` finds a contact,
/// may_touch(x, r) must be true; returns the number of contacts found.
int expect_no_missed_contact(const Wall& w, const Aabb& surface,
                             const std::function<bool(const Vec3&, double)>& touches)
{
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  int hits = 0;
  for (int n = 0; n < 20000; ++n)
  {
    const double r = 0.001 + 0.03 * u(rng);
    Vec3 x;
    for (int k = 0; k < 3; ++k)
      x[k] = surface.lo[k] - 0.05 + (surface.hi[k] - surface.lo[k] + 0.1) * u(rng);
    if (touches(x, r))
    {
      ++hits;
      EXPECT_TRUE(w.may_touch(x, r)) << w.name() << ": contact at " << x.x << ", " << x.y << ", " << x.z;
    }
  }
  return hits;
}
} // namespace

TEST(WallBounds, TranslatedAndRotatedPlateCylinderAndBox)
{
  // t = 5 s: translated only (the bound must be tight to the surface); t = 12 s: 10 s of
  // translation, then 2 s of rotation (1.4 rad about an oblique axis).
  const Vec3 pivot{0.05, -0.02, 0.1};
  PlateGeometry plate;
  plate.centre = {0.1, 0.2, -0.1}, plate.normal = (1.0 / std::sqrt(2.0)) * Vec3{0, 1, 1};
  plate.u_axis = {1, 0, 0}, plate.half_u = 0.3, plate.half_v = 0.05;
  std::vector<Vec3> plate_pts;
  const Vec3 pv = cross(plate.normal, plate.u_axis);
  for (int i : {-1, 1})
    for (int j : {-1, 1})
      plate_pts.push_back(plate.centre + (i * plate.half_u) * plate.u_axis + (j * plate.half_v) * pv);

  CylinderGeometry cyl;
  cyl.centre = {-0.2, 0.1, 0.3}, cyl.axis = (1.0 / std::sqrt(3.0)) * Vec3{1, -1, 1};
  cyl.radius = 0.02, cyl.half_length = 0.4;
  std::vector<Vec3> cyl_pts;
  Vec3 e1, e2;
  basis(cyl.axis, e1, e2);
  for (int end : {-1, 1})
    for (int n = 0; n < n_circle; ++n)
    {
      const double a = 2 * pi * n / n_circle;
      cyl_pts.push_back(cyl.centre + (end * cyl.half_length) * cyl.axis +
                        cyl.radius * (std::cos(a) * e1 + std::sin(a) * e2));
    }
  const double cyl_err = 2 * cyl.radius * (1 - std::cos(pi / n_circle)); // |R| <= sqrt(3)

  BoxGeometry box;
  box.lo = {-0.1, 0.0, 0.2}, box.hi = {0.3, 0.05, 0.25}, box.inside = false;
  std::vector<Vec3> box_pts;
  for (int i = 0; i < 8; ++i)
    box_pts.push_back({i & 1 ? box.hi.x : box.lo.x, i & 2 ? box.hi.y : box.lo.y,
                       i & 4 ? box.hi.z : box.lo.z});

  for (const double t : {5.0, 12.0})
  {
    const bool rotated = t > 10;
    Wall wp("plate", plate, 0, turned(pivot));
    wp.move_to(t);
    Boxes b = world_boxes(wp.pose(), plate_pts);
    expect_bounds(wp, b.surface, rotated ? b.outer : b.surface, 0.0, rotated ? "rotated plate" : "plate");
    EXPECT_GT(expect_no_missed_contact(wp, b.surface, [&](const Vec3& x, double r)
                                       { WallHit h; return plate.closest(wp.pose().to_body(x), r, h); }),
              100);

    Wall wc("cylinder", cyl, 0, turned(pivot));
    wc.move_to(t);
    b = world_boxes(wc.pose(), cyl_pts);
    expect_bounds(wc, b.surface, rotated ? b.outer : b.surface, cyl_err,
                  rotated ? "rotated cylinder" : "cylinder");
    EXPECT_GT(expect_no_missed_contact(wc, b.surface, [&](const Vec3& x, double r)
                                       { WallHit h; return cyl.closest(wc.pose().to_body(x), r, h); }),
              100);

    Wall wb("block", box, 0, turned(pivot));
    wb.move_to(t);
    b = world_boxes(wb.pose(), box_pts);
    expect_bounds(wb, b.surface, b.surface, 0.0, rotated ? "rotated solid box" : "solid box");
    EXPECT_GT(expect_no_missed_contact(wb, b.surface, [&](const Vec3& x, double r)
                                       { WallHit h[6]; return box.closest_all(wb.pose().to_body(x), r, h) > 0; }),
              100);
  }
}

TEST(WallBounds, RodBeltCoversTheRodsAtEveryPosition)
{
  RodBeltGeometry belt;
  belt.path.c1 = {0, 0, 0}, belt.path.c2 = {0.8 * std::cos(0.4), 0, 0.8 * std::sin(0.4)};
  belt.path.plane_normal = {0, -1, 0}, belt.path.radius = 0.05, belt.path.speed = 0.7;
  belt.rod_radius = 0.006, belt.half_width = 0.2, belt.n_rods = 60;
  Wall w("belt", belt, 0, Kinematics{});
  w.move_to(0.37);
  // The rods' union over all belt positions: the pitch line swept by the rod's cross-section
  // (a circle of rod_radius in the path plane), +-half_width along the plane normal.
  Aabb s;
  Vec3 e1, e2;
  basis(belt.path.plane_normal, e1, e2);
  const double L = belt.path.length();
  for (int n = 0; n < n_circle; ++n)
  {
    Vec3 p, tangent;
    belt.path.at(L * n / n_circle, p, tangent);
    for (int m = 0; m < 64; ++m)
    {
      const double a = 2 * pi * m / 64;
      for (int side : {-1, 1})
        s.add(p + belt.rod_radius * (std::cos(a) * e1 + std::sin(a) * e2) +
              (side * belt.half_width) * belt.path.plane_normal);
    }
  }
  // Sampling error: pitch-line spacing L / n_circle along a sprocket, and 64 points per rod circle.
  const double err = belt.path.radius * (1 - std::cos(pi * L / n_circle / belt.path.radius)) +
                     belt.rod_radius * (1 - std::cos(pi / 64));
  expect_bounds(w, s, s, err, "rod belt");
  const RodBeltGeometry& g = std::get<RodBeltGeometry>(w.geometry()); // with the offset at t
  EXPECT_GT(expect_no_missed_contact(w, s, [&](const Vec3& x, double r)
                                     { WallHit h[8]; return g.closest_all(x, r, h, 8) > 0; }),
            100);
}
