#include "fem/newton_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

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
  prm.declare_entry("Load path", "proportional", Selection("proportional|displacements first"),
                    "Static solves: proportional = loads and prescribed displacements in equal "
                    "increments together; displacements first = the prescribed displacements in "
                    "the first half of the load steps (no load), then the loads in the second "
                    "half (a pre-tensioned strap or cable, whose tension must exist before its "
                    "weight is put on it; needs Load steps >= 2). The end state is the same for a "
                    "hyperelastic part; the path decides whether Newton gets there.");
  prm.declare_entry("Tangent update contraction", "0.25", Double(0.0, 1.0),
                    "Replicated (direct) solver of a coupled part: the factorised tangent J is "
                    "reused while successive corrections contract in its energy norm, "
                    "||du_{k+1}||_J <= value ||du_k||_J, else refactorised; 0 = full Newton "
                    "[-], [0, 1]");
  prm.leave_subsection();
}

void NewtonParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Nonlinear solver");
  max_iterations = prm.get_integer("Max iterations");
  residual_tolerance = prm.get_double("Residual tolerance");
  increment_tolerance = prm.get_double("Increment tolerance");
  load_steps = prm.get_integer("Load steps");
  displacements_first = prm.get("Load path") == "displacements first";
  if (displacements_first && load_steps < 2)
    throw std::invalid_argument("Nonlinear solver/Load steps = " + std::to_string(load_steps) +
                                ": Load path = displacements first needs at least 2 (allowed "
                                "2..1000)");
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

void NewtonParameters::load_factors(const unsigned int k, double& s_dirichlet, double& s_load) const
{
  const double n = load_steps;
  if (!displacements_first)
  {
    s_dirichlet = s_load = double(k) / n;
    return;
  }
  const unsigned int n_d = load_steps / 2; // >= 1
  s_dirichlet = std::min(1.0, double(k) / n_d);
  s_load = k <= n_d ? 0.0 : double(k - n_d) / (n - n_d);
}
double NewtonStatistics::add_residual(const double norm, const char* advice)
{
  residual_norms.push_back(norm);
  residual_reference = std::max(residual_reference, norm);
  if (!std::isfinite(norm))
    throw NewtonError("fem: Newton residual is not finite (" + residual_history() + "); " + advice);
  return norm;
}

std::string NewtonStatistics::residual_history() const
{
  std::ostringstream s;
  s.precision(3);
  for (std::size_t k = 0; k < residual_norms.size(); ++k)
    s << (k ? ", " : "") << residual_norms[k];
  return s.str();
}
} // namespace tuberflow::fem
