#include "fem/newton_solver.h"

#include <limits>

namespace tuberflow::fem
{
void NewtonParameters::declare_parameters(dealii::ParameterHandler& prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Nonlinear solver");
  prm.declare_entry("Max iterations", "20", Integer(1, 1000),
                    "Newton corrections per static load step or time step [-], 1..1000; more "
                    "are an error (Material model/Model = neo-Hookean only)");
  prm.declare_entry("Residual tolerance", "1e-8", Double(1.0e-15, 1.0),
                    "Converged when ||R|| <= tol * max(||b||, largest ||R|| of the solve) [-]");
  prm.declare_entry("Increment tolerance", "1e-8", Double(1.0e-15, 1.0),
                    "... and when the last Newton correction ||du|| <= tol * ||u|| [-]");
  prm.declare_entry("Load steps", "1", Integer(1, 1000),
                    "Static scheme: loads and prescribed displacements / hub angle are applied "
                    "in this many equal increments, each solved by Newton [-], 1..1000");
  prm.leave_subsection();
}

void NewtonParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Nonlinear solver");
  max_iterations = prm.get_integer("Max iterations");
  residual_tolerance = prm.get_double("Residual tolerance");
  increment_tolerance = prm.get_double("Increment tolerance");
  load_steps = prm.get_integer("Load steps");
  prm.leave_subsection();
}

bool NewtonParameters::converged(const double residual, const double residual_reference,
                                 const double increment, const double solution) const
{
  constexpr double round_off_increment = 100.0 * std::numeric_limits<double>::epsilon();
  return (residual <= residual_tolerance * residual_reference &&
          increment <= increment_tolerance * solution) ||
         increment <= round_off_increment * solution;
}
} // namespace tuberflow::fem
