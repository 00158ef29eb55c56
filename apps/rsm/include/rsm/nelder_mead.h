#pragma once
// Nelder–Mead downhill simplex (Nelder & Mead, Comput. J. 7 (1965) 308; the standard coefficients
// 1, 2, 1/2, 1/2 of Lagarias et al., SIAM J. Optim. 9 (1998) 112) restricted to a box: every trial
// point is projected onto [lower, upper]^k before it is evaluated, so the search can settle on a
// face or corner of the box.
#include <Eigen/Dense>

#include <functional>

namespace tuberflow::apps::rsm
{
struct NelderMeadResult
{
  Eigen::VectorXd x; ///< best point found (inside the box)
  double value = 0;  ///< f(x)
  int evaluations = 0;
};

/// Minimises f from x0 with an initial simplex of edge `step`. Stops when the spread of f over the
/// simplex is below f_tolerance and its diameter below x_tolerance, or after max_evaluations.
NelderMeadResult nelder_mead_box(const std::function<double(const Eigen::VectorXd&)>& f,
                                 const Eigen::VectorXd& x0, double step, double lower, double upper,
                                 double f_tolerance = 1e-13, double x_tolerance = 1e-10,
                                 int max_evaluations = 20000);
} // namespace tuberflow::apps::rsm
