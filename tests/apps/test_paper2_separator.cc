// Paper 2 separator: geometry units (blade motion law of Sec. 2.2.4, lift chain bar speed, rack
// types of Figure 8, gravity of the tilt, collector/removal regions) and the checkpoint import
// (dem/output.h ImportOptions) that places an agglomerate at the device's inlet.
#include "machines/paper2_separator/separator_geometry.h"

#include "dem/output.h"
#include "dem/solver.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <unistd.h>

using namespace tuberflow;
using namespace tuberflow::apps;
using dem::Vec3;

namespace
{
constexpr double pi = 3.14159265358979323846;
constexpr double tight = 1e-12; ///< [m] or [m/s]: round-off of a few rigid-motion compositions

Vec3 root_point(const SeparatorLayout& g, const Paper2SeparatorSpec& r)
{
  return g.overburden_axis_in + Vec3{0, 0.01, r.overburden_radius}; // body: top of the inlet sprocket
}
} // namespace

TEST(Paper2Separator, BladeHalfTurnEndsPointingDownAtTheLowerStrand)
{
  Paper2SeparatorSpec r;
  const SeparatorLayout g = separator_layout(r);
  const dem::Kinematics m = blade_motion(r, g, 0);
  const double R = r.overburden_radius, v = r.blade_speed, t_turn = pi * R / v;
  const dem::Pose p = m.at(t_turn);
  // Half a circle about the inlet axis: root from the top to the bottom of the sprocket, the
  // blade's radial direction (+z) reversed, the across direction (y) kept.
  const Vec3 root = p.to_world(root_point(g, r));
  EXPECT_NEAR(root.x, g.overburden_axis_in.x, tight);
  EXPECT_NEAR(root.y, 0.01, tight);
  EXPECT_NEAR(root.z, g.overburden_axis_in.z - R, tight);
  const Vec3 ez = p.R * Vec3{0, 0, 1}, ey = p.R * Vec3{0, 1, 0};
  EXPECT_NEAR(ez.z, -1.0, tight);
  EXPECT_NEAR(ey.y, 1.0, tight);
  // The tooth tips then hang `blade clearance` above the bar tops.
  const Vec3 tip = p.to_world(root_point(g, r) + Vec3{0, 0, r.blade_height + r.tooth_height});
  EXPECT_NEAR(tip.z - g.bar_top, r.blade_clearance, tight);
  // A quarter turn: the blade points upstream (-x), the rotation runs down in front of the axis.
  const Vec3 quarter = m.at(0.5 * t_turn).R * Vec3{0, 0, 1};
  EXPECT_NEAR(quarter.x, -1.0, tight);
}

TEST(Paper2Separator, BladeVelocityIsContinuousAtTheEndOfTheTurn)
{
  Paper2SeparatorSpec r;
  const SeparatorLayout g = separator_layout(r);
  const dem::Kinematics m = blade_motion(r, g, 0);
  const double R = r.overburden_radius, v = r.blade_speed, t_turn = pi * R / v, eps = 1e-9;
  // omega = v_b / R (Sec. 2.2.4): the root on the chain moves at v_b before and after.
  const dem::Pose before = m.at(t_turn - eps), after = m.at(t_turn + eps);
  EXPECT_NEAR(dem::norm(before.omega), v / R, 1e-12);
  EXPECT_NEAR(dem::norm(after.omega), 0.0, 1e-15);
  const Vec3 vb = before.velocity(before.to_world(root_point(g, r)));
  const Vec3 va = after.velocity(after.to_world(root_point(g, r)));
  const double tol = 10 * eps * v * v / R; // the root turns by omega eps before the end
  EXPECT_NEAR(vb.x, v, tol);
  EXPECT_NEAR(vb.z, 0.0, tol);
  EXPECT_NEAR(va.x, v, tight);
  EXPECT_NEAR(va.z, 0.0, tight);
  // The translation runs `overburden length` in +x, then the blade turns up at the outlet axis.
  const dem::Pose end_run = m.at(t_turn + r.overburden_length / v);
  EXPECT_NEAR(end_run.to_world(root_point(g, r)).x, g.overburden_axis_out.x, 1e-9);
}

