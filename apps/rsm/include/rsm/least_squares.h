#pragma once
// Ordinary least squares by a column-pivoted Householder QR of the model matrix X (never the
// normal equations, whose condition number is the square of X's).
#include <Eigen/Dense>

namespace tuberflow::apps::rsm
{
struct LeastSquaresFit
{
  Eigen::VectorXd coefficients; ///< b minimising |X b - y|
  Eigen::VectorXd fitted;       ///< X b
  Eigen::VectorXd residuals;    ///< y - X b
  Eigen::VectorXd leverage;     ///< h_ii, the diagonal of the hat matrix X (X'X)^-1 X' = Q1 Q1'
  Eigen::MatrixXd xtx_inverse;  ///< (X'X)^-1 = P R^-1 R^-T P' (coefficient covariance / sigma^2)
  double sse = 0;               ///< residual sum of squares
};

/// Throws std::invalid_argument when X has fewer rows than columns or is rank deficient (a pivot
/// of R below 1e-10 times the largest): the data do not determine the model.
LeastSquaresFit least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);
} // namespace tuberflow::apps::rsm
