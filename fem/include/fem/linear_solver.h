#pragma once
// Parameters of the linear solver: conjugate gradients preconditioned by hypre BoomerAMG.
#include <deal.II/base/parameter_handler.h>

namespace tuberflow::fem
{
enum class PreconditionerType
{
  boomer_amg, ///< hypre BoomerAMG (classical AMG; nodal coarsening + rigid-body interpolation)
  gamg        ///< PETSc GAMG (smoothed aggregation with the rigid-body near-null space)
};

struct LinearSolverParameters
{
  PreconditionerType preconditioner = PreconditionerType::boomer_amg;
  double relative_tolerance = 1.0e-10; ///< ||r|| <= tol ||b|| [-]
  unsigned int max_iterations = 2000;  ///< CG iteration limit [-]
  /// BoomerAMG strength threshold [-]; 0.25 suits 2D Laplace, ~0.5 is recommended for 3D
  /// elasticity (hypre manual). The rigid-body modes are attached to the matrix as PETSc
  /// near-null space (used by BoomerAMG's vector interpolation and by GAMG).
  double amg_strong_threshold = 0.5;
  /// GAMG aggregation drop threshold [-] (PETSc -pc_gamg_threshold). Measured on the steel/rubber
  /// pintle belt: 0 -> 1068 CG iterations, 0.02 -> 194, 0.1 -> 100, 0.2 -> 352.
  double gamg_threshold = 0.1;

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads subsection "Linear solver".
  void parse_parameters(dealii::ParameterHandler& prm);
};

/// Outcome of one linear solve, or of a Newton solve (then summed over its corrections).
struct SolveStatistics
{
  unsigned int iterations = 0;        ///< CG iterations [-]
  double residual = 0.0;              ///< last CG residual [N]
  unsigned int newton_iterations = 0; ///< Newton corrections, 0 for a linear solve [-]
};
} // namespace tuberflow::fem