TEST(Paper2Separator, BladesRunAroundTheirLoopAndFollowEachOther)
{
  Paper2SeparatorSpec r;
  const SeparatorLayout g = separator_layout(r);
  ASSERT_GE(g.n_blades, 2);
  EXPECT_NEAR(g.blade_period, (2 * pi * r.overburden_radius + 2 * r.overburden_length) / r.blade_speed, 1e-12);
  const dem::Kinematics m0 = blade_motion(r, g, 0), m1 = blade_motion(r, g, 1);
  // After a whole period the blade is back in its parked pose.
  const dem::Pose p = m0.at(3 * g.blade_period);
  const Vec3 x0 = root_point(g, r);
  EXPECT_NEAR(dem::norm(p.to_world(x0) - x0), 0.0, 1e-9);
  // Blade 1 is 1/n of a period ahead of blade 0.
  const double t = 0.37;
  const Vec3 a = m1.at(t).to_world(x0), b = m0.at(t + g.blade_period / g.n_blades).to_world(x0);
  EXPECT_NEAR(dem::norm(a - b), 0.0, 1e-9);
}

TEST(Paper2Separator, ChainBarsMoveAtTheChainSpeed)
{
  Paper2SeparatorSpec r;
  r.chain_speed = 0.226;
  const SeparatorWalls w = separator_walls(r, 0, 1, 2);
  auto chain = std::get<dem::RodBeltGeometry>(w.walls[SeparatorWalls::chain_wall].geometry());
  dem::Wall wall("chain", chain, 0, dem::Kinematics{});
  wall.move_to(0.5);
  const auto& belt = std::get<dem::RodBeltGeometry>(wall.geometry());
  EXPECT_NEAR(belt.pitch(), r.bar_pitch, 0.5 * r.bar_pitch / belt.n_rods + 1e-12);
  int upper = 0;
  for (int k = 0; k < belt.n_rods; ++k)
  {
    Vec3 c, v, om;
    belt.rod_state(k, c, v, om);
    if (std::abs(c.z) < 1e-12 && c.x > 0 && c.x < r.chain_length) // upper strand
    {
      ++upper;
      EXPECT_NEAR(v.x, r.chain_speed, 1e-12);
      EXPECT_NEAR(v.z, 0.0, 1e-12);
      EXPECT_NEAR(dem::norm(om), 0.0, 1e-12);
    }
  }
  EXPECT_GT(upper, 0.9 * r.chain_length / belt.pitch() - 2);
  // The bar tops of the upper strand are at layout.bar_top.
  EXPECT_NEAR(separator_layout(r).bar_top, 0.5 * r.bar_diameter, tight);
}

TEST(Paper2Separator, RackTypesGiveTheirToothCountsAndShapes)
{
  Paper2SeparatorSpec r;
  const double width = 0.16;
  const int teeth = static_cast<int>(std::floor(width / r.tooth_pitch));
  const double h = r.blade_height, ht = r.tooth_height, p = r.tooth_pitch;
  for (RackType type : {RackType::triangular, RackType::rectangular, RackType::oblique})
  {
    r.rack_type = type;
    const BladeProfile b = blade_profile(r, width);
    EXPECT_EQ(b.teeth, teeth);
    double area = 0, r_max = 0;
    for (std::size_t v = 0; v < b.y.size(); ++v)
    {
      EXPECT_LE(std::abs(b.y[v]), 0.5 * width + tight);
      EXPECT_GE(b.r[v], -tight);
      EXPECT_LE(b.r[v], h + ht + tight);
      r_max = std::max(r_max, b.r[v]);
    }
    EXPECT_NEAR(r_max, h + ht, tight);
    for (const auto& t : b.triangles)
      area += 0.5 * std::abs((b.y[t[1]] - b.y[t[0]]) * (b.r[t[2]] - b.r[t[0]]) -
                             (b.y[t[2]] - b.y[t[0]]) * (b.r[t[1]] - b.r[t[0]]));
    // Body + teeth: triangles of base p and height ht, or (slanted) rectangles of width f p.
    const double tooth = type == RackType::triangular ? 0.5 * p * ht : r.tooth_width_fraction * p * ht;
    EXPECT_NEAR(area, width * h + teeth * tooth, 1e-12) << static_cast<int>(type);
    EXPECT_EQ(b.triangles.size(), static_cast<std::size_t>(2 + teeth * (type == RackType::triangular ? 1 : 2)));
  }
  // Oblique teeth: tops shifted by ht tan(angle) against their bases.
  r.rack_type = RackType::oblique;
  const BladeProfile b = blade_profile(r, width);
  const int v0 = 4; // first tooth: base left, base right, top right, top left
  EXPECT_NEAR(b.y[v0 + 3] - b.y[v0], ht * std::tan(r.oblique_tooth_angle_deg * pi / 180), tight);
}

