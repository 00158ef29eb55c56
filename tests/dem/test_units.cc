// Unit tests: contact-law parts against their formulas, the Coulomb limit, restitution maps,
// material-pair table, wall geometry, kinematics, STL reading, history records, decomposition.
#include "test_util.h"

#include "dem/contact_law.h"
#include "dem/history.h"
#include "dem/restitution.h"

#include <cmath>
#include <random>
#include <tuple>
#include <algorithm>
#include <cstdio>
#include <fstream>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

namespace
{
PairProperties props(double E_star, double G_star, double e, double mu, double mu_r)
{
  PairProperties p;
  p.E_star = E_star, p.G_star = G_star, p.restitution = e, p.beta = beta_edem(e);
  p.friction = mu, p.rolling_friction = mu_r;
  p.sqrt_St_over_Sn = std::sqrt(4 * G_star / E_star);
  return p;
}
ContactKinematics kin(double overlap, const Vec3& v_rel, double R = 0.005, double m = 1e-3)
{
  ContactKinematics k;
  k.n = {0, 0, 1};
  k.overlap = overlap;
  k.v_rel = v_rel;
  k.R_eff = R, k.m_eff = m;
  return k;
}
} // namespace

TEST(UnitContactLaw, HertzNormalForceAndDampingMatchFormulas)
{
  ContactOptions o;
  o.dt = 1e-6;
  const ContactLaw<HertzNormal, NoRolling> law{o};
  const PairProperties p = props(3e6, 1e6, 0.5, 0.5, 0);
  const double d = 1e-4, R = 0.005, m = 1e-3, vn = -0.3; // approaching
  double h[3] = {0, 0, 0};
  const ContactResult r = law(kin(d, {0, 0, vn}, R, m), p, h);
  const double Sn = 2 * p.E_star * std::sqrt(R * d);
  const double expected = 4.0 / 3.0 * p.E_star * std::sqrt(R) * std::pow(d, 1.5) -
                          (-2 * std::sqrt(5.0 / 6.0) * p.beta * std::sqrt(Sn * m)) * vn;
  EXPECT_NEAR(-r.force_on_a.z / expected, 1.0, 1e-12) << "F_n = 4/3 E* sqrt(R*) d^3/2 + damping";
  EXPECT_DOUBLE_EQ(r.normal_force, expected);
}

TEST(UnitContactLaw, NormalForceIsClampedAtZeroWhenSeparatingFast)
{
  ContactOptions o;
  o.dt = 1e-6;
  const ContactLaw<HertzNormal, NoRolling> law{o};
  double h[3] = {0, 0, 0};
  const ContactResult r = law(kin(1e-7, {0, 0, 5.0}, 0.005, 1e-3), props(3e6, 1e6, 0.1, 0.5, 0), h);
  EXPECT_EQ(r.normal_force, 0.0) << "no tension from a non-cohesive contact";
}

TEST(UnitContactLaw, CoulombLimitTruncatesTheSpring)
{
  ContactOptions o;
  o.dt = 1e-4;
  const ContactLaw<HertzNormal, NoRolling> law{o};
  const PairProperties p = props(3e6, 1e6, 1.0, 0.3, 0); // e = 1: no damping
  const double d = 1e-4, R = 0.005;
  double h[3] = {0, 0, 0};
  const double Fn = 4.0 / 3.0 * p.E_star * std::sqrt(R) * std::pow(d, 1.5);
  const double St = 8 * p.G_star * std::sqrt(R * d);
  ContactResult r;
  for (int k = 0; k < 1000; ++k) // keep sliding along x
    r = law(kin(d, {0.1, 0, 0}, R), p, h);
  const double Ft = std::hypot(r.force_on_a.x, r.force_on_a.y);
  EXPECT_NEAR(Ft / (p.friction * Fn), 1.0, 1e-12) << "|F_t| = mu |F_n| while sliding";
  EXPECT_NEAR(std::hypot(h[0], h[1]) * St / (p.friction * Fn), 1.0, 1e-12)
      << "the spring itself is truncated to mu F_n / S_t";
  // Reverse: the truncated spring unloads elastically at once.
  r = law(kin(d, {-0.1, 0, 0}, R), p, h);
  EXPECT_LT(std::abs(r.force_on_a.x), p.friction * Fn);
}

