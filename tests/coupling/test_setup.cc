// Unit tests of the coupling's set-up: the surface triangulation (watertight, outward, the face
// coordinates of its vertices), the start-up checks (wall is a mesh and matches the FEM surface,
// no initial overlap), the parameters and their validation, Aitken relaxation, the plugin loader,
// and the two additive dem facilities the coupling uses (mesh hit records, solver copies).
#include "coupling/aitken.h"
#include "coupling/coupling_parameters.h"
#include "coupling/fem_plugin_loader.h"
#include "coupling/surface_wall.h"

#include "coupling_test_util.h"
#include "spring_plate_part.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <random>

using namespace tuberflow;
using namespace tuberflow::coupling;
using namespace tuberflow::coupling::test;

namespace
{
std::string message_of(const std::function<void()>& f)
{
  try
  {
    f();
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "(no std::invalid_argument)";
}
} // namespace

TEST(SurfaceWall, TriangulationIsWatertightOutwardAndKeepsFaceCoordinates)
{
  SpringPlateOptions o;
  o.degree = 2, o.nx = 3, o.ny = 2;
  SpringPlatePart part(o);
  const FemSurface& s = part.surface();
  const SurfaceTriangles t = triangulate(s);
  const std::size_t F = s.n_faces(), p = 2;
  ASSERT_EQ(t.mesh.triangles.size(), 2 * p * p * F);
  EXPECT_EQ(t.mesh.vertices.size(), s.n_nodes()); // vertices are the nodes, shared between faces
  EXPECT_TRUE(t.mesh.externally_driven);
  // Every edge is shared by two triangles, except the boundary of the plate (one): a flat
  // rectangle is a disk, V - E + T = 1.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& tri : t.mesh.triangles)
    for (int k = 0; k < 3; ++k)
    {
      const int a = tri[k], b = tri[(k + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  long boundary = 0;
  for (const auto& [e, count] : edges)
  {
    EXPECT_LE(count, 2);
    boundary += count == 1;
  }
  const long qx = o.nx * 2 + 1, qy = o.ny * 2 + 1;
  EXPECT_EQ(boundary, 2 * (qx - 1) + 2 * (qy - 1));
  EXPECT_EQ(static_cast<long>(t.mesh.vertices.size()) - static_cast<long>(edges.size()) +
                static_cast<long>(t.mesh.triangles.size()),
            1);
  // Orientation: (b - a) x (c - a) along the outward normal dX/dxi x dX/deta = +z.
  for (const auto& tri : t.mesh.triangles)
  {
    const dem::Vec3 n = cross(t.mesh.vertices[tri[1]] - t.mesh.vertices[tri[0]],
                              t.mesh.vertices[tri[2]] - t.mesh.vertices[tri[0]]);
    EXPECT_GT(n.z, 0.0);
  }
  // The (xi, eta) of each vertex reproduce its position through the face's nodes (affine faces).
  for (std::size_t k = 0; k < t.mesh.triangles.size(); ++k)
  {
    const std::int32_t f = t.face[k];
    const auto& X0 = s.reference[s.faces[9 * f]];
    const auto& X8 = s.reference[s.faces[9 * f + 8]];
    for (int v = 0; v < 3; ++v)
    {
      const dem::Vec3& x = t.mesh.vertices[t.mesh.triangles[k][v]];
      EXPECT_NEAR(x.x, X0[0] + t.face_coords[k][2 * v] * (X8[0] - X0[0]), 1e-15);
      EXPECT_NEAR(x.y, X0[1] + t.face_coords[k][2 * v + 1] * (X8[1] - X0[1]), 1e-15);
    }
  }
}

TEST(SurfaceWall, WallMustBeAMeshMatchingTheFemSurface)
{
  SpringPlateOptions o;
  o.degree = 2, o.nx = o.ny = 2;
  SpringPlatePart part(o);
  const SurfaceTriangles t = triangulate(part.surface());
  const double tol = matching_tolerance(part.surface());
  EXPECT_NEAR(tol, matching_tolerance_fraction * std::sqrt(0.2 * 0.2 * 2), 1e-18);
  // The same surface as an STL would give it: vertices permuted, in single precision.
  dem::MeshGeometry m = t.mesh;
  std::vector<std::int32_t> perm(m.vertices.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(5));
  for (std::size_t k = 0; k < perm.size(); ++k)
  {
    const dem::Vec3& v = t.mesh.vertices[k];
    m.vertices[perm[k]] = {static_cast<float>(v.x), static_cast<float>(v.y),
                           static_cast<float>(v.z)};
  }
  m.body_vertices = m.vertices;
  for (auto& tri : m.triangles)
    for (auto& c : tri)
      c = perm[c];
  const dem::Wall stl("belt", m, 0, dem::Kinematics{});
  EXPECT_NO_THROW(check_wall_matches_surface(stl, t, tol, "Coupling/mesh wall"));
  // Moved by 1 mm: no longer the FEM part's surface.
  dem::MeshGeometry moved = m;
  for (auto& v : moved.vertices)
    v.z += 1e-3;
  moved.body_vertices = moved.vertices;
  const std::string msg = message_of(
      [&]
      {
        check_wall_matches_surface(dem::Wall("belt", moved, 0, dem::Kinematics{}), t, tol,
                                   "Coupling/mesh wall");
      });
  EXPECT_NE(msg.find("Coupling/mesh wall = 'belt'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("has no wall vertex within"), std::string::npos) << msg;
  // Not a mesh.
  EXPECT_NE(message_of(
                [&]
                {
                  check_wall_matches_surface(
                      dem::Wall("belt", dem::PlaneGeometry{}, 0, dem::Kinematics{}), t, tol,
                      "Coupling/mesh wall");
                })
                .find("must be a mesh wall"),
            std::string::npos);
  // A different mesh (half the triangles).
  dem::MeshGeometry half = m;
  half.triangles.resize(half.triangles.size() / 2);
  EXPECT_NE(message_of(
                [&]
                {
                  check_wall_matches_surface(dem::Wall("belt", half, 0, dem::Kinematics{}), t, tol,
                                             "Coupling/mesh wall");
                })
                .find("must be the same surface"),
            std::string::npos);
  // The coupled wall keeps the declared name and material and records its contacts.
  const dem::Wall w = make_coupled_wall(stl, t);
  EXPECT_EQ(w.name(), "belt");
  EXPECT_TRUE(w.record_mesh_hits);
  EXPECT_TRUE(w.mesh().externally_driven);
  EXPECT_EQ(w.mesh().triangles, t.mesh.triangles);
}

TEST(SurfaceWall, ParticlesOverlappingTheSurfaceAtTheStartAreAnInputError)
{
  System s;
  const int m = s.material("ball", 1e7, 0.3, 1000);
  const int w = s.material("plate", 1e7, 0.3, 1000);
  s.interaction(m, w, 0.5, 0.3);
  s.params.time_step = 1e-5;
  s.sphere(1, m, 0.01, {0.0, 0.0, 0.02});
  s.sphere(7, m, 0.01, {0.05, 0.0, 0.009}); // 1 mm into the plate z = 0
  SpringPlateOptions o;
  o.time_step = 10 * s.params.time_step;
  SpringPlatePart part(o);
  const std::string msg = message_of([&] { build_coupled(s, part, scheme(10), w); });
  EXPECT_NE(msg.find("Coupling/mesh wall = 'plate'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("particle id 7"), std::string::npos) << msg;
}

TEST(SurfaceWall, FemTimeStepMustBeTheRatioTimesTheDemStep)
{
  System s;
  const int m = s.material("ball", 1e7, 0.3, 1000);
  const int w = s.material("plate", 1e7, 0.3, 1000);
  s.interaction(m, w, 0.5, 0.3);
  s.params.time_step = 1e-5;
  s.sphere(1, m, 0.01, {0.0, 0.0, 0.02});
  SpringPlateOptions o;
  o.time_step = 9 * s.params.time_step;
  SpringPlatePart part(o);
  const std::string msg = message_of([&] { build_coupled(s, part, scheme(10), w); });
  EXPECT_NE(msg.find("Coupling/ratio = 10"), std::string::npos) << msg;
}

// ------------------------------------------------------------------------------------------------
namespace
{
std::map<std::string, std::string> good_entries(const std::string& part)
{
  return {{"mesh wall", "belt"},
          {"part file", part},
          {"boundary ids", "2, 3"},
          {"ratio", "20"},
          {"scheme", "iterated"},
          {"load predictor", "linear"},
          {"Aitken initial factor", "0.25"},
          {"relative tolerance", "1e-5"},
          {"absolute tolerance", "1e-9"},
          {"max iterations", "30"},
          {"output interval", "0.001"}};
}

struct TempFile
{
  std::string name;
  explicit TempFile(std::string n) : name(std::move(n)) { std::ofstream(name) << "# part\n"; }
  ~TempFile() { std::remove(name.c_str()); }
};
} // namespace

TEST(CouplingParameters, ReadsAndValidatesEveryKey)
{
  const TempFile part("coupling_test_part.prm");
  const CouplingParameters p = from_entries(good_entries(part.name), "");
  EXPECT_EQ(p.mesh_wall, "belt");
  EXPECT_EQ(p.boundary_ids, (std::set<int>{2, 3}));
  EXPECT_EQ(p.ratio, 20);
  EXPECT_EQ(p.scheme, Scheme::iterated);
  EXPECT_EQ(p.predictor, Predictor::linear);
  EXPECT_EQ(p.aitken_initial_factor, 0.25);
  EXPECT_EQ(p.relative_tolerance, 1e-5);
  EXPECT_EQ(p.absolute_tolerance, 1e-9);
  EXPECT_EQ(p.max_iterations, 30);
  EXPECT_EQ(p.output_interval, 0.001);
  // Defaults of the numerical controls (the physical keys have none).
  auto minimal = good_entries(part.name);
  for (const char* k : {"scheme", "load predictor", "Aitken initial factor", "relative tolerance",
                        "absolute tolerance", "max iterations", "output interval"})
    minimal.erase(k);
  const CouplingParameters d = from_entries(minimal, "");
  EXPECT_EQ(d.scheme, Scheme::explicit_staggered);
  EXPECT_EQ(d.predictor, Predictor::constant);

  // Each bad value: the message names the key (with its section), the value and the range.
  const std::vector<std::tuple<std::string, std::string, std::string>> bad = {
      {"ratio", "2.5", "Coupling/ratio = '2.5' is not an integer"},
      {"ratio", "0", "Coupling/ratio = 0 is outside the allowed range [1, 100000]"},
      {"ratio", "-3", "Coupling/ratio = -3 is outside the allowed range"},
      {"boundary ids", "1, x", "Coupling/boundary ids = 'x' is not an integer"},
      {"boundary ids", "-1", "Coupling/boundary ids = -1 is outside the allowed range [0, 255]"},
      {"scheme", "implicit",
       "Coupling/scheme = 'implicit' is not one of the allowed values explicit|iterated"},
      {"load predictor", "cubic",
       "Coupling/load predictor = 'cubic' is not one of the allowed values constant|linear"},
      {"Aitken initial factor", "1.5",
       "Coupling/Aitken initial factor = 1.5 is outside the allowed range (0, 1]"},
      {"relative tolerance", "0",
       "Coupling/relative tolerance = 0 is outside the allowed range (0, 1)"},
      {"absolute tolerance", "-1",
       "Coupling/absolute tolerance = -1 is outside the allowed range [0, inf) N"},
      {"max iterations", "0", "Coupling/max iterations = 0 is outside the allowed range [1, 1000]"},
      {"output interval", "-0.1",
       "Coupling/output interval = -0.10000000000000001 is outside the allowed range [0, inf) s"},
      {"part file", "no_such_part.prm", "Coupling/part file = 'no_such_part.prm' : file not found"},
      {"mesh wall", "", "Coupling/mesh wall = '' must name the DEM mesh wall"}};
  for (const auto& [key, value, expected] : bad)
  {
    auto e = good_entries(part.name);
    e[key] = value;
    const std::string msg = message_of([&] { from_entries(e, ""); });
    EXPECT_NE(msg.find(expected), std::string::npos) << key << " = " << value << ": " << msg;
  }
  auto unknown = good_entries(part.name);
  unknown["ration"] = "20";
  EXPECT_NE(message_of([&] { from_entries(unknown, ""); }).find("Coupling/ration: no such key"),
            std::string::npos);
  auto missing = good_entries(part.name);
  missing.erase("ratio");
  EXPECT_NE(message_of([&] { from_entries(missing, ""); }).find("Coupling/ratio is required"),
            std::string::npos);
  // A relative part file is taken relative to the case's directory.
  auto relative = good_entries(part.name);
  EXPECT_NE(
      message_of([&] { from_entries(relative, "/no/such/dir"); }).find("/no/such/dir/" + part.name),
      std::string::npos);
}

TEST(CouplingParameters, TheCoupledWallMustBeANamedMeshWall)
{
  const TempFile part("coupling_test_part2.prm");
  CouplingParameters p = from_entries(good_entries(part.name), "");
  std::vector<dem::Wall> walls;
  walls.emplace_back("floor", dem::PlaneGeometry{}, 0, dem::Kinematics{});
  EXPECT_NE(message_of([&] { validate_against_walls(p, walls); })
                .find("Coupling/mesh wall = 'belt' names no wall of the case (walls: floor)"),
            std::string::npos);
  p.mesh_wall = "floor";
  EXPECT_NE(message_of([&] { validate_against_walls(p, walls); }).find("is not a mesh wall"),
            std::string::npos);
  dem::MeshGeometry m = triangulate(SpringPlatePart(SpringPlateOptions{}).surface()).mesh;
  walls.emplace_back("belt", m, 0, dem::Kinematics{});
  p.mesh_wall = "belt";
  EXPECT_EQ(coupled_wall_index(p, walls), 1u);
}

// ------------------------------------------------------------------------------------------------
TEST(Aitken, SolvesALinearFixedPointProblemThatPlainIterationCannot)
{
  // F = H(F) = A F + b with A = [[-1.5, 0.2], [0.1, -1.2]]: plain iteration diverges (spectral
  // radius > 1). Aitken's factor is a secant estimate along the residual; the iteration must
  // converge to the exact solution (I - A)^-1 b.
  const double A[2][2] = {{-1.5, 0.2}, {0.1, -1.2}}, b[2] = {1.0, -2.0};
  const double det = (1 - A[0][0]) * (1 - A[1][1]) - A[0][1] * A[1][0];
  const double x[2] = {((1 - A[1][1]) * b[0] + A[0][1] * b[1]) / det,
                       (A[1][0] * b[0] + (1 - A[0][0]) * b[1]) / det};
  AitkenRelaxation aitken(0.5);
  std::vector<double> F = {0, 0}, r(2);
  int it = 0;
  for (; it < 50; ++it)
  {
    for (int i = 0; i < 2; ++i)
      r[i] = A[i][0] * F[0] + A[i][1] * F[1] + b[i] - F[i];
    if (std::hypot(r[0], r[1]) < 1e-12)
      break;
    aitken.update(F, r);
  }
  EXPECT_LT(it, 30);
  EXPECT_NEAR(F[0], x[0], 1e-11);
  EXPECT_NEAR(F[1], x[1], 1e-11);
  // A scalar linear problem is solved exactly by the second update (the secant of a line).
  AitkenRelaxation scalar(0.5);
  std::vector<double> s = {0}, rs(1);
  for (int k = 0; k < 2; ++k)
  {
    rs[0] = (-2 * s[0] + 3) - s[0];
    scalar.update(s, rs);
  }
  EXPECT_NEAR(s[0], 1.0, 1e-14);
}

// ------------------------------------------------------------------------------------------------
TEST(FemPluginLoader, CreatesThePartThroughTheCEntryPoint)
{
  const TempFile part("coupling_test_plugin_part.prm");
  {
    std::ofstream(part.name) << "degree 1\nnx 3\nny 2\n";
  }
  FemPartOptions o;
  o.part_file = part.name;
  o.time_step = 2e-4;
  o.coupled_boundary_ids = {0};
  auto fem = load_fem_part(o, MPI_COMM_WORLD, TUBERFLOW_TEST_PLUGIN);
  ASSERT_TRUE(fem);
  EXPECT_EQ(fem->surface().degree, 1);
  EXPECT_EQ(fem->surface().n_faces(), 6u);
  EXPECT_EQ(fem->time_step(), 2e-4);
  // Input errors of the part propagate as std::invalid_argument (exit code 2).
  o.part_file = "no_such_part.prm";
  EXPECT_THROW(load_fem_part(o, MPI_COMM_WORLD, TUBERFLOW_TEST_PLUGIN), std::invalid_argument);
  // A missing plugin is a runtime error naming it.
  try
  {
    load_fem_part(o, MPI_COMM_WORLD, "/no/such/libplugin.so");
    FAIL() << "no exception";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("/no/such/libplugin.so"), std::string::npos);
  }
  EXPECT_NE(default_fem_plugin_path().find("/libtuberflow_fem_plugin.so"), std::string::npos);
}

// ------------------------------------------------------------------------------------------------
namespace
{
/// A small bed falling onto a mesh plate with friction (contacts with the wall and each other).
System falling_bed()
{
  System s;
  const int m = s.material("ball", 1e7, 0.3, 1000);
  const int w = s.material("plate", 1e7, 0.3, 1000);
  s.interaction(m, m, 0.5, 0.4);
  s.interaction(m, w, 0.5, 0.4);
  s.params.gravity = {0, 0, -9.81};
  s.params.time_step = 2e-5;
  s.params.skin = 2e-3;
  s.domain = {{-0.12, -0.12, -0.05}, {0.12, 0.12, 0.3}, {false, false, false}};
  int id = 1;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        s.sphere(id++, m, 0.01,
                 {-0.03 + 0.026 * i + 0.002 * k, -0.03 + 0.026 * j, 0.012 + 0.022 * k},
                 {0.1 * (i - 1), 0, -0.3});
  return s;
}
} // namespace

TEST(DemFacilities, MeshHitRecordsAreTheWallForceContactByContact)
{
  System s = falling_bed();
  SpringPlatePart part(SpringPlateOptions{});
  const SurfaceTriangles t = triangulate(part.surface());
  dem::MeshGeometry m = t.mesh;
  m.externally_driven = false;
  s.walls.emplace_back("plate", m, 1, dem::Kinematics{});
  s.walls.back().record_mesh_hits = true;
  auto solver = s.build();
  std::size_t most = 0, capacity = 0;
  for (int k = 0; k < 2000; ++k)
  {
    solver->step();
    const dem::Wall& w = solver->walls().back();
    dem::Vec3 sum;
    for (const auto& h : w.mesh_hits)
    {
      sum += h.force;
      EXPECT_LT(h.particle, solver->particles().n_owned);
      EXPECT_NEAR(h.bary[0] + h.bary[1] + h.bary[2], 1.0, 1e-12);
    }
    EXPECT_EQ(w.mesh_hits.size(), w.history.size()); // one record per contact
    EXPECT_LE(norm(sum - w.force), 1e-12 * (norm(w.force) + 1e-300)) << "step " << k;
    most = std::max(most, w.mesh_hits.size());
    capacity = std::max(capacity, w.mesh_hits.capacity());
  }
  EXPECT_GT(most, 4u);                                              // the bed did land
  EXPECT_EQ(solver->walls().back().mesh_hits.capacity(), capacity); // storage reused
}

TEST(DemFacilities, ASolverCopyIsItsCompleteStateAndRestoresBitwise)
{
  // Save a state (a copy), run on, restore it into the solver and run the same steps again: the
  // particles are bitwise the same, contact histories included (the bed is resting and sliding on
  // the plate and on each other), and the solver keeps its observer (a copy has none).
  struct Count : dem::StepObserver
  {
    int ends = 0;
    void end_of_step(dem::DemSolver&) override { ++ends; }
  } count;
  System s = falling_bed();
  SpringPlatePart part(SpringPlateOptions{});
  dem::MeshGeometry m = triangulate(part.surface()).mesh;
  m.externally_driven = false;
  s.walls.emplace_back("plate", m, 1, dem::Kinematics{});
  s.observers = {&count};
  auto solver = s.build();
  for (int k = 0; k < 1500; ++k)
    solver->step();
  dem::DemSolver saved(*solver);
  EXPECT_GT(saved.walls().back().history.size(), 0u); // wall contacts are part of the state
  for (int k = 0; k < 1500; ++k)
    solver->step();
  const std::vector<double> reference = gathered_state(*solver);
  EXPECT_EQ(count.ends, 3000);
  *solver = saved;
  EXPECT_EQ(solver->step_count(), 1500);
  for (int k = 0; k < 1500; ++k)
    solver->step();
  EXPECT_EQ(count.ends, 4500); // the restored solver still calls its observer
  EXPECT_TRUE(gathered_state(*solver) == reference);
  for (int k = 0; k < 10; ++k)
    saved.step(); // the copy has no observers
  EXPECT_EQ(count.ends, 4500);
}
