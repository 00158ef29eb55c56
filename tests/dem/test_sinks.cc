// DEM sinks (SolverParameters::sinks): free spheres whose centre is inside a sink (an intersection
// of half-spaces) leave the run at the next neighbour-list rebuild, counted per sink, and trigger
// no rebuild themselves. Spheres in free flight (no contacts, gravity only), so that which sphere
// is where follows from x(t) = x0 + v0 t + g t^2 / 2 (label verification; the same tests at 1, 2
// and 3 ranks, and bitwise-identical final states on 1, 2 and 3 ranks, under mpirun -np 3).
#include "test_util.h"

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <vector>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

namespace
{
using Sink = std::vector<SolverParameters::HalfSpace>;
constexpr double R = 5e-3;        ///< [m]
constexpr double g = 9.81;        ///< [m/s^2]
constexpr double dt = 1e-4;       ///< [s]
constexpr double z_sink = -0.1;   ///< sink 0: z < z_sink and x < 0 ("fallen through") [m]
constexpr double x_sink = 0.3;    ///< sink 1: x > x_sink ("passed the end") [m]
constexpr int n_spheres = 64;
constexpr double lane = 0.014;    ///< each sphere flies in its own y lane (> 2 R): no contacts [m]

bool in_sink(const Sink& s, const Vec3& x) // the test's own evaluation of the region
{
  for (const auto& h : s)
    if (!(dot(x - h.point, h.normal) < 0))
      return false;
  return true;
}

struct Start
{
  Vec3 x, v;
};
std::vector<Start> starts()
{
  std::vector<Start> out;
  for (int k = 0; k < n_spheres; ++k)
  {
    const double x = -0.3 + 0.55 * (k % 8) / 7.0, z = 0.2 + 0.1 * ((k * 5) % 8) / 7.0;
    const double vx = 0.5 * (k % 3); // 0, 0.5, 1 m/s
    out.push_back({{x, -0.45 + lane * k, z}, {vx, 0, 0}});
  }
  return out;
}

System falling(MPI_Comm comm)
{
  (void)comm;
  System s;
  s.params.gravity = {0, 0, -g};
  const int m = s.material("soil", 1e7, 0.3, 1500);
  s.interaction(m, m, 0.5, 0.3);
  s.params.time_step = dt;
  s.params.skin = 2e-3; // rebuilds every ~1 mm of the fastest free sphere
  s.params.sinks = {Sink{{{0, 0, z_sink}, {0, 0, 1}}, {{0, 0, 0}, {1, 0, 0}}},
                    Sink{{{x_sink, 0, 0}, {-1, 0, 0}}}};
  s.domain = {{-1, -0.5, -1}, {1, 0.5, 1}, {false, false, false}};
  const auto st = starts();
  for (int k = 0; k < n_spheres; ++k)
    s.sphere(k + 1, m, R, st[k].x, st[k].v);
  return s;
}

/// Records the time of every rebuild after setup().
struct RebuildLog : StepObserver
{
  std::int64_t last = -1;
  std::vector<double> times;
  void after_forces(DemSolver& s) override // first called at the end of setup()
  {
    if (last < 0)
      last = s.rebuilds();
  }
  void end_of_step(DemSolver& s) override
  {
    if (s.rebuilds() != last)
      times.push_back(s.time()), last = s.rebuilds();
  }
};

struct Final
{
  std::vector<long long> gid;
  std::vector<double> xv; ///< x, v per sphere (gid order)
  std::vector<std::int64_t> sunk;
  double mass = 0;
  long long rebuilds = 0;
};

/// Collective: the run to t_end and its final state gathered (gid order) on rank 0 of comm.
Final run(MPI_Comm comm, double t_end, std::vector<double>* rebuild_times = nullptr)
{
  System sys = falling(comm);
  RebuildLog log;
  sys.observers.push_back(&log);
  auto s = sys.build(comm);
  while (s->time() < t_end - 0.5 * dt)
    s->step();
  const ParticleStore& p = s->particles();
  std::vector<double> mine;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    mine.insert(mine.end(), {double(p.gid[i]), p.mass[i], p.x[i].x, p.x[i].y, p.x[i].z, p.v[i].x,
                             p.v[i].y, p.v[i].z});
  int n_ranks = 1, rank = 0;
  MPI_Comm_size(comm, &n_ranks), MPI_Comm_rank(comm, &rank);
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(n_ranks), offsets(n_ranks, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  for (int r = 1; r < n_ranks; ++r)
    offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double> all(rank == 0 ? offsets.back() + counts.back() : 0);
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, comm);
  Final f;
  f.sunk = s->sunk();
  f.rebuilds = s->rebuilds();
  std::map<long long, std::vector<double>> by_gid;
  for (std::size_t k = 0; k + 8 <= all.size(); k += 8)
    by_gid[static_cast<long long>(all[k])] = {all.begin() + k + 2, all.begin() + k + 8}, f.mass += all[k + 1];
  for (auto& [id, xv] : by_gid)
    f.gid.push_back(id), f.xv.insert(f.xv.end(), xv.begin(), xv.end());
  if (rebuild_times)
    *rebuild_times = log.times;
  return f;
}

int world_rank()
{
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}
} // namespace