TEST(UnitContactLaw, TangentialSpringIsElasticBelowTheLimit)
{
  ContactOptions o;
  o.dt = 1e-6;
  const ContactLaw<HertzNormal, NoRolling> law{o};
  const PairProperties p = props(3e6, 1e6, 1.0, 10.0, 0);
  const double d = 1e-4, R = 0.005;
  double h[3] = {0, 0, 0};
  ContactResult r;
  for (int k = 0; k < 10; ++k)
    r = law(kin(d, {0.01, 0, 0}, R), p, h);
  const double St = 8 * p.G_star * std::sqrt(R * d);
  EXPECT_NEAR(r.force_on_a.x / (St * 10 * 1e-6 * 0.01), 1.0, 1e-12) << "F_t = S_t xi";
}

TEST(UnitContactLaw, ConstantTorqueRollingOpposesRelativeRolling)
{
  ContactOptions o;
  o.dt = 1e-6;
  const ContactLaw<HertzNormal, ConstantTorqueRolling> law{o};
  const PairProperties p = props(3e6, 1e6, 1.0, 0.5, 0.1);
  ContactKinematics k = kin(1e-4, {});
  k.w_rel = {3.0, 0, 7.0}; // the twisting part (along n) is ignored
  double h[3] = {0, 0, 0};
  const ContactResult r = law(k, p, h);
  const double Fn = 4.0 / 3.0 * p.E_star * std::sqrt(k.R_eff) * std::pow(k.overlap, 1.5);
  EXPECT_NEAR(r.rolling_torque_on_a.x, -0.1 * k.R_eff * Fn, 1e-15);
  EXPECT_EQ(r.rolling_torque_on_a.z, 0.0);
}

TEST(UnitContactLaw, LinearLawGivesExactRestitution)
{
  // Linear spring-dashpot with beta = ln e / sqrt(ln^2 e + pi^2): analytic e (Cundall & Strack).
  ContactOptions o;
  o.linear_kn = 1e4;
  const double m = 1e-3, e = 0.4;
  const double omega = std::sqrt(o.linear_kn / m);
  o.dt = 1e-4 / omega;
  o.limit_normal_force = false;
  const ContactLaw<LinearNormal, NoRolling> law{o};
  PairProperties p = props(1, 1, e, 0, 0);
  double x = 0, v = -1.0; // overlap grows when v < 0 (approach)
  double h[3] = {0, 0, 0};
  // integrate the 1D contact with velocity Verlet
  double f = 0;
  do
  {
    v += 0.5 * o.dt * f / m;
    x += o.dt * v;
    f = x < 0 ? law(kin(-x, {0, 0, v}, 0.005, m), p, h).force_on_a.z * -1.0 : 0.0;
    v += 0.5 * o.dt * f / m;
  } while (x < 0);
  EXPECT_NEAR(v / e, 1.0, 1e-3);
}

TEST(UnitRestitution, ExactMapInvertsTheHertzRestitution)
{
  for (double e : {0.05, 0.2, 0.5, 0.8, 0.99})
  {
    const double beta = beta_exact_hertz(e, true);
    EXPECT_NEAR(hertz_restitution_from_beta(beta, true), e, 1e-6);
    EXPECT_LT(beta, 0.0);
  }
  EXPECT_EQ(beta_exact_hertz(1.0, true), 0.0);
  EXPECT_NEAR(beta_exact_hertz(0.3, false), beta_edem(0.3), 1e-4) << "without the clamp EDEM is exact";
  EXPECT_NEAR(hertz_restitution_from_beta(0.0, true), 1.0, 1e-7) << "undamped Hertz rebounds fully";
}

TEST(UnitRestitution, EdemMapDeviatesForHertzOnceTensionIsClamped)
{
  // With the no-tension clamp the EDEM beta(e) gives a rebound e above the input for a Hertz
  // spring (cf. Thornton et al. 2013); the deviation grows as e falls.
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9})
  {
    const double out = hertz_restitution_from_beta(beta_edem(e), true);
    std::printf("  e_in %.2f -> e_out %.4f (%+.2f %%)\n", e, out, 100 * (out - e) / e);
    EXPECT_GT(std::abs(out - e), 1e-3);
  }
}

