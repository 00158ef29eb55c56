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
  prm.leave_subsection();
}

void PartSolverParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Coupled part");
  const std::string s = prm.get("Solver");
  solver = s == "modal" ? PartSolver::modal : s == "iterative" ? PartSolver::iterative : PartSolver::direct;
  modes = prm.get_integer("Modes");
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
