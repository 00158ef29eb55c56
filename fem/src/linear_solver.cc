#include "fem/linear_solver.h"

namespace tuberflow::fem
{
void LinearSolverParameters::declare_parameters(dealii::ParameterHandler& prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Linear solver");
  prm.declare_entry("Preconditioner", "boomeramg", Selection("boomeramg|gamg"),
                    "AMG preconditioner of CG: hypre BoomerAMG or PETSc GAMG");
  prm.declare_entry("Relative tolerance", "1e-10", Double(1.0e-16, 1.0),
                    "CG stops when ||r|| <= tol * ||b|| [-]");
  prm.declare_entry("Max iterations", "2000", Integer(1, 100000), "CG iteration limit [-]");
  prm.declare_entry("AMG strong threshold", "0.5", Double(0.0, 1.0),
                    "BoomerAMG strength threshold [-], ~0.5 for 3D elasticity");
  prm.declare_entry("GAMG threshold", "0.1", Double(0.0, 1.0),
                    "PETSc GAMG aggregation drop threshold [-]");
  prm.leave_subsection();
}

void LinearSolverParameters::parse_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Linear solver");
  preconditioner =
    prm.get("Preconditioner") == "gamg" ? PreconditionerType::gamg : PreconditionerType::boomer_amg;
  relative_tolerance = prm.get_double("Relative tolerance");
  max_iterations = prm.get_integer("Max iterations");
  amg_strong_threshold = prm.get_double("AMG strong threshold");
  gamg_threshold = prm.get_double("GAMG threshold");
  prm.leave_subsection();
}
} // namespace tuberflow::fem
