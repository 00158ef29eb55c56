#pragma once
// Newton-Raphson for the nonlinear (neo-Hookean) equilibrium: parameters, convergence test,
// statistics and the error raised when it does not converge.
//
// The nonlinear system of a static solve or of one implicit time step is (elastic_solver.h)
//   R(u) = c_M M u + c_D K_0 u + c_int f_int(u) - b = 0,
// solved by  J(u_k) du_k = -R(u_k),  u_{k+1} = u_k + du_k  with the consistent tangent
//   J(u) = c_M M + c_D K_0 + c_int K_T(u),  K_T = d f_int / d u
// (Wriggers 2008, "Nonlinear Finite Element Methods", sec. 5.1; Bonet & Wood 2008, ch. 9). Near
// the solution the error is squared in every iteration (quadratic convergence), so a solve that
// needs many iterations signals a too large load or time step rather than a need for patience.
//
// Convergence after iteration k (both must hold):
//   ||R(u_k)|| <= tol_R * R_ref,  R_ref = max(||b||, max_{j <= k} ||R(u_j)||)   [N, free dofs],
//   ||du_{k-1}|| <= tol_u * ||u_k||                                              [m].
// R_ref is the force scale of the problem: the load (plus the inertia terms in b of a time step)
// or, for a purely displacement-driven problem (b = 0), the largest out-of-balance force met.
// Newton also stops when a correction is at round-off, ||du_{k-1}|| <= 100 eps ||u_k||
// (eps = 2.2e-16): u can no longer change in double precision, so the residual is at its floor.
//
// Damping: if a correction inverts an element (det F <= 0 at a quadrature point), the step is
// halved, u_{k+1} = u_k + s du_k with s = 1/2, 1/4, ... (at most 8 halvings), before the
// iteration is declared failed. The Dirichlet data are imposed in every correction as
// du = u_D - u_k on the Dirichlet dofs (zero once reached), so a damped first correction still
// reaches them. (An energy line search, Matthies & Strang 1979, was tried and dropped: on a
// slender beam under a dead load the energy minimum along the tangent predictor lies at
// s << 1 - the membrane strain of the linear predictor dominates - and it doubled the
// iteration count; the full Newton step corrects that strain in the next iteration.)
#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace tuberflow::fem
{
struct NewtonParameters
{
  unsigned int max_iterations = 20;  ///< Newton corrections per solve / time step [-]
  double residual_tolerance = 1e-8;  ///< tol_R [-]
  double increment_tolerance = 1e-8; ///< tol_u [-]
  /// Static solves apply loads and Dirichlet data in this many equal increments [-].
  unsigned int load_steps = 1;
  /// Load path = displacements first: the prescribed displacements in the first half of the
  /// load steps, then the loads (load_factors()).
  bool displacements_first = false;
  /// Replicated model only (modified Newton, replicated_solver.h): the factorised tangent J is
  /// kept across iterations and time steps while successive corrections contract in its energy
  /// norm, ||du_{k+1}||_J <= theta_max ||du_k||_J (correction_norm()); otherwise it is
  /// reassembled and refactorised at the current iterate. 0 = full Newton (new tangent every
  /// iteration) [-].
  double tangent_update_contraction = 0.25;
  bool verbose = false; ///< ||R||, ||du|| per iteration on rank 0 (set from Output/Verbose)

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads subsection "Nonlinear solver".
  void parse_parameters(dealii::ParameterHandler& prm);

  /// Factors of the prescribed displacements and of the loads in static load step k = 1..n.
  void load_factors(unsigned int k, double& s_dirichlet, double& s_load) const;

  /// The convergence test above.
  bool converged(double residual, double residual_reference, double increment,
                 double solution) const;
};

/// The contraction monitor of modified Newton: the norm of a correction du = -J^-1 R in the
/// energy norm of the kept (symmetric positive definite) tangent J,
///   ||du||_J = sqrt(du^T J du) = sqrt(-du . R)    (free of charge: J du = -R).
/// For a linear problem A x = b the corrections obey du_{k+1} = G du_k with G = I - J^-1 A, and G
/// is self-adjoint in the J inner product: ||du_{k+1}||_J <= rho(G) ||du_k||_J. So a ratio above
/// theta_max proves that the iteration contracts more slowly than theta_max; the Euclidean
/// ||R_{k+1}|| / ||R_k|| proves nothing of the sort (it can exceed rho(G), even 1, while the
/// iteration converges), and judged on it the Paper 1 strap renewed its tangent more than once
/// per step (1,765 factorisations in 1,541 steps of a 3 s rig run; 296 by this monitor).
/// (Deuflhard 2011, Newton Methods for Nonlinear Problems, ch. 2: the affine-conjugate,
/// energy-norm monitors of convex problems; tests/fem/test_newton_monitor.cc.) Dirichlet rows
/// (R = 0 there) do not contribute. [sqrt(N m)]
template <class VectorType>
double correction_norm(const VectorType& du, const VectorType& R)
{
  return std::sqrt(std::abs(du * R));
}

/// History of one Newton solve.
struct NewtonStatistics
{
  unsigned int iterations = 0;         ///< Newton corrections (linear solves) [-]
  std::vector<double> step_lengths;    ///< s of each correction (1 = full, < 1 damped) [-]
  unsigned int linear_iterations = 0;  ///< CG iterations, summed over the corrections [-]
  std::vector<double> residual_norms;  ///< ||R(u_k)||, k = 0 .. iterations [N]
  std::vector<double> increment_norms; ///< ||s du_k||, k = 0 .. iterations - 1 [m]
  double residual_reference = 0.0;     ///< R_ref at the end [N]

  /// Records ||R(u_k)|| = `norm` [N] (R_ref grows with the largest) and returns it; a norm that
  /// is not finite throws NewtonError with the residual history and `advice` (what to change).
  double add_residual(double norm, const char* advice);
  /// "r_0, r_1, ..." (3 significant digits), for messages.
  std::string residual_history() const;
};

/// Newton did not converge within Nonlinear solver/Max iterations, or an element was inverted
/// (det F <= 0). Not an input error: exit code 1 in the app.
struct NewtonError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};
} // namespace tuberflow::fem
