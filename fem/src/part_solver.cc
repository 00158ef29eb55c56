#include "fem/part_solver.h"

namespace tuberflow::fem
{
void PartSolverParameters::declare_parameters(dealii::ParameterHandler& prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Coupled part");
  prm.declare_entry("Solver", "direct", Selection("direct|modal|iterative"),
                    "Time stepping of a coupled part (ignored by `tuberflow fem`): direct = "
                    "replicated model, sparse Cholesky factorised once (rank-independent, up to "
                    "~1e5 dofs); modal = static + eigenmode reduction (linear model only); "
                    "iterative = distributed CG + AMG (large parts)");
  prm.declare_entry("Modes", "20", Integer(1, 1000),
                    "Eigenmodes of the clamped part kept by Solver = modal [-], 1..1000");
  prm.declare_entry("Dynamics", "nonlinear", Selection("nonlinear|linearised"),
                    "nonlinear = the full neo-Hookean model every step (modified Newton); "
                    "linearised = small motions about the static solution of Time/Start from "
                    "static solution: the internal force is expanded to first order about that "
                    "prestressed state (its tangent, geometric stiffness included, factorised "
                    "once), one exact solve per step. Needs Material model/Model = neo-Hookean, "
                    "Solver = direct and Dirichlet data constant in time (no ramp, no hub "
                    "rotation, a clamp that does not move)");
  prm.declare_entry("Relinearisation distance", "0", Double(0.0),
                    "Dynamics = linearised: the expansion point moves to the current state once a "
                    "displacement component has changed by more than this since the last one "
                    "(a piecewise linearisation that follows the prestress as the part sags; "
                    "each move costs a tangent assembly and factorisation) [m], >= 0; 0 = never "
                    "(linearised about the static state for the whole run)");
  prm.leave_subsection();
}

void PartSolverParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Coupled part");
  const std::string s = prm.get("Solver");
  solver = s == "modal" ? PartSolver::modal : s == "iterative" ? PartSolver::iterative : PartSolver::direct;
  modes = prm.get_integer("Modes");
  linearised = prm.get("Dynamics") == "linearised";
  relinearisation_distance = prm.get_double("Relinearisation distance");
  prm.leave_subsection();
}

std::string PartSolverParameters::solver_name() const
{
  switch (solver)
  {
  case PartSolver::direct:
    return "direct";
  case PartSolver::modal:
    return "modal";
  case PartSolver::iterative:
    return "iterative";
  }
  return "";
}
} // namespace tuberflow::fem
