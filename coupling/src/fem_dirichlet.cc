#include "fem_dirichlet.h"

namespace tuberflow::coupling::fem_side
{
namespace
{
dealii::Tensor<2, 3> rotation_matrix(const RigidMotion& m)
{
  dealii::Tensor<2, 3> R;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      R[i][j] = m.rotation[3 * i + j];
  return R;
}

dealii::Tensor<1, 3> vec(const std::array<double, 3>& a)
{
  return dealii::Tensor<1, 3>({a[0], a[1], a[2]});
}
} // namespace

DirichletMaps part_dirichlet_maps(const fem::BoundaryParameters& bc, const double t)
{
  DirichletMaps maps;
  for (const auto id : bc.clamped_ids)
    maps[id] = AffineDisplacement{};
  for (const auto id : bc.prescribed_ids)
    maps[id] = AffineDisplacement{{}, fem::ramp_factor(t, bc.ramp_time) * bc.prescribed_displacement};
  if (!bc.hub_ids.empty())
  {
    const fem::HubRotation hub(bc.hub_axis_point, bc.hub_axis_direction, bc.hub_angular_velocity,
                               bc.ramp_time);
    const dealii::Tensor<2, 3> R = hub.rotation(t);
    const dealii::Tensor<1, 3> c = hub.axis_point();
    for (const auto id : bc.hub_ids)
      maps[id] = AffineDisplacement{R - dealii::unit_symmetric_tensor<3>(), c - R * c};
  }
  return maps;
}

DirichletMaps rigid_motion_maps(const fem::BoundaryParameters& bc, const RigidMotion& motion,
                                const double t, const double part_scale)
{
  // The part's own condition u_p = G_p X + h_p (scaled by part_scale), then the rigid motion:
  // x = R (X + u_p - p) + p + T, i.e. G = R (I + G_p) - I, h = p + T - R (p - h_p).
  const dealii::Tensor<2, 3> R = rotation_matrix(motion), I = dealii::unit_symmetric_tensor<3>();
  const dealii::Tensor<1, 3> p = vec(motion.pivot), T = vec(motion.translation);
  // The hub rotation is the part file's own motion model, replaced by the rigid motion: its
  // boundaries follow the rigid motion alone (clamped).
  fem::BoundaryParameters own = bc;
  own.clamped_ids.insert(own.clamped_ids.end(), bc.hub_ids.begin(), bc.hub_ids.end());
  own.hub_ids.clear();
  DirichletMaps maps = part_dirichlet_maps(own, t);
  for (auto& [id, map] : maps)
  {
    const AffineDisplacement own{part_scale * map.G, part_scale * map.h};
    map = AffineDisplacement{R * (I + own.G) - I, p + T - R * (p - own.h)};
  }
  return maps;
}

dealii::Tensor<1, 3> rigid_displacement(const RigidMotion& m, const dealii::Point<3>& X)
{
  const dealii::Tensor<1, 3> p = vec(m.pivot);
  return rotation_matrix(m) * (X - p) + p + vec(m.translation) - X;
}

dealii::Tensor<1, 3> rigid_velocity(const RigidMotion& m, const dealii::Point<3>& X)
{
  // v = omega x (x - p - T) + V = omega x R (X - p) + V
  const dealii::Tensor<1, 3> p = vec(m.pivot);
  return dealii::cross_product_3d(vec(m.omega), rotation_matrix(m) * (X - p)) + vec(m.velocity);
}
} // namespace tuberflow::coupling::fem_side
