#pragma once
// The one Nelder-Mead downhill simplex (Nelder & Mead, Comput. J. 7 (1965) 308) with the standard
// coefficients (reflection 1, expansion 2, contraction 1/2, shrink 1/2; Lagarias et al., SIAM J.
// Optim. 9 (1998) 112), restricted to a box: every trial point is projected onto [lower, upper]
// before it is evaluated, so the search can settle on a face or corner of the box. Used by the
// desirability optimum of apps/rsm and by the calibration of apps/validate.
//
// Per iteration: order the vertices by f (ties by vertex index), stop when the spread of f is
// within f_tolerance and the simplex size max_i max_j |x_ij - x_best,j| / scale_j within
// size_tolerance (converged), or the size is within collapse_size, or the evaluations are spent;
// otherwise reflect the worst vertex through the centroid c of the others, x_r = c + (c - x_w),
// expand to c + 2 (c - x_w) if x_r is the best so far, accept x_r if it beats the second worst,
// else contract (outside, c + (x_r - c)/2, if x_r beats the worst; inside, c + (x_w - c)/2,
// otherwise) and accept it if it beats both, else shrink every vertex halfway to the best.
#include <functional>
#include <optional>
#include <vector>

namespace tuberflow::util
{
struct NelderMeadOptions
{
  std::vector<double> lower, upper; ///< the box, per coordinate
  /// Edge of the initial simplex per coordinate: x0 + step_j e_j, or x0 - step_j e_j when that
  /// would leave the box at the upper bound.
  std::vector<double> step;
  std::vector<double> scale;  ///< units of the simplex size per coordinate (empty: 1)
  double f_tolerance = 1e-13;
  double size_tolerance = 1e-10;
  double collapse_size = -1; ///< stop (not converged) once the size is at most this (< 0: never)
  int max_evaluations = 20000;
};

struct NelderMeadResult
{
  std::vector<double> x; ///< best vertex (inside the box)
  double value = 0;      ///< f(x)
  int evaluations = 0;   ///< calls of f
  bool converged = false; ///< stopped on the tolerances (not on collapse or the budget)
};

/// Called once per iteration with its number (from 0), the best vertex and its value.
using NelderMeadMonitor = std::function<void(int iteration, const std::vector<double>& best, double f_best)>;

/// Minimises f from x0 (projected into the box). `f0`, if given, is f(x0) (not evaluated again).
NelderMeadResult nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                             const std::vector<double>& x0, const NelderMeadOptions& options,
                             std::optional<double> f0 = std::nullopt, const NelderMeadMonitor& monitor = {});
} // namespace tuberflow::util