TEST(SinkVerification, SpheresInASinkLeaveAtTheNextRebuildCountedPerSink)
{
  // Which spheres are removed and where follows from their free flight: a sphere leaves at the
  // first rebuild at whose time t_i its analytic position x(t_i) is inside a sink, and counts in
  // that sink (spheres moving along +x can also cross sink 0, x < 0, and leave it again before a
  // rebuild); all of those, and only those, must be gone; no mass is lost otherwise.
  constexpr double t_end = 0.35; // [s] the fall from z <= 0.3 m to z_sink takes >= 0.25 s
  std::vector<double> times;
  const Final f = run(MPI_COMM_WORLD, t_end, &times);
  if (world_rank() != 0)
    return;
  ASSERT_GE(times.size(), 10u);
  const System sys = falling(MPI_COMM_WORLD);
  const auto st = starts();
  std::vector<std::int64_t> expected(2, 0);
  std::vector<long long> remaining;
  double initial_mass = 0, removed_mass = 0;
  for (int k = 0; k < n_spheres; ++k)
  {
    const double m = sys.particles.mass[k];
    initial_mass += m;
    int sink = -1;
    for (std::size_t i = 0; i < times.size() && sink < 0; ++i)
    {
      const double t = times[i];
      const Vec3 x = st[k].x + t * st[k].v + (0.5 * t * t) * Vec3{0, 0, -g};
      // Well posed: no sphere within rounding of a sink face at a rebuild.
      ASSERT_GT(std::min(std::abs(x.z - z_sink), std::min(std::abs(x.x), std::abs(x.x - x_sink))), 1e-9);
      for (int q = 0; q < 2 && sink < 0; ++q)
        if (in_sink(sys.params.sinks[q], x))
          sink = q;
    }
    if (sink >= 0)
      ++expected[sink], removed_mass += m;
    else
      remaining.push_back(k + 1);
  }
  EXPECT_EQ(f.sunk, expected) << "removed per sink = spheres in it at a rebuild";
  EXPECT_GT(expected[0], 5);
  EXPECT_GT(expected[1], 5);
  EXPECT_FALSE(remaining.empty());
  EXPECT_EQ(f.gid, remaining) << "exactly the others remain";
  EXPECT_NEAR(f.mass + removed_mass, initial_mass, 1e-12 * initial_mass);
  // The remaining spheres are where free flight puts them (no sphere was disturbed).
  for (std::size_t i = 0; i < f.gid.size(); ++i)
  {
    const Start& s0 = st[f.gid[i] - 1];
    EXPECT_NEAR(f.xv[6 * i + 2], s0.x.z - 0.5 * g * t_end * t_end, 1e-9);
    EXPECT_NEAR(f.xv[6 * i + 0], s0.x.x + s0.v.x * t_end, 1e-9);
  }
}

