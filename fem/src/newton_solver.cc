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
  prm.declare_entry("Tangent update contraction", "0.25", Double(0.0, 1.0),
                    "Replicated (direct) solver of a coupled part: the factorised tangent is "
                    "reused while each correction reduces ||R|| by at least this factor, else "
                    "refactorised; 0 = full Newton [-], [0, 1]");
  prm.leave_subsection();
}

void NewtonParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Nonlinear solver");
  max_iterations = prm.get_integer("Max iterations");
  residual_tolerance = prm.get_double("Residual tolerance");
  increment_tolerance = prm.get_double("Increment tolerance");
  load_steps = prm.get_integer("Load steps");
  tangent_update_contraction = prm.get_double("Tangent update contraction");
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
