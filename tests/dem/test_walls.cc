// Walls in the solver: triangle meshes against the analytic plane (including a sphere landing on a
// shared edge, which must count once), the per-vertex force report, an externally driven
// (deforming-mesh) wall, and the conveyor surface velocity.
#include "test_util.h"

#include <cmath>
#include <utility>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

namespace
{
constexpr double R = 0.01, rho = 2500, E = 1e7, nu = 0.3;

/// Square [-0.1, 0.1]^2 at z = 0 as two triangles sharing the diagonal (0,0)-(1,1).
MeshGeometry square()
{
  MeshGeometry m;
  m.body_vertices = {{-0.1, -0.1, 0}, {0.1, -0.1, 0}, {0.1, 0.1, 0}, {-0.1, 0.1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.vertices = m.body_vertices;
  return m;
}

/// A ball on one wall (the ball's material index 0, the wall's 1), gravity down.
System ball_and_wall(WallGeometry wall, double e, double mu, Kinematics motion = {})
{
  System s;
  const int m = s.material("ball", E, nu, rho);
  const int w = s.material("wall", E, nu, rho);
  s.interaction(m, w, e, mu);
  s.params.gravity = {0, 0, -9.81};
  s.params.time_step = 0.02 * rayleigh_time(R, s.materials[m]);
  s.walls.emplace_back("wall", std::move(wall), w, motion);
  return s;
}

struct Drop
{
  double max_force = 0, rebound = 0;
};

Drop drop(bool mesh, const Vec3& x0, int* max_contacts = nullptr, MeshGeometry surface = square())
{
  System s;
  const int m = s.material("ball", E, nu, rho);
  const int w = s.material("wall", E, nu, rho);
  s.interaction(m, w, 0.6, 0.3);
  s.params.time_step = 0.02 * rayleigh_time(R, s.materials[m]);
  s.params.skin = 1e-3;
  if (mesh)
    s.walls.emplace_back("mesh", std::move(surface), w, Kinematics{});
  else
    s.walls.emplace_back("plane", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, w, Kinematics{});
  s.sphere(1, m, R, x0, {0, 0, -1.0});
  auto solver = s.build();
  Drop d;
  for (int k = 0; k < 20000 && solver->particles().v[0].z <= 0.5; ++k)
  {
    solver->step();
    d.max_force = std::max(d.max_force, norm(solver->particles().f[0]));
    if (max_contacts)
      *max_contacts = std::max<int>(*max_contacts, static_cast<int>(solver->stats().wall_contacts));
    if (solver->particles().x[0].z > R + 1e-4 && solver->particles().v[0].z > 0)
      break;
  }
  d.rebound = solver->particles().v[0].z;
  return d;
}
} // namespace

TEST(Walls, MeshFaceAndSharedEdgeImpactsMatchThePlane)
{
  const Drop plane = drop(false, {0.03, -0.05, R + 1e-4});
  const Drop face = drop(true, {0.03, -0.05, R + 1e-4});
  int contacts = 0;
  const Drop edge = drop(true, {0.02, 0.02, R + 1e-4}, &contacts); // on the shared diagonal
  EXPECT_NEAR(face.max_force / plane.max_force, 1.0, 1e-9);
  EXPECT_NEAR(face.rebound / plane.rebound, 1.0, 1e-9);
  EXPECT_NEAR(edge.max_force / plane.max_force, 1.0, 1e-6) << "edge shared by two triangles counts once";
  EXPECT_NEAR(edge.rebound / plane.rebound, 1.0, 1e-6);
  EXPECT_EQ(contacts, 1);
}

// Two triangles that both report a face hit at one point touch once: here a facet listed twice
// (as STL exports can hold), its vertices in another order. The same happens on a shared edge
// when the barycentric coordinate rounds to +1 ulp on both sides (FMA contraction in a
// -march=native build made the test above count the diagonal twice: 2 contacts, +25 % force).
TEST(Walls, CoincidentFaceHitsCountOnce)
{
  const Drop plane = drop(false, {0.03, -0.05, R + 1e-4});
  MeshGeometry doubled = square();
  doubled.triangles.push_back({2, 0, 1}); // triangle 0 again
  doubled.vertices = doubled.body_vertices;
  int contacts = 0;
  const Drop twice = drop(true, {0.03, -0.05, R + 1e-4}, &contacts, doubled);
  EXPECT_NEAR(twice.max_force / plane.max_force, 1.0, 1e-9);
  EXPECT_NEAR(twice.rebound / plane.rebound, 1.0, 1e-9);
  EXPECT_EQ(contacts, 1);
}

TEST(Walls, VertexForcesSumToTheReactionAndSplitBarycentrically)
{
  System s = ball_and_wall(square(), 0.3, 0.3);
  const Vec3 at{0.05, -0.03, R};
  s.sphere(1, 0, R, at);
  auto solver = s.build();
  for (int k = 0; k < 20000; ++k)
    solver->step();
  const std::vector<Vec3> f = solver->walls()[0].reduce_vertex_forces(MPI_COMM_WORLD);
  Vec3 sum, moment;
  const auto& verts = solver->walls()[0].mesh().vertices;
  for (std::size_t k = 0; k < f.size(); ++k)
    sum += f[k], moment += cross(verts[k], f[k]);
  const double weight = s.mass(0, R) * 9.81;
  EXPECT_NEAR(sum.z / -weight, 1.0, 1e-4) << "vertex forces carry the particle's weight (at rest)";
  // The vertex forces' resultant acts at the contact point (barycentric split is consistent).
  EXPECT_NEAR(moment.x / (at.y * sum.z), 1.0, 1e-3);
  EXPECT_NEAR(moment.y / (-at.x * sum.z), 1.0, 1e-3);
}

TEST(Walls, ExternallyDrivenMeshLiftsTheParticle)
{
  // The FEM coupling's entry point: vertex positions and velocities set from outside each step.
  System s = ball_and_wall(square(), 0.3, 0.3);
  s.sphere(1, 0, R, {0, -0.05, R});
  auto solver = s.build();
  const double u = 0.2; // lift speed [m/s]
  Wall& wall = solver->walls()[0];
  const std::vector<Vec3> x0 = wall.mesh().body_vertices;
  for (int k = 0; k < 20000; ++k)
  {
    std::vector<Vec3> x = x0, v(x0.size(), Vec3{0, 0, u});
    for (auto& p : x)
      p.z += u * (solver->time() + solver->parameters().time_step);
    wall.set_vertices(x, v);
    solver->step();
  }
  EXPECT_NEAR(solver->particles().v[0].z / u, 1.0, 0.02) << "carried at the wall speed (2 %)";
  EXPECT_NEAR((solver->particles().x[0].z - R) / (u * solver->time()), 1.0, 0.02);
}

TEST(Walls, ConveyorSurfaceVelocityBringsSphereToRollingAtTwoSevenths)
{
  // A sphere dropped onto a belt moving at u slides until its contact point moves with the belt:
  // m v = J, (2/5) m R^2 omega = J R, v + omega R = u  =>  v = 2/7 u (impulse theory).
  Kinematics belt;
  belt.surface_velocity = {1.0, 0, 0};
  System s = ball_and_wall(PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, 0.3, 0.5, belt);
  s.domain = {{-1, -1, -1}, {3, 1, 1}, {false, false, false}};
  s.sphere(1, 0, R, {0, 0, R});
  auto solver = s.build();
  for (int k = 0; k < 40000; ++k)
    solver->step();
  EXPECT_NEAR(solver->particles().v[0].x / (2.0 / 7.0), 1.0, 0.02) << "v = 2/7 u (2 %)";
}

TEST(Walls, MeshConveyorSurfaceVelocityCountsOnce)
{
  // The same 2/7 law on a static triangle mesh with a surface velocity: the contact adds the
  // surface velocity to the vertices' rigid velocity once (counted twice, the sphere would end
  // at 4/7 u).
  Kinematics belt;
  belt.surface_velocity = {1.0, 0, 0};
  MeshGeometry m;
  m.body_vertices = {{-1, -0.5, 0}, {3, -0.5, 0}, {3, 0.5, 0}, {-1, 0.5, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.vertices = m.body_vertices;
  System s = ball_and_wall(m, 0.3, 0.5, belt);
  s.domain = {{-1, -1, -1}, {3, 1, 1}, {false, false, false}};
  s.sphere(1, 0, R, {0, 0, R});
  auto solver = s.build();
  for (int k = 0; k < 40000; ++k)
    solver->step();
  EXPECT_NEAR(solver->particles().v[0].x / (2.0 / 7.0), 1.0, 0.02) << "v = 2/7 u (2 %)";
}

TEST(Walls, RodBeltCarriesASphereUpAnInclineAtTheBeltSpeed)
{
  // A sphere between two rods of a belt inclined at 15 deg (below the angle at which it would roll
  // over the lower rod, asin(pitch / 2 / (R + r)) = 35 deg here) moves with the rods: its velocity
  // equals the belt speed along the incline.
  const double a = 15.0 * 3.14159265358979323846 / 180.0, u = 0.5;
  RodBeltGeometry b;
  b.path.c1 = {0, 0, 0}, b.path.c2 = {std::cos(a), 0, std::sin(a)}, b.path.plane_normal = {0, -1, 0};
  b.path.radius = 0.02, b.path.speed = u;
  b.rod_radius = 0.003, b.half_width = 0.05;
  b.n_rods = static_cast<int>(b.path.length() / 0.015);
  System s = ball_and_wall(b, 0.3, 0.5);
  s.domain = {{-1, -1, -1}, {3, 1, 2}, {false, false, false}};
  // Rod k sits at arc length k * pitch; put the ball into the gap between rods 10 and 11, at its
  // rest height sqrt((R + r)^2 - (pitch / 2)^2) above the pitch line (+0.1 mm), moving with the
  // belt. (Dropped at rest onto an inclined belt, a ball can instead keep hopping over the rods:
  // the trailing rod kicks it forward and up, gravity slows it down, the next rod kicks it again.)
  const double h = b.path.length() / b.n_rods;
  const Vec3 t{std::cos(a), 0, std::sin(a)}, up{-std::sin(a), 0, std::cos(a)};
  const double rest = std::sqrt(std::pow(R + b.rod_radius, 2) - 0.25 * h * h);
  const Vec3 x0 = (10.5 * h) * t + (b.path.radius + rest + 1e-4) * up;
  s.sphere(1, 0, R, x0, u * t);
  auto solver = s.build();
  for (int k = 0; k < 60000; ++k)
    solver->step();
  EXPECT_EQ(solver->stats().wall_contacts, 2) << "nested between two rods";
  const Vec3 v = solver->particles().v[0];
  EXPECT_NEAR(dot(v, t) / u, 1.0, 0.01) << "carried at the belt speed (1 %)";
  EXPECT_NEAR(dot(v, up), 0.0, 0.01 * u);
  const Vec3 moved = solver->particles().x[0] - x0;
  EXPECT_NEAR(dot(moved, t) / (u * solver->time()), 1.0, 0.05) << "travelled with the belt (5 %)";
}

// The force loop of a bounded wall visits only the spheres found near its bounding box at the
// last neighbour rebuild (Wall::set_sphere_candidates). Invariant: no sphere falling onto a
// finite plate passes through it, although with a 20 mm skin every sphere starts far outside the
// plate's candidate reach and arrives between rebuilds; spheres beside the plate fall past it.
TEST(Walls, BoundedPlateCatchesSpheresArrivingBetweenRebuilds)
{
  const double half = 0.1; // plate [-0.1, 0.1]^2 at z = 0
  System s = ball_and_wall(PlateGeometry{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, half, half}, 0.5, 0.3);
  s.params.skin = 0.02;
  std::vector<bool> above; // per gid - 1: over the plate's footprint (clear of its rim by R)
  GlobalId id = 1;
  for (int ix = -3; ix <= 3; ++ix)
    for (int iy = -3; iy <= 3; ++iy, ++id)
    {
      const double x = 0.025 * ix, y = 0.025 * iy;
      const double z = R + 0.03 + 0.004 * static_cast<double>(id % 11); // arrivals spread out
      s.sphere(id, 0, R, {x, y, z}, {0, 0, -0.5 - 0.1 * static_cast<double>(id % 7)});
      above.push_back(true);
    }
  for (int k = 0; k < 8; ++k, ++id) // beside the plate: must fall past it
  {
    const double a = 2 * pi * k / 8;
    s.sphere(id, 0, R, {(half + 2 * R) * std::cos(a) / std::max(std::abs(std::cos(a)), std::abs(std::sin(a))),
                        (half + 2 * R) * std::sin(a) / std::max(std::abs(std::cos(a)), std::abs(std::sin(a))),
                        R + 0.03}, {0, 0, -1.0});
    above.push_back(false);
  }
  auto solver = s.build();
  const long steps = std::lround(0.2 / s.params.time_step);
  double lowest_over_plate = 1e300;
  for (long k = 0; k < steps; ++k)
  {
    solver->step();
    const ParticleStore& p = solver->particles();
    for (std::size_t i = 0; i < p.n_owned; ++i)
      if (above[static_cast<std::size_t>(p.gid[i] - 1)])
        lowest_over_plate = std::min(lowest_over_plate, p.x[i].z);
  }
  EXPECT_LT(solver->rebuilds(), steps / 10) << "the skin must leave many steps between rebuilds";
  // The Hertz overlap of the fastest impact (1.6 m/s) on this plate is 0.12 R; a sphere that
  // passed through would end 0.2 s x 2 m/s below it.
  EXPECT_GT(lowest_over_plate, 0.7 * R) << "a sphere over the plate went through it";
  const ParticleStore& p = solver->particles();
  int fell_past = 0, on_plate = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
  {
    if (above[static_cast<std::size_t>(p.gid[i] - 1)])
      on_plate += p.x[i].z > 0 ? 1 : 0;
    else
      fell_past += p.x[i].z < -R ? 1 : 0;
  }
  EXPECT_EQ(on_plate, 49);
  EXPECT_EQ(fell_past, 8);
}

namespace
{
/// A rippled 16 x 16-quad sheet over [-0.1, 0.1]^2 (512 triangles) at z = amplitude sin(...).
MeshGeometry rippled_sheet(double amplitude)
{
  MeshGeometry m;
  const int n = 16;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
    {
      const double x = -0.1 + 0.2 * i / n, y = -0.1 + 0.2 * j / n;
      m.body_vertices.push_back({x, y, amplitude * std::sin(40 * x) * std::cos(30 * y)});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
    {
      const int a = j * (n + 1) + i;
      m.triangles.push_back({a, a + 1, a + n + 2});
      m.triangles.push_back({a, a + n + 2, a + n + 1});
    }
  m.vertices = m.body_vertices;
  return m;
}

/// The candidate triangles by definition: those within r + skin of the centre (ascending).
std::vector<std::int32_t> brute_candidates(const MeshGeometry& m, const Vec3& x, double reach)
{
  std::vector<std::int32_t> out;
  for (std::int32_t t = 0; t < static_cast<std::int32_t>(m.triangles.size()); ++t)
    if (m.closest_on_triangle(x, t).distance < reach)
      out.push_back(t);
  return out;
}
} // namespace

TEST(Walls, MeshCandidatesAreTheTrianglesWithinReachAfterAnyMotion)
{
  // The candidate lists (binned grid, box test, bins kept while a moving mesh stays within a
  // margin) against the definition, for every sphere: at the start, after the sheet moved less
  // than the margin (bins kept) and after it moved more (binned again), at rest and driven.
  for (const bool driven : {false, true})
  {
    System s = ball_and_wall(rippled_sheet(0.004), 0.3, 0.3);
    s.params.gravity = {0, 0, 0};
    s.params.skin = 0.002;
    std::uint64_t state = 12345;
    const auto uniform = [&state](double lo, double hi) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (int k = 0; k < 300; ++k)
      s.sphere(k + 1, 0, uniform(0.002, 0.008),
               {uniform(-0.12, 0.12), uniform(-0.12, 0.12), uniform(-0.09, 0.09)});
    auto solver = s.build();
    Wall& wall = solver->walls()[0];
    const auto check = [&](const char* when) {
      const ParticleStore& p = solver->particles();
      ASSERT_EQ(wall.cand_start.size(), p.n_owned + 1) << when;
      for (std::size_t i = 0; i < p.n_owned; ++i)
      {
        const std::vector<std::int32_t> got(wall.cand_tri.begin() + wall.cand_start[i],
                                            wall.cand_tri.begin() + wall.cand_start[i + 1]);
        ASSERT_EQ(got, brute_candidates(wall.mesh(), p.x[i], p.radius[i] + s.params.skin))
            << when << ", sphere " << p.gid[i];
      }
    };
    check("at the start");
    if (!driven)
      continue;
    const std::vector<Vec3> x0 = wall.mesh().body_vertices;
    for (const double shift : {0.003, 0.06, -0.05}) // the margin is one reach, ~0.01 m
    {
      std::vector<Vec3> x = x0, v(x0.size());
      for (std::size_t k = 0; k < x.size(); ++k)
        x[k].z += shift * (1 + x0[k].x * 5), x[k].x += 0.5 * shift; // lifted, tilted, slid
      wall.set_vertices(x, v);
      solver->rebuild_now();
      check(shift == 0.003 ? "after a small motion" : "after a large motion");
    }
  }
}

// Compliant rod belt (RodBeltGeometry::carriers): rods riding on a deformable strap, a mesh
// wall laid under the upper strand by a placement. The carrier is stretched and deflected,
// x = X + (eps X, 0, g X) in the strand's coordinates, and moves with a uniform velocity w_z.
// Theory (Eulerian strand): the strap top at station sigma is at height g sigma / (1 + eps), so
// every rod on the upper strand is displaced by that along z (no axial offset) and moves with
// V + w_z + V g / (1 + eps) (its rate along the moving rod); rods elsewhere stay rigid; a sphere
// resting on a carried rod hands its whole contact force to the carrier.
namespace
{
/// A strap [0, length] x [-0.05, 0.05] m: its top face z = 0 and bottom face z = -0.01 m, ten
/// cells of two triangles each along x; externally driven (its vertices set by the test).
MeshGeometry strap_mesh(double length)
{
  MeshGeometry strap;
  const int nx = 10;
  for (int z = 0; z <= 1; ++z)
    for (int i = 0; i <= nx; ++i)
      for (int j = 0; j <= 1; ++j)
        strap.body_vertices.push_back({length * i / nx, -0.05 + 0.1 * j, -0.01 * z});
  for (int z = 0; z <= 1; ++z)
    for (int i = 0; i < nx; ++i)
    {
      const int a = z * 2 * (nx + 1) + 2 * i, c = a + 2;
      strap.triangles.push_back({a, c, c + 1});
      strap.triangles.push_back({a, c + 1, a + 1});
    }
  strap.externally_driven = true;
  return strap;
}
} // namespace

TEST(Walls, CarriedRodsFollowTheirStrapAndHandItTheirLoads)
{
  const double L = 1.0, V = 0.4, g = 0.01, eps = 0.05, wz = 0.05;
  RodBeltGeometry b;
  b.path.c1 = {0, 0, 0}, b.path.c2 = {L, 0, 0}, b.path.plane_normal = {0, -1, 0};
  b.path.radius = 0.05, b.path.speed = V, b.rod_radius = 0.005, b.half_width = 0.1;
  b.n_rods = 44, b.start_time = 0;
  b.carriers = {1}, b.carrier_reach = 0.02, b.offset_bound = 0.05;
  // Strand: z = radius (upper, "up" = plane_normal x u = +z). Strap top at the rods' bottom; its
  // rest length L / (1 + eps) is stretched to L.
  const MeshGeometry strap = strap_mesh(L / (1 + eps));
  Kinematics placed;
  placed.placed = true;
  placed.placement_c = {0, 0, b.path.radius - b.rod_radius}; // identity rotation
  System s = ball_and_wall(b, 0.3, 0.5);
  s.walls.emplace_back("strap", strap, 1, placed);
  s.walls.back().collides = false;
  s.domain = {{-1, -1, -1}, {2, 1, 1}, {false, false, false}};
  // A ball pressed 0.1 mm onto carried rod 8.
  Vec3 c8, t8;
  b.path.at(8 * b.pitch(), c8, t8);
  s.sphere(1, 0, R, c8 + Vec3{0, 0, g * c8.x / (1 + eps) + b.rod_radius + R - 1e-4});
  auto solver = s.build();
  Wall& carrier = solver->walls()[1];
  std::vector<Vec3> x, v;
  for (const Vec3& X : carrier.mesh().body_vertices)
  {
    const Vec3 rest = carrier.pose().to_world(X);
    x.push_back(rest + Vec3{eps * rest.x, 0, g * rest.x});
    v.push_back({0, 0, wz});
  }
  carrier.set_vertices(x, v);
  carrier.record_mesh_hits = true;
  solver->setup();
  const auto& belt = std::get<RodBeltGeometry>(solver->walls()[0].geometry());
  const ChainPath::Frame f = belt.path.frame();
  int carried = 0;
  for (int k = 0; k < belt.n_rods; ++k)
  {
    Vec3 c, t;
    belt.path.at(f, belt.path.phase + belt.offset + k * belt.pitch(), c, t);
    const bool over = c.z > 0 && t.x == 1.0; // the upper strand
    Vec3 cc, vc, om;
    belt.rod_state(k, cc, vc, om);
    if (!over)
    {
      EXPECT_EQ(norm2(cc - c), 0.0) << "rod " << k << " off the strap stays rigid";
      continue;
    }
    ++carried;
    EXPECT_NEAR(cc.z - c.z, g * c.x / (1 + eps), 1e-15) << "rod " << k << ": strap height";
    EXPECT_EQ(cc.x, c.x) << "rod " << k << ": no axial offset";
    EXPECT_NEAR(vc.z, wz + V * g / (1 + eps), 1e-14) << "rod " << k << ": rate along the rod";
    EXPECT_NEAR(vc.x, V, 1e-14);
  }
  EXPECT_GT(carried, 15) << "the upper strand's rods";
  const Wall& bw = solver->walls()[0];
  ASSERT_GT(bw.mesh_hits.size(), 0u) << "the ball touches a rod";
  Vec3 handed;
  for (const MeshHit& h : carrier.mesh_hits)
  {
    const auto& tri = carrier.mesh().triangles[h.triangle];
    EXPECT_EQ(carrier.mesh().body_vertices[tri[0]].z, 0.0) << "handed to the top face";
    handed += h.force;
  }
  for (int d = 0; d < 3; ++d)
    EXPECT_NEAR(handed[d], bw.force[d], 1e-12 * (1 + std::abs(bw.force[d])))
        << "the carrier receives the rods' load";
  EXPECT_LT(handed.z, 0.0) << "the ball presses the strap down";
}

TEST(Walls, CarriedRodDisplacedBeyondItsBoundIsAnError)
{
  RodBeltGeometry b;
  b.path.c1 = {0, 0, 0}, b.path.c2 = {1, 0, 0}, b.path.plane_normal = {0, -1, 0};
  b.path.radius = 0.05, b.rod_radius = 0.005, b.half_width = 0.1, b.n_rods = 20;
  b.carriers = {1}, b.carrier_reach = 0.02, b.offset_bound = 0.01;
  MeshGeometry strap;
  strap.body_vertices = {{0, -0.05, 0.045}, {1, -0.05, 0.045}, {1, 0.05, 0.045}, {0, 0.05, 0.045}};
  strap.triangles = {{0, 1, 2}, {0, 2, 3}};
  strap.externally_driven = true;
  System s = ball_and_wall(b, 0.3, 0.5);
  s.walls.emplace_back("strap", strap, 1, Kinematics{});
  s.walls.back().collides = false;
  s.domain = {{-1, -1, -1}, {2, 1, 1}, {false, false, false}};
  s.sphere(1, 0, R, {0.5, 0, 0.5});
  auto solver = s.build();
  Wall& carrier = solver->walls()[1];
  std::vector<Vec3> x = carrier.mesh().body_vertices, v(x.size());
  for (Vec3& p : x)
    p.z -= 0.02; // sagged by 20 mm > the 10 mm bound
  carrier.set_vertices(x, v);
  EXPECT_THROW(solver->setup(), std::runtime_error);
}