TEST(UnitMaterial, PairTableCombinesPropertiesSymmetrically)
{
  std::vector<Material> m = {{"a", 5e6, 0.3, 1000, {}}, {"b", 2e11, 0.25, 7800, {}}};
  std::vector<InteractionProperties> ip(4);
  ip[1] = ip[2] = {0.6, 0.4, 0.05};
  ip[0] = {0.5, 0.5, 0.1};
  ip[3] = {0.5, 0.5, 0.1};
  MaterialTable t(m, ip, RestitutionMapping::edem);
  const double Es = 1 / ((1 - 0.09) / 5e6 + (1 - 0.0625) / 2e11);
  const double Ga = 5e6 / 2.6, Gb = 2e11 / 2.5;
  const double Gs = 1 / ((2 - 0.3) / Ga + (2 - 0.25) / Gb);
  EXPECT_NEAR(t(0, 1).E_star / Es, 1.0, 1e-14);
  EXPECT_NEAR(t(1, 0).G_star / Gs, 1.0, 1e-14);
  EXPECT_EQ(t(0, 1).friction, 0.4);
  EXPECT_EQ(t(1, 0).rolling_friction, 0.05);
  EXPECT_NEAR(t(0, 1).beta, std::log(0.6) / std::sqrt(std::log(0.6) * std::log(0.6) + pi * pi), 1e-15);
}

TEST(UnitMaterial, RayleighTime)
{
  const Material m{"x", 5e6, 0.3, 1500, {}};
  const double G = 5e6 / 2.6;
  EXPECT_NEAR(rayleigh_time(0.005, m), pi * 0.005 * std::sqrt(1500 / G) / (0.1631 * 0.3 + 0.8766), 1e-15);
}

TEST(UnitGeometry, ClosestPoints)
{
  WallHit h;
  const PlaneGeometry plane{{0, 0, 1}, {0, 0, 1}};
  ASSERT_TRUE(plane.closest({0.3, 0.2, 1.004}, 0.005, h));
  EXPECT_NEAR(h.distance, 0.004, 1e-15);
  EXPECT_FALSE(plane.closest({0, 0, 1.006}, 0.005, h));

  const CylinderGeometry rod{{0, 0, 0}, {0, 1, 0}, 0.01, 0.5};
  ASSERT_TRUE(rod.closest({0.0, 0.2, 0.014}, 0.005, h));
  EXPECT_NEAR(h.distance, 0.004, 1e-15);
  EXPECT_NEAR(h.normal.z, 1.0, 1e-15);
  ASSERT_TRUE(rod.closest({0.0, 0.503, 0.0}, 0.005, h)) << "end cap";
  EXPECT_NEAR(h.distance, 0.003, 1e-15);
  ASSERT_TRUE(rod.closest({0.0, 0.0, 0.009}, 0.005, h)) << "centre inside the rod";
  EXPECT_NEAR(h.distance, -0.001, 1e-15);

  const PlateGeometry plate{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, 0.1, 0.05};
  ASSERT_TRUE(plate.closest({0.103, 0, 0.0}, 0.005, h)) << "edge of the plate";
  EXPECT_NEAR(h.distance, 0.003, 1e-15);
  EXPECT_NEAR(h.normal.x, 1.0, 1e-15);
  ASSERT_TRUE(plate.closest({0, 0, -0.002}, 0.005, h)) << "two-sided";
  EXPECT_NEAR(h.normal.z, -1.0, 1e-15);

  WallHit hits[6];
  const BoxGeometry box{{0, 0, 0}, {1, 1, 1}, true};
  EXPECT_EQ(box.closest_all({0.002, 0.003, 0.5}, 0.005, hits), 2) << "corner region: two faces";

  MeshGeometry m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  h = m.closest_on_triangle({0.2, 0.3, 0.004}, 0);
  EXPECT_TRUE(h.face);
  EXPECT_NEAR(h.distance, 0.004, 1e-15);
  EXPECT_NEAR(h.bary[0] + h.bary[1] + h.bary[2], 1.0, 1e-15);
  EXPECT_NEAR(h.bary[1], 0.2, 1e-15);
  h = m.closest_on_triangle({-0.003, -0.004, 0}, 0);
  EXPECT_FALSE(h.face);
  EXPECT_NEAR(h.distance, 0.005, 1e-15) << "vertex region";
}