TEST(Paper2Separator, TiltTurnsGravityAndTheCollectorHangsUnderTheHead)
{
  Paper2SeparatorSpec r;
  r.tilt_angle_deg = 30;
  const SeparatorLayout g = separator_layout(r);
  const double th = pi / 6;
  EXPECT_NEAR(g.gravity.x, -9.81 * std::sin(th), 1e-12);
  EXPECT_NEAR(g.gravity.z, -9.81 * std::cos(th), 1e-12);
  EXPECT_NEAR(dem::dot(g.gravity, g.world_up), -9.81, 1e-12); // world "up" is against gravity
  EXPECT_NEAR(dem::dot(g.world_forward, g.world_up), 0.0, 1e-15);
  // A point straight below the head axis, inside the collector's height band, is collected and
  // not removed; a point under the chain's middle is removed, not collected.
  const Vec3 in_box = g.head_axis - (r.collector_depth - 0.5 * r.collector_height) * g.world_up;
  EXPECT_TRUE(g.collected(in_box));
  EXPECT_FALSE(g.removed(in_box));
  const Vec3 under = {0.5 * r.chain_length, 0, g.removal_z - 1e-3};
  EXPECT_TRUE(g.removed(under));
  EXPECT_FALSE(g.collected(under));
  EXPECT_FALSE(g.removed({0.5 * r.chain_length, 0, g.bar_top + 0.01})); // on the bars
  EXPECT_TRUE(g.removed({-r.sprocket_radius - r.bar_diameter, 0, 0.05}));  // thrown back off the tail
  // The domain holds the chain, the blades' lower strand and the collector.
  EXPECT_TRUE(g.domain.contains(in_box));
  EXPECT_TRUE(g.domain.contains(under));
  EXPECT_TRUE(g.domain.contains(g.overburden_axis_out - Vec3{0, 0, g.blade_reach}));
}

TEST(Paper2Separator, ImportShiftsTheStateKeepsBondsAndDropsWallContacts)
{
  using namespace tuberflow::dem;
  // Two bonded soil spheres resting on a plane, 200 steps, checkpointed; imported into a solver
  // without walls, shifted by (1, 0, 0.5) m.
  Material soil{"soil", 1.2012e6, 0.3, 1500, {}};
  std::vector<InteractionProperties> ip(1, InteractionProperties{0.13, 0.56, 0.0});
  SolverParameters sp;
  sp.time_step = 1e-5;
  sp.bonds.classes = {BondClass{"soil_soil", 1.7e8, 9e7, 45000, 6000, 1.0}};
  sp.bonds.set_materials(1);
  sp.bonds.set_class(0, 0, 0);
  sp.bonds.formation_gap = 5e-4;
  DomainParameters dom{{-0.1, -0.1, 0}, {2, 0.1, 1}, {false, false, false}};
  const double R = 5e-3;
  ParticleStore p;
  p.push_back_sphere(1, 0, R, 1500 * 4.0 / 3.0 * pi * R * R * R, {0, 0, R}, {}, {});
  p.push_back_sphere(2, 0, R, 1500 * 4.0 / 3.0 * pi * R * R * R, {2 * R + 2e-4, 0, R}, {}, {});
  p.n_owned = p.size();
  const std::string file = "/tmp/tuberflow_import_test_" + std::to_string(::getpid()) + ".h5";
  Vec3 x_before, v_before;
  std::size_t pair_records = 0;
  {
    std::vector<Wall> walls;
    walls.emplace_back("floor", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, 0, Kinematics{});
    DemSolver s(MPI_COMM_WORLD, sp, dom, MaterialTable({soil}, ip, RestitutionMapping::exact), std::move(walls));
    s.add_particles(p);
    s.setup();
    ASSERT_EQ(s.form_bonds()[0], 1);
    for (int k = 0; k < 200; ++k)
      s.step();
    HistoryRecords pairs, wrec;
    s.collect_history(pairs, wrec);
    ASSERT_GT(wrec.size(), 0u) << "the spheres touch the floor";
    pair_records = pairs.size();
    x_before = s.particles().x[0];
    v_before = s.particles().v[0];
    write_checkpoint(s, file);
  }
  DemSolver t(MPI_COMM_WORLD, sp, dom, MaterialTable({soil}, ip, RestitutionMapping::exact), {});
  ImportOptions opt;
  opt.shift = {1, 0, 0.5};
  read_checkpoint(t, file, opt);
  t.setup();
  EXPECT_EQ(t.step_count(), 0);
  EXPECT_DOUBLE_EQ(t.time(), 0.0);
  const auto& q = t.particles();
  ASSERT_EQ(q.n_owned, 2u);
  EXPECT_EQ(q.gid[0], 1);
  EXPECT_DOUBLE_EQ(q.x[0].x, x_before.x + 1);
  EXPECT_DOUBLE_EQ(q.x[0].z, x_before.z + 0.5);
  const BondCounts b = t.bond_counts();
  EXPECT_EQ(b.formed[0], 1);
  EXPECT_EQ(b.intact[0], 1);
  HistoryRecords pairs, wrec;
  t.collect_history(pairs, wrec);
  EXPECT_EQ(wrec.size(), 0u) << "wall contact state is dropped";
  EXPECT_EQ(pairs.size(), pair_records) << "the bonded pair keeps its history";
  ASSERT_EQ(t.local_bonds().size(), 1u);
  EXPECT_EQ(t.local_bonds()[0].state, bond_intact);
  // A feed velocity is added to every particle's velocity.
  DemSolver fed(MPI_COMM_WORLD, sp, dom, MaterialTable({soil}, ip, RestitutionMapping::exact), {});
  opt.velocity = {0.302, 0, 0};
  read_checkpoint(fed, file, opt);
  EXPECT_DOUBLE_EQ(fed.particles().v[0].x, v_before.x + 0.302);
  EXPECT_DOUBLE_EQ(fed.particles().v[0].z, v_before.z);
  // A shift that moves the state out of the domain is an input error.
  DemSolver u(MPI_COMM_WORLD, sp, dom, MaterialTable({soil}, ip, RestitutionMapping::exact), {});
  opt.shift = {5, 0, 0};
  EXPECT_THROW(read_checkpoint(u, file, opt), std::invalid_argument);
  std::remove(file.c_str());
}

