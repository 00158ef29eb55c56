#pragma once
// How a coupled part (the DEM-FEM coupling's FEM side, coupling/src/fem_part_*.cc) advances in
// time: subsection "Coupled part" of a part file. `tuberflow fem` ignores it (it always uses the
// distributed CG + AMG solver of "Linear solver").
//   direct    - the replicated serial model (replicated_solver.h): the whole part on every rank,
//               operators factorised once by a sparse Cholesky; bitwise identical on any number
//               of ranks; for parts up to ~1e5 dofs (memory of the factor);
//   modal     - the linear model reduced to the static responses to the Dirichlet data and the
//               first `Modes` eigenmodes of the clamped part (modal_model.h); linear model only;
//   iterative - the distributed model (elastic_solver.h) with CG + AMG: for large parts; results
//               depend on the rank count within the CG tolerance.
#include <deal.II/base/parameter_handler.h>

#include <string>

namespace tuberflow::fem
{
enum class PartSolver
{
  direct,
  modal,
  iterative
};

struct PartSolverParameters
{
  PartSolver solver = PartSolver::direct;
  unsigned int modes = 20; ///< k, eigenmodes of the modal model [-]
  /// Dynamics = linearised: a neo-Hookean part started from its static solution moves by the
  /// linearisation about that prestressed state (ReplicatedElasticSolver::linearise_about);
  /// Solver = direct only, Dirichlet data constant in time.
  bool linearised = false;
  /// Dynamics = linearised: the expansion point moves to the current state when a displacement
  /// component has changed by more than this since the last one [m]; 0 = never (the static
  /// state for the whole run).
  double relinearisation_distance = 0.0;

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads subsection "Coupled part".
  void parse_parameters(dealii::ParameterHandler& prm);
  std::string solver_name() const;
};
} // namespace tuberflow::fem