TEST(UnitKinematics, RotationPoseAndVelocity)
{
  Kinematics k;
  k.type = Kinematics::Type::sequence;
  MotionSegment s;
  s.type = MotionSegment::Type::rotate;
  s.duration = 1e300;
  s.axis_point = {1, 0, 0};
  s.axis = {0, 0, 1};
  s.angular_speed = pi / 2;
  k.segments = {s};
  const Pose p = k.at(1.0); // quarter turn about (1,0,0)
  const Vec3 x = p.to_world({2, 0, 0});
  EXPECT_NEAR(x.x, 1.0, 1e-12);
  EXPECT_NEAR(x.y, 1.0, 1e-12);
  const Vec3 v = p.velocity(x);
  EXPECT_NEAR(v.x, -pi / 2, 1e-12) << "v = omega x r";
}

TEST(UnitKinematics, RotateThenTranslateSequence)
{
  Kinematics k;
  k.type = Kinematics::Type::sequence;
  MotionSegment a, b;
  a.type = MotionSegment::Type::rotate, a.duration = 1.0, a.axis = {0, 0, 1}, a.angular_speed = pi;
  b.type = MotionSegment::Type::translate, b.duration = 1e300, b.velocity = {0, 2, 0};
  k.segments = {a, b};
  const Pose p = k.at(1.5);
  const Vec3 x = p.to_world({1, 0, 0}); // half turn -> (-1, 0, 0), then 0.5 s at 2 m/s in y
  EXPECT_NEAR(x.x, -1.0, 1e-12);
  EXPECT_NEAR(x.y, 1.0, 1e-12);
  EXPECT_NEAR(p.velocity(x).y, 2.0, 1e-12);
}

TEST(UnitKinematics, ChainPathIsClosedAndContinuous)
{
  ChainPath c;
  c.c1 = {0, 0, 0}, c.c2 = {1, 0, 0}, c.plane_normal = {0, -1, 0}, c.radius = 0.1;
  const double L = c.length();
  EXPECT_NEAR(L, 2 + 2 * pi * 0.1, 1e-14);
  Vec3 prev, t;
  c.at(0, prev, t);
  EXPECT_NEAR(prev.z, 0.1, 1e-14) << "upper strand for normal -y: (0,-1,0) x (1,0,0) = +z";
  const int n = 10000;
  for (int k = 1; k <= n; ++k)
  {
    Vec3 x;
    c.at(L * k / n, x, t);
    EXPECT_NEAR(norm(x - prev), L / n, 1e-9) << "continuous, unit speed, at s = " << L * k / n;
    prev = x;
  }
}

TEST(UnitKinematics, ChainPathProjectionInvertsThePath)
{
  ChainPath c;
  c.c1 = {0.2, 0.1, 0.3}, c.c2 = {1.4, 0.1, 0.8}, c.plane_normal = {0, -1, 0}, c.radius = 0.05;
  const double L = c.length();
  for (int k = 0; k < 997; ++k)
  {
    const double s = L * (k + 0.5) / 997;
    Vec3 x, t;
    c.at(s, x, t);
    const Vec3 out = normalized(cross(c.plane_normal, t)); // outward normal of the stadium
    for (double d : {0.0, 0.03, -0.02})
    {
      double s2 = 0, d2 = 0;
      c.project(x + d * out + 0.7 * c.plane_normal, s2, d2);
      EXPECT_NEAR(s2, s, 1e-9) << "arc length at s = " << s << ", d = " << d;
      EXPECT_NEAR(d2, d, 1e-9) << "signed distance at s = " << s;
    }
  }
}

