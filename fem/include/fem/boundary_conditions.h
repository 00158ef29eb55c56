#pragma once
// Loads and Dirichlet conditions of a part: clamps, prescribed (ramped) displacements, the rigid
// rotation of a hub, surface tractions and gravity.
#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/grid/tria.h>

#include <map>
#include <set>
#include <vector>

namespace tuberflow::fem
{
using BoundaryIds = std::vector<dealii::types::boundary_id>;

/// Linear ramp r(t) = min(t / T_ramp, 1), r = 1 for T_ramp = 0 [-].
double ramp_factor(double time, double ramp_time);

/// Displacement of a rigid rotation about the axis (point c, unit direction a) by the angle
/// theta(t): u(X, t) = R(theta) (X - c) + c - X, with R from Rodrigues' formula
/// R x = x cos(theta) + (a x x) sin(theta) + a (a . x)(1 - cos(theta)).
/// The hub spins up with constant angular acceleration over T_ramp to omega:
/// theta(t) = omega t^2 / (2 T_ramp) for t < T_ramp, omega (t - T_ramp / 2) after.
/// Note: with small-strain elasticity a rigid rotation is strain-free only for small angles
/// (linearised strain of (R - I) X is (cos(theta) - 1) I); use it for small hub swings, or the
/// neo-Hookean model (Material model/Model), in which rotations of any angle are strain-free.
class HubRotation : public dealii::Function<3>
{
public:
  HubRotation(const dealii::Point<3>& axis_point, const dealii::Tensor<1, 3>& axis_direction,
              double angular_velocity, double ramp_time);
  double angle(double time) const;
  /// R(theta(time)) [-].
  dealii::Tensor<2, 3> rotation(double time) const;
  const dealii::Point<3>& axis_point() const { return c_; }
  double value(const dealii::Point<3>& X, unsigned int component) const override;
  void vector_value(const dealii::Point<3>& X, dealii::Vector<double>& values) const override;

private:
  dealii::Point<3> c_;
  dealii::Tensor<1, 3> a_;
  double omega_;
  double ramp_time_;
};

struct BoundaryParameters
{
  BoundaryIds clamped_ids{0};            ///< u = 0
  BoundaryIds prescribed_ids;            ///< u = r(t) u_prescribed
  dealii::Tensor<1, 3> prescribed_displacement; ///< [m]
  BoundaryIds hub_ids;                   ///< u = hub rigid rotation
  dealii::Point<3> hub_axis_point;       ///< [m]
  dealii::Tensor<1, 3> hub_axis_direction; ///< [-], normalised on parse
  double hub_angular_velocity = 0.0;     ///< omega [rad/s]
  double ramp_time = 0.0;                ///< T_ramp [s]
  BoundaryIds traction_ids;              ///< surfaces carrying the traction
  dealii::Tensor<1, 3> traction;         ///< t = r(t) t_0 [Pa], in reference configuration
  dealii::Tensor<1, 3> gravity;          ///< g [m/s^2], body force rho g

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads subsection "Boundary conditions".
  void parse_parameters(dealii::ParameterHandler& prm);
  /// Throws InputError naming the key if a listed id is not a boundary id of the mesh or if a
  /// boundary carries two Dirichlet conditions.
  void validate(const dealii::Triangulation<3>& triangulation) const;
  /// The conditions change with time: a ramp (Ramp time > 0) or a turning hub.
  bool time_dependent() const { return ramp_time > 0.0 || hub_angular_velocity != 0.0; }
  /// All boundary ids with a Dirichlet condition (clamped, prescribed, hub).
  std::set<dealii::types::boundary_id> dirichlet_ids() const;
};

/// The Dirichlet values of all constrained boundaries at a time t, as {dof index: value} for the
/// locally relevant dofs. `load_factor` s in [0, 1] scales the prescribed displacement and the
/// hub angle (u_hub = (R(s theta) - I)(X - c), a rotation at every s): the load steps of a
/// nonlinear static solve.
class DirichletBoundary
{
public:
  explicit DirichletBoundary(const BoundaryParameters& parameters);
  std::set<dealii::types::boundary_id> ids() const { return parameters_.dirichlet_ids(); }
  const BoundaryParameters& parameters() const { return parameters_; }
  /// True if the hub is the only Dirichlet condition (a free blade on a hub).
  bool hub_only() const
  {
    return !parameters_.hub_ids.empty() && parameters_.clamped_ids.empty() &&
           parameters_.prescribed_ids.empty();
  }
  /// The hub rotation with the angle scaled by `load_factor` (see values()).
  HubRotation hub(double load_factor = 1.0) const;
  std::map<dealii::types::global_dof_index, double>
  values(const dealii::DoFHandler<3>& dof_handler, double time, double load_factor = 1.0) const;

private:
  BoundaryParameters parameters_;
};
} // namespace tuberflow::fem
