#pragma once
// Dirichlet data of a coupled part as affine displacement fields u(X) = G X + h, one per
// Dirichlet boundary id. Every condition of a part is of this form:
//   clamped:                 G = 0,      h = 0;
//   prescribed displacement: G = 0,      h = r(t) u_p          (ramp r, boundary_conditions.h);
//   hub rotation:            G = R - I,  h = c - R c           (x = R (X - c) + c);
//   rigid motion (FemPartOptions::boundary_motion) composed with the clamped and prescribed
//   conditions above (G_p, h_p; hub boundaries count as clamped: the rigid motion replaces the
//   part file's own hub motion):
//                            G = R (I + G_p) - I,  h = p + T - R (p - h_p)
//                            (x = R (X + u_p - p) + p + T; clamped ids: the rigid motion alone),
// and the Q_p interpolation of an affine field is exact, so evaluating it at the nodes is the
// same as deal.II's interpolate_boundary_values. With the linear model a finite rotation is not
// strain-free (its linearised strain is sym(R) - I = (cos(theta) - 1)(I - a a^T)): large rotations
// need the neo-Hookean model.
#include "coupling/fem_part.h"

#include "fem/boundary_conditions.h"

#include <deal.II/base/function.h>
#include <deal.II/base/tensor.h>

#include <map>

namespace tuberflow::coupling::fem_side
{
struct AffineDisplacement
{
  dealii::Tensor<2, 3> G; ///< [-]
  dealii::Tensor<1, 3> h; ///< [m]
  dealii::Tensor<1, 3> at(const dealii::Point<3>& X) const { return G * X + h; }
};
using DirichletMaps = std::map<dealii::types::boundary_id, AffineDisplacement>;

/// The part file's own conditions at time t.
DirichletMaps part_dirichlet_maps(const fem::BoundaryParameters& bc, double t);
/// Every Dirichlet boundary of `bc` with its own condition at time t, scaled by part_scale (the
/// load steps of a static start), carried by the rigid motion.
DirichletMaps rigid_motion_maps(const fem::BoundaryParameters& bc, const RigidMotion& motion,
                                double t, double part_scale = 1.0);

/// The displacement x - X and velocity of a rigid motion at a reference point X.
dealii::Tensor<1, 3> rigid_displacement(const RigidMotion& motion, const dealii::Point<3>& X);
dealii::Tensor<1, 3> rigid_velocity(const RigidMotion& motion, const dealii::Point<3>& X);

/// The field X -> component of u (displacement: false) or v (velocity: true) of a rigid motion,
/// for VectorTools::interpolate (initial state of a part whose clamp moves).
class RigidMotionField : public dealii::Function<3>
{
public:
  RigidMotionField(const RigidMotion& motion, bool velocity)
    : dealii::Function<3>(3), motion_(motion), velocity_(velocity)
  {
  }
  double value(const dealii::Point<3>& X, unsigned int component) const override
  {
    return (velocity_ ? rigid_velocity(motion_, X) : rigid_displacement(motion_, X))[component];
  }

private:
  RigidMotion motion_;
  bool velocity_;
};

/// An affine displacement as a deal.II function (interpolate_boundary_values).
class AffineField : public dealii::Function<3>
{
public:
  explicit AffineField(const AffineDisplacement& map) : dealii::Function<3>(3), map_(map) {}
  double value(const dealii::Point<3>& X, unsigned int component) const override
  {
    return map_.at(X)[component];
  }

private:
  AffineDisplacement map_;
};
} // namespace tuberflow::coupling::fem_side