namespace
{
/// Invariant: the rod belt's windowed search (closest_all) finds exactly the rods a brute-force
/// loop over every rod finds, at `samples` random points around the belt; returns the hits.
int expect_windowed_search_equals_brute_force(const RodBeltGeometry& b, std::mt19937_64& rng, int samples)
{
  std::uniform_real_distribution<double> ux(-0.2, 1.8), uy(-0.4, 0.4), uz(-0.2, 0.8);
  const double reach = 0.03;
  int total = 0;
  for (int k = 0; k < samples; ++k)
  {
    const Vec3 p{ux(rng), uy(rng), uz(rng)};
    WallHit hits[32];
    const int n = b.closest_all(p, reach, hits, 32);
    std::vector<int> brute;
    for (int r = 0; r < b.n_rods; ++r)
    {
      Vec3 c, v, w;
      b.rod_state(r, c, v, w);
      WallHit h;
      if (CylinderGeometry{c, b.path.plane_normal, b.rod_radius, b.half_width}.closest(p, reach, h))
        brute.push_back(r);
    }
    std::vector<int> found;
    for (int i = 0; i < n; ++i)
      found.push_back(hits[i].element);
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, brute) << "at " << p.x << ", " << p.y << ", " << p.z;
    if (found != brute)
      return total;
    total += n;
  }
  return total;
}

RodBeltGeometry test_belt()
{
  RodBeltGeometry b;
  b.path.c1 = {0, 0, 0}, b.path.c2 = {1.5, 0, 0.55}, b.path.plane_normal = {0, -1, 0};
  b.path.radius = 0.05, b.path.speed = 1.0, b.path.phase = 0.013;
  b.rod_radius = 0.0055, b.half_width = 0.3, b.n_rods = 120, b.offset = 0.37, b.moving = true;
  return b;
}
} // namespace

TEST(UnitWalls, RodBeltWindowedSearchEqualsCheckingEveryRod)
{
  // Invariant: the O(1) arc-length window finds exactly the rods a brute-force loop finds.
  std::mt19937_64 rng(5);
  EXPECT_GT(expect_windowed_search_equals_brute_force(test_belt(), rng, 20000), 1000)
      << "the sample must exercise rods";
}

TEST(UnitWalls, CompliantRodBeltSearchEqualsCheckingEveryRod)
{
  // The same invariant for a compliant belt (rods of the upper strand displaced along the
  // strand's normal by up to 40 mm, both ways, as carry_rods does): the strand window and the
  // rigid window together find exactly the rods a brute-force loop finds, each once.
  RodBeltGeometry b = test_belt();
  const ChainPath::Frame f = b.path.frame();
  b.rod_offset.assign(b.n_rods, Vec3{});
  b.rod_offset_velocity.assign(b.n_rods, Vec3{});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uh(-0.04, 0.01);
  for (int k = 0; k < b.n_rods; ++k)
  {
    Vec3 c, t;
    b.path.at(f, b.path.phase + b.offset + k * b.pitch(), c, t);
    if (dot(t, f.u) > 1 - 1e-12) // the upper strand
    {
      const double hk = uh(rng);
      b.rod_offset[k] = hk * f.m;
      b.max_offset = std::max(b.max_offset, std::abs(hk));
    }
  }
  EXPECT_GT(expect_windowed_search_equals_brute_force(b, rng, 40000), 1000)
      << "the sample must exercise rods";
}

TEST(UnitStl, ReadsAsciiAndBinaryAndMergesVertices)
{
  const char* ascii = "/tmp/tuberflow_test_square.stl";
  {
    std::ofstream o(ascii);
    o << "solid sq\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
         "endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
         "endloop\nendfacet\nendsolid sq\n";
  }
  const MeshGeometry a = read_stl(ascii, 0.001);
  EXPECT_EQ(a.triangles.size(), 2u);
  EXPECT_EQ(a.body_vertices.size(), 4u);
  EXPECT_NEAR(a.body_vertices[1].x, 0.001, 1e-15);
  const char* bin = "/tmp/tuberflow_test_square_bin.stl";
  {
    std::ofstream o(bin, std::ios::binary);
    char header[80] = {};
    o.write(header, 80);
    const std::uint32_t n = 2;
    o.write(reinterpret_cast<const char*>(&n), 4);
    const float tris[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 0}};
    for (const auto& t : tris)
    {
      o.write(reinterpret_cast<const char*>(t), 48);
      const std::uint16_t attr = 0;
      o.write(reinterpret_cast<const char*>(&attr), 2);
    }
  }
  const MeshGeometry b = read_stl(bin);
  EXPECT_EQ(b.triangles.size(), 2u);
  EXPECT_EQ(b.body_vertices.size(), 4u);
  EXPECT_THROW(read_stl("/nonexistent.stl"), std::invalid_argument);
}