namespace
{
void sunk_sphere_waits_for_a_rebuild(const std::array<bool, 3>& periodic)
{
  System s;
  const int m = s.material("soil", 1e7, 0.3, 1500);
  s.interaction(m, m, 0.5, 0.3);
  s.params.time_step = dt;
  s.params.skin = 2e-3;
  s.params.sinks = {Sink{{{x_sink, 0, 0}, {-1, 0, 0}}}};
  s.domain = {{-1, -0.5, -1}, {1, 0.5, 1}, periodic};
  s.sphere(1, m, R, {x_sink - 5e-4, 0, 0}, {1, 0, 0});
  s.sphere(2, m, R, {-0.5, 0, 0});
  auto solver = s.build();
  const std::int64_t r0 = solver->rebuilds();
  for (int k = 0; k < 1000; ++k) // 0.1 s: A travels 100 mm
    solver->step();
  auto count = [&]
  {
    long long n = static_cast<long long>(solver->particles().n_owned), total = 0;
    MPI_Allreduce(&n, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    return total;
  };
  EXPECT_EQ(solver->rebuilds(), r0) << "a sunk sphere triggers no rebuild";
  EXPECT_EQ(count(), 2);
  EXPECT_EQ(solver->sunk()[0], 0);
  for (std::size_t i = 0; i < solver->particles().n_owned; ++i)
    if (solver->particles().gid[i] == 2)
      solver->particles().v[i] = {1, 0, 0};
  for (int k = 0; k < 20; ++k) // B moves 2 mm: at least one rebuild
    solver->step();
  EXPECT_GT(solver->rebuilds(), r0);
  EXPECT_EQ(solver->sunk()[0], 1);
  EXPECT_EQ(count(), 1);
  EXPECT_EQ(solver->dropped(), 1);
}
} // namespace

TEST(SinkVerification, ASunkSphereTriggersNoRebuildAndLeavesAtTheNext)
{
  // Without gravity: A moves into sink 1 (x > x_sink) within 0.5 mm (< skin/2) of its start and
  // then 100 mm on: no rebuild, A stays. Then B is set moving: its first skin/2 triggers a
  // rebuild, which removes A. In a closed box, and in one periodic in x and y (A leaves through
  // z, not through a periodic face back into the box).
  sunk_sphere_waits_for_a_rebuild({false, false, false});
  sunk_sphere_waits_for_a_rebuild({true, true, false});
}

TEST(SinkVerification, SinksNeedANonPeriodicDirectionAndHalfSpaces)
{
  for (int bad = 0; bad < 3; ++bad)
  {
    System s;
    const int m = s.material("soil", 1e7, 0.3, 1500);
    s.interaction(m, m, 0.5, 0.3);
    s.params.time_step = dt;
    s.params.sinks = {Sink{{{0, 0, 0}, {0, 0, 1}}}};
    if (bad == 0)
      s.domain.periodic = {true, true, true};
    else if (bad == 1)
      s.params.sinks.push_back(Sink{});
    else
      s.params.sinks[0][0].normal = {0, 0, 0};
    s.sphere(1, m, R, {0.5, 0, 0.5});
    EXPECT_THROW(s.build(), std::invalid_argument) << "case " << bad;
  }
}

TEST(SinkVerification, BitwiseIdenticalOnOneTwoAndThreeRanks)
{
  // The falling case on 1, 2 and 3 of the world's ranks (all that exist): the same spheres
  // removed per sink and bitwise-identical final positions and velocities.
  int world = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &world);
  std::vector<Final> results;
  for (int n = 1; n <= std::min(world, 3); ++n)
  {
    MPI_Comm comm;
    MPI_Comm_split(MPI_COMM_WORLD, world_rank() < n ? 0 : MPI_UNDEFINED, world_rank(), &comm);
    if (comm != MPI_COMM_NULL)
    {
      results.push_back(run(comm, 0.3));
      MPI_Comm_free(&comm);
    }
  }
  if (world_rank() != 0)
    return;
  ASSERT_FALSE(results.empty());
  for (std::size_t k = 1; k < results.size(); ++k)
  {
    EXPECT_EQ(results[k].sunk, results[0].sunk) << k + 1 << " ranks";
    EXPECT_EQ(results[k].rebuilds, results[0].rebuilds) << k + 1 << " ranks";
    ASSERT_EQ(results[k].gid, results[0].gid) << k + 1 << " ranks";
    EXPECT_EQ(0, std::memcmp(results[k].xv.data(), results[0].xv.data(), results[0].xv.size() * sizeof(double)))
        << k + 1 << " ranks: final states differ";
  }
  EXPECT_GT(results[0].sunk[0] + results[0].sunk[1], 0);
}
