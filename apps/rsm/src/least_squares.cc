#include "rsm/least_squares.h"

#include <stdexcept>
#include <string>

namespace tuberflow::apps::rsm
{
LeastSquaresFit least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y)
{
  const Eigen::Index n = x.rows(), p = x.cols();
  if (y.size() != n)
    throw std::invalid_argument("least_squares: " + std::to_string(n) + " rows but " +
                                std::to_string(y.size()) + " observations");
  if (n < p)
    throw std::invalid_argument("least_squares: " + std::to_string(n) + " runs cannot determine " +
                                std::to_string(p) + " coefficients");
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x.rows(), x.cols());
  qr.setThreshold(1e-10);
  qr.compute(x);
  if (qr.rank() < p)
    throw std::invalid_argument("the runs do not determine the model: the model matrix has rank " +
                                std::to_string(qr.rank()) + " but " + std::to_string(p) +
                                " terms (some terms are confounded in this design)");
  LeastSquaresFit f;
  f.coefficients = qr.solve(y);
  f.fitted = x * f.coefficients;
  f.residuals = y - f.fitted;
  f.sse = f.residuals.squaredNorm();
  const Eigen::MatrixXd q1 = qr.householderQ() * Eigen::MatrixXd::Identity(n, p);
  f.leverage = q1.rowwise().squaredNorm();
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd r_inv =
      r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const auto& perm = qr.colsPermutation();
  f.xtx_inverse = perm * (r_inv * r_inv.transpose()) * perm.transpose();
  return f;
}
} // namespace tuberflow::apps::rsm
