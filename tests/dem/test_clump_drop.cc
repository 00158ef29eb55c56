// A potato-tuber clump dropped onto a plane (rigid bodies): free fall exactly
// ballistic with its spin conserved, and at rest the floor carries exactly its weight.
#include "test_util.h"

#include "dem/bodies.h"
#include "dem/tuber.h"

#include <cmath>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

TEST(Clump, TuberDropFallsBallisticallyAndComesToRestOnItsWeight)
{
  System s;
  const int m = s.material("potato", 4e6, 0.41, 1080);
  const int w = s.material("steel", 2.1e11, 0.3, 7850);
  s.interaction(m, w, 0.5, 0.4, 0.055);
  s.params.gravity = {0, 0, -9.81};
  s.params.rolling_model = RollingModel::constant_torque;
  s.params.time_step = 2e-5;
  s.params.skin = 0.002;
  s.domain = {{-0.5, -0.5, -0.1}, {0.5, 0.5, 0.5}, {false, false, false}};
  s.walls.emplace_back("floor", PlaneGeometry{{0, 0, 0}, {0, 0, 1}}, w, Kinematics{});
  TuberModel model;
  const ClumpShape t = mean_tuber(model);
  BodyStore bodies;
  const Quaternion q = Quaternion::about(normalized(Vec3{0.2, 1, 0.1}), 0.3);
  const Vec3 X0{0, 0, 0.15}, V0{0.1, 0, 0}, L0{0.0, 1e-4, 2e-5}; // spinning
  bodies.push_back(1, t.mass, t.inertia, X0, V0, q, L0);
  ParticleStore members;
  for (std::size_t k = 0; k < t.offsets.size(); ++k)
  {
    members.push_back_sphere(static_cast<GlobalId>(k + 1), m, t.radii[k], t.mass, X0 + q.rotate(t.offsets[k]), V0, {});
    members.clump.back() = 1;
    members.body_offset.back() = t.offsets[k];
  }
  members.n_owned = members.size();
  auto solver = std::make_unique<DemSolver>(MPI_COMM_WORLD, s.params, s.domain,
                                            MaterialTable(s.materials, [&] {
                                              std::vector<InteractionProperties> ip(4, {0.5, 0.4, 0.055});
                                              return ip;
                                            }(), RestitutionMapping::exact),
                                            s.walls);
  solver->add_clumps(bodies, members);
  solver->setup();
  const BodyStore& b = solver->bodies();
  const Vec3 Lw0 = b.q[0].rotate(b.L[0]);
  // Free flight until the first wall contact.
  double t_free = 0;
  while (solver->stats().wall_contacts == 0)
  {
    solver->step();
    if (solver->stats().wall_contacts != 0)
      break;
    t_free = solver->time();
    ASSERT_NEAR(b.V[0].z, -9.81 * t_free, 1e-12 * (1 + 9.81 * t_free)) << "ballistic";
    ASSERT_NEAR(norm(b.q[0].rotate(b.L[0]) - Lw0) / norm(Lw0), 0.0, 1e-12) << "spin conserved in flight";
  }
  EXPECT_GT(t_free, 0.05);
  EXPECT_NEAR(b.X[0].x, X0.x + V0.x * t_free, 1e-3 * V0.x * t_free + 1e-9);
  // Settle, then the floor carries the weight.
  for (int k = 0; k < 100000; ++k)
    solver->step();
  solver->stats();
  EXPECT_NEAR(solver->walls()[0].total_force.z / (-t.mass * 9.81), 1.0, 1e-3) << "reaction = weight";
  EXPECT_LT(norm(b.V[0]), 1e-3);
  double lowest = 1e9;
  const ParticleStore& p = solver->particles();
  for (std::size_t i = 0; i < p.n_owned; ++i)
    lowest = std::min(lowest, p.x[i].z - p.radius[i]);
  EXPECT_LT(std::abs(lowest), 2e-4) << "it rests on the floor (small overlap)";
}