TEST(UnitHistory, RecordsSortAndFind)
{
  HistoryRecords r;
  r.width = 2;
  const double a[2] = {1, 2}, b[2] = {3, 4}, c[2] = {5, 6};
  r.push_back(7, 3, a);
  r.push_back(2, 9, b);
  r.push_back(7, 1, c);
  r.sort();
  EXPECT_EQ(r.owner[0], 2);
  EXPECT_EQ(r.key[1], 1);
  EXPECT_EQ(r.data[2], 5.0);
  EXPECT_EQ(r.find_owner(7), 1u);
  EXPECT_EQ(r.find_owner(5), r.size());
}

// HistoryRecords::sort against an independent reference: std::sort of (owner, key, data) tuples,
// on shuffled records of several widths; a second sort (the already-ordered shortcut) changes
// nothing.
TEST(UnitHistory, SortMatchesAReferenceSort)
{
  std::mt19937 rng(5);
  for (int width : {0, 1, 6})
  {
    HistoryRecords r;
    r.width = width;
    std::vector<std::tuple<GlobalId, std::int64_t, std::vector<double>>> ref;
    for (int i = 0; i < 2000; ++i)
    {
      const GlobalId o = rng() % 300;
      const std::int64_t k = static_cast<std::int64_t>(rng() % 100000) * 1000 + i; // unique
      std::vector<double> h(width);
      for (auto& x : h)
        x = std::uniform_real_distribution<double>(-1, 1)(rng);
      r.push_back(o, k, h.data());
      ref.emplace_back(o, k, h);
    }
    r.sort();
    std::sort(ref.begin(), ref.end());
    ASSERT_EQ(r.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i)
    {
      ASSERT_EQ(r.owner[i], std::get<0>(ref[i]));
      ASSERT_EQ(r.key[i], std::get<1>(ref[i]));
      for (int c = 0; c < width; ++c)
        ASSERT_EQ(r.data[i * width + c], std::get<2>(ref[i])[c]);
    }
    const auto sorted = r.data;
    r.sort(); // already sorted: unchanged
    EXPECT_EQ(r.data, sorted);
  }
}

TEST(UnitDomain, WrapAndDecomposition)
{
  Domain d({{0, 0, 0}, {1, 2, 3}, {true, false, false}});
  EXPECT_NEAR(d.wrap({1.25, 0, 0}).x, 0.25, 1e-15);
  EXPECT_NEAR(d.wrap({-0.25, 0, 0}).x, 0.75, 1e-15);
  EXPECT_TRUE(d.outside({0.5, 2.5, 1}));
  EXPECT_FALSE(d.outside({5.5, 1, 1}));
  Decomposition dec(d, 3);
  double volume = 0;
  for (int r = 0; r < 3; ++r)
  {
    const Vec3 e = dec.box(r).extent();
    volume += e.x * e.y * e.z;
  }
  EXPECT_NEAR(volume, 6.0, 1e-12) << "boxes tile the domain";
  EXPECT_EQ(dec.owner({0.5, 1.99, 2.999}), dec.owner({0.5, 1.99, 2.999}));
}

TEST(UnitKinematics, CyclicSequenceAfterManyCyclesEqualsRepeatedComposition)
{
  // Rotate a quarter turn about z through (1, 0, 0), then translate: the pose after n cycles
  // (binary powering) equals applying the cycle n times by hand.
  Kinematics k;
  k.type = Kinematics::Type::sequence;
  k.cyclic = true;
  MotionSegment a, b;
  a.type = MotionSegment::Type::rotate, a.duration = 0.5, a.axis_point = {1, 0, 0};
  a.axis = {0, 0, 1}, a.angular_speed = pi;
  b.type = MotionSegment::Type::translate, b.duration = 0.25, b.velocity = {0.4, 0.2, -0.1};
  k.segments = {a, b};
  const Pose one = k.at(0.75);
  Pose manual;
  const int n = 37;
  for (int c = 0; c < n; ++c)
  {
    manual.R = one.R * manual.R;
    manual.c = one.R * manual.c + one.c;
  }
  const Pose p = k.at(n * 0.75 + 1e-12); // just past the n-th cycle (parts move ~5 m/s)
  const Vec3 x{0.3, -0.7, 0.2};
  EXPECT_NEAR(norm(p.to_world(x) - manual.to_world(x)), 0.0, 1e-9);
}
