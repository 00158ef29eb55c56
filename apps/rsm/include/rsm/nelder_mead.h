#pragma once
// Nelder–Mead on the box [lower, upper]^k in the factors' coded units: util/nelder_mead.h (the one
// implementation, shared with apps/validate) with Eigen vectors and one step for every factor.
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