TEST(Paper2Separator, RemovalSinksAreExactlyTheRemovalRegion)
{
  // `delete removed soil` hands the removal region to the DEM as sinks (intersections of
  // half-spaces (x - point) . normal < 0): a point is in one of them iff SoilTracker counts it as
  // removed (SeparatorLayout::removed), here for a tilted device over its whole domain.
  Paper2SeparatorSpec r;
  r.tilt_angle_deg = 30;
  const SeparatorLayout g = separator_layout(r);
  const auto sinks = g.removal_sinks();
  auto in_a_sink = [&](const Vec3& x)
  {
    for (const auto& sink : sinks)
    {
      bool inside = true;
      for (const auto& h : sink)
        inside = inside && dem::dot(x - h.point, h.normal) < 0;
      if (inside)
        return true;
    }
    return false;
  };
  unsigned long long state = 12345;
  auto u = [&] // 64-bit LCG (Knuth's MMIX constants): enough for sample points
  {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state >> 11) / double(1ULL << 53);
  };
  const Vec3 lo = g.domain.lo, ext = g.domain.extent();
  int removed = 0;
  for (int n = 0; n < 200000; ++n)
  {
    const Vec3 x{lo.x + ext.x * u(), lo.y + ext.y * u(), lo.z + ext.z * u()};
    removed += g.removed(x);
    EXPECT_EQ(in_a_sink(x), g.removed(x)) << x.x << ", " << x.y << ", " << x.z;
  }
  EXPECT_GT(removed, 1000);
  EXPECT_LT(removed, 199000);
}

TEST(Paper2Separator, BladesAtFindsTheSpheresTouchingABladeWhereItsMotionPutsIt)
{
  // Blade 0 starts on the inlet sprocket's top (phase 0) and a quarter period of its turn
  // (pi R / (2 v)) later points in -x from the inlet axis: its root at R, its tip at the reach.
  // A sphere of radius rho beside the middle of the sheet (zero thickness) at distance d touches
  // exactly when d < rho, at the time the blade is there and not at the other.
  Paper2SeparatorSpec r;
  const SeparatorLayout g = separator_layout(r);
  const double R = r.overburden_radius, mid = 0.5 * (R + g.blade_reach), rho = 0.005;
  const double t_quarter = 0.5 * pi * R / r.blade_speed;
  const BladesAt at_start(r, g, 0.0), at_quarter(r, g, t_quarter);
  // Beside blade 0 at t = 0: the sheet is the plane x = inlet axis, z in [root, tip].
  const Vec3 up_beside = g.overburden_axis_in + Vec3{0.004, 0.0, mid};
  const Vec3 up_clear = g.overburden_axis_in + Vec3{0.006, 0.0, mid};
  EXPECT_TRUE(at_start.touches(up_beside, rho));
  EXPECT_FALSE(at_start.touches(up_clear, rho));
  // After the quarter turn (about -y, top forward to -x): the plane z = axis, x in [-tip, -root].
  const Vec3 back_beside = g.overburden_axis_in + Vec3{-mid, 0.0, 0.004};
  const Vec3 back_clear = g.overburden_axis_in + Vec3{-mid, 0.0, 0.006};
  EXPECT_TRUE(at_quarter.touches(back_beside, rho));
  EXPECT_FALSE(at_quarter.touches(back_clear, rho));
  EXPECT_FALSE(at_quarter.touches(up_beside, rho)); // no other blade there at that time
  EXPECT_FALSE(at_start.touches(back_beside, rho));
}
