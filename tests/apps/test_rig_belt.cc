// The Paper 1 rig's belt slip (Paper1 rig/belt slip, the validation workflow's worked example of
// new physics, apps/validate/README.md): with slip s the rods of the DEM's moving rod belt advance
// at (1 - s) v_B along the upper strand. The test follows one rod through Wall::move_to over a
// time interval and measures the distance it travels; it does not read the speed the geometry
// was given.
#include "machines/paper1_rig/rig_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace tuberflow;
using namespace tuberflow::apps;

namespace
{
/// Speed of the rod that is nearest to the middle of the upper strand at t1, from its positions
/// at t1 and t2 (both on the straight strand) [m/s].
double rod_speed(const Paper1RigSpec& spec, double t1, double t2)
{
  RigWalls rig = rig_walls(spec, 0, 1, 2);
  dem::Wall& belt = rig.walls.front();
  const RigLayout g = rig_layout(spec);
  const dem::Vec3 middle = 0.5 * (g.tail_axis + g.head_axis) + spec.sprocket_radius * g.up;
  const auto& rods = std::get<dem::RodBeltGeometry>(belt.geometry());
  belt.move_to(t1);
  int nearest = 0;
  double best = 1e300;
  dem::Vec3 c, v, w;
  for (int k = 0; k < rods.n_rods; ++k)
  {
    std::get<dem::RodBeltGeometry>(belt.geometry()).rod_state(k, c, v, w);
    if (norm(c - middle) < best)
      best = norm(c - middle), nearest = k;
  }
  dem::Vec3 c1, c2;
  std::get<dem::RodBeltGeometry>(belt.geometry()).rod_state(nearest, c1, v, w);
  belt.move_to(t2);
  std::get<dem::RodBeltGeometry>(belt.geometry()).rod_state(nearest, c2, v, w);
  EXPECT_NEAR(dot(c2 - c1, g.up), 0.0, 1e-9) << "the rod stayed on the straight upper strand";
  return norm(c2 - c1) / (t2 - t1);
}
} // namespace

TEST(Paper1RigBelt, SlipSlowsTheRods)
{
  Paper1RigSpec spec;
  spec.belt_speed = 1.0; // 60 m/min
  const double t1 = spec.start_delay + 0.1, t2 = t1 + 0.2;
  // the straight strand is 1.8 m long; 0.2 s at 1 m/s keeps the middle rod on it
  EXPECT_NEAR(rod_speed(spec, t1, t2), spec.belt_speed, 1e-9 * spec.belt_speed);
  for (double slip : {0.2, 0.3, 0.5})
  {
    spec.belt_slip = slip;
    EXPECT_NEAR(rod_speed(spec, t1, t2), (1 - slip) * spec.belt_speed, 1e-9 * spec.belt_speed)
        << "slip " << slip;
  }
}
