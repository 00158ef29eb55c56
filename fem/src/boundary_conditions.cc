#include "fem/boundary_conditions.h"

#include "fem/input_error.h"

#include <deal.II/base/patterns.h>
#include <deal.II/base/utilities.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tuberflow::fem
{
namespace
{
BoundaryIds parse_ids(const std::string& text)
{
  BoundaryIds ids;
  for (const int i : dealii::Utilities::string_to_int(dealii::Utilities::split_string_list(text)))
    ids.push_back(static_cast<dealii::types::boundary_id>(i));
  return ids;
}

dealii::Tensor<1, 3> parse_vector(const std::string& text)
{
  const auto v = dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(text));
  dealii::Tensor<1, 3> t;
  for (unsigned int d = 0; d < 3; ++d)
    t[d] = v[d];
  return t;
}

const dealii::Patterns::List vector_pattern(dealii::Patterns::Double(), 3, 3);
const dealii::Patterns::List id_pattern(dealii::Patterns::Integer(0, 255), 0, 255);

std::string to_string(const std::set<dealii::types::boundary_id>& ids)
{
  std::ostringstream s;
  s << "{";
  for (auto it = ids.begin(); it != ids.end(); ++it)
    s << (it == ids.begin() ? "" : ", ") << static_cast<unsigned int>(*it);
  s << "}";
  return s.str();
}
} // namespace

double ramp_factor(const double time, const double ramp_time)
{
  return ramp_time > 0.0 ? std::min(time / ramp_time, 1.0) : 1.0;
}

HubRotation::HubRotation(const dealii::Point<3>& axis_point,
                         const dealii::Tensor<1, 3>& axis_direction, const double angular_velocity,
                         const double ramp_time)
  : dealii::Function<3>(3), c_(axis_point), a_(axis_direction / axis_direction.norm()),
    omega_(angular_velocity), ramp_time_(ramp_time)
{
}

double HubRotation::angle(const double t) const
{
  if (ramp_time_ > 0.0 && t < ramp_time_)
    return omega_ * t * t / (2.0 * ramp_time_);
  return omega_ * (t - ramp_time_ / 2.0);
}

dealii::Tensor<2, 3> HubRotation::rotation(const double time) const
{
  // Rodrigues: R = cos(theta) I + sin(theta) [a]_x + (1 - cos(theta)) a (x) a.
  const double theta = angle(time);
  dealii::Tensor<2, 3> R;
  for (unsigned int i = 0; i < 3; ++i)
  {
    dealii::Tensor<1, 3> e;
    e[i] = 1.0;
    const dealii::Tensor<1, 3> Re = e * std::cos(theta) +
                                    dealii::cross_product_3d(a_, e) * std::sin(theta) +
                                    a_ * (a_ * e) * (1.0 - std::cos(theta));
    for (unsigned int j = 0; j < 3; ++j)
      R[j][i] = Re[j];
  }
  return R;
}

void HubRotation::vector_value(const dealii::Point<3>& X, dealii::Vector<double>& values) const
{
  const double theta = angle(get_time());
  const dealii::Tensor<1, 3> x = X - c_;
  // Rodrigues' rotation formula.
  const dealii::Tensor<1, 3> Rx = x * std::cos(theta) + dealii::cross_product_3d(a_, x) * std::sin(theta) +
                                  a_ * (a_ * x) * (1.0 - std::cos(theta));
  for (unsigned int d = 0; d < 3; ++d)
    values[d] = Rx[d] - x[d];
}

double HubRotation::value(const dealii::Point<3>& X, const unsigned int component) const
{
  dealii::Vector<double> v(3);
  vector_value(X, v);
  return v[component];
}

void BoundaryParameters::declare_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Boundary conditions");
  prm.declare_entry("Clamped boundary ids", "0", id_pattern, "Boundary ids with u = 0 [-]");
  prm.declare_entry("Prescribed displacement boundary ids", "", id_pattern,
                    "Boundary ids with u = r(t) * Prescribed displacement [-]");
  prm.declare_entry("Prescribed displacement", "0, 0, 0", vector_pattern,
                    "Displacement of the prescribed boundaries after the ramp [m]");
  prm.declare_entry("Hub boundary ids", "", id_pattern,
                    "Boundary ids that follow the rigid rotation of the hub [-]");
  prm.declare_entry("Hub axis point", "0, 0, 0", vector_pattern, "A point on the hub axis [m]");
  prm.declare_entry("Hub axis direction", "0, 1, 0", vector_pattern,
                    "Direction of the hub axis (normalised) [-]");
  prm.declare_entry("Hub angular velocity", "0", dealii::Patterns::Double(),
                    "Hub angular velocity after the ramp [rad/s]");
  prm.declare_entry("Ramp time", "0", dealii::Patterns::Double(0.0),
                    "Time over which displacement, traction and hub speed ramp up linearly [s]");
  prm.declare_entry("Traction boundary ids", "", id_pattern,
                    "Boundary ids carrying the surface traction [-]");
  prm.declare_entry("Traction", "0, 0, 0", vector_pattern,
                    "Surface traction (force per reference area) after the ramp [Pa]");
  prm.declare_entry("Gravity", "0, 0, 0", vector_pattern, "Gravitational acceleration [m/s^2]");
  prm.leave_subsection();
}

void BoundaryParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Boundary conditions");
  clamped_ids = parse_ids(prm.get("Clamped boundary ids"));
  prescribed_ids = parse_ids(prm.get("Prescribed displacement boundary ids"));
  prescribed_displacement = parse_vector(prm.get("Prescribed displacement"));
  hub_ids = parse_ids(prm.get("Hub boundary ids"));
  hub_axis_point = dealii::Point<3>(parse_vector(prm.get("Hub axis point")));
  hub_axis_direction = parse_vector(prm.get("Hub axis direction"));
  hub_angular_velocity = prm.get_double("Hub angular velocity");
  ramp_time = prm.get_double("Ramp time");
  traction_ids = parse_ids(prm.get("Traction boundary ids"));
  traction = parse_vector(prm.get("Traction"));
  gravity = parse_vector(prm.get("Gravity"));
  prm.leave_subsection();
  require(hub_ids.empty() || hub_axis_direction.norm() > 0.0,
          "Boundary conditions/Hub axis direction", hub_axis_direction, "a non-zero vector");
}

std::set<dealii::types::boundary_id> BoundaryParameters::dirichlet_ids() const
{
  std::set<dealii::types::boundary_id> ids(clamped_ids.begin(), clamped_ids.end());
  ids.insert(prescribed_ids.begin(), prescribed_ids.end());
  ids.insert(hub_ids.begin(), hub_ids.end());
  return ids;
}

void BoundaryParameters::validate(const dealii::Triangulation<3>& triangulation) const
{
  // For a distributed triangulation get_boundary_ids() is the union over all ranks.
  const std::vector<dealii::types::boundary_id> mesh_ids_list = triangulation.get_boundary_ids();
  const std::set<dealii::types::boundary_id> mesh_ids(mesh_ids_list.begin(), mesh_ids_list.end());
  const std::string allowed = "boundary ids of the mesh " + to_string(mesh_ids);
  const auto check = [&](const BoundaryIds& ids, const std::string& key) {
    for (const auto id : ids)
      require(mesh_ids.count(id) > 0, "Boundary conditions/" + key, static_cast<unsigned int>(id),
              allowed);
  };
  check(clamped_ids, "Clamped boundary ids");
  check(prescribed_ids, "Prescribed displacement boundary ids");
  check(hub_ids, "Hub boundary ids");
  check(traction_ids, "Traction boundary ids");
  const std::size_t n_listed = clamped_ids.size() + prescribed_ids.size() + hub_ids.size();
  require(dirichlet_ids().size() == n_listed, "Boundary conditions/Dirichlet boundary ids",
          to_string(dirichlet_ids()), "each boundary id in at most one Dirichlet list");
}

DirichletBoundary::DirichletBoundary(const BoundaryParameters& parameters) : parameters_(parameters)
{
}

HubRotation DirichletBoundary::hub(const double load_factor) const
{
  // theta is proportional to omega: scaling omega scales the angle at every time.
  return HubRotation(parameters_.hub_axis_point, parameters_.hub_axis_direction,
                     load_factor * parameters_.hub_angular_velocity, parameters_.ramp_time);
}

std::map<dealii::types::global_dof_index, double>
DirichletBoundary::values(const dealii::DoFHandler<3>& dof_handler, const double time,
                          const double load_factor) const
{
  std::map<dealii::types::global_dof_index, double> values;
  const dealii::Functions::ZeroFunction<3> zero(3);
  for (const auto id : parameters_.clamped_ids)
    dealii::VectorTools::interpolate_boundary_values(dof_handler, id, zero, values);

  const dealii::Tensor<1, 3> u = load_factor * ramp_factor(time, parameters_.ramp_time) *
                                 parameters_.prescribed_displacement;
  const dealii::Functions::ConstantFunction<3> prescribed(
    std::vector<double>{u[0], u[1], u[2]});
  for (const auto id : parameters_.prescribed_ids)
    dealii::VectorTools::interpolate_boundary_values(dof_handler, id, prescribed, values);

  if (!parameters_.hub_ids.empty())
  {
    HubRotation hub = this->hub(load_factor);
    hub.set_time(time);
    for (const auto id : parameters_.hub_ids)
      dealii::VectorTools::interpolate_boundary_values(dof_handler, id, hub, values);
  }
  return values;
}
} // namespace tuberflow::fem
