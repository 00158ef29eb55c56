#include "coupling/rigid_fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace tuberflow::coupling
{
double max_rigid_fit_deviation(const std::vector<dem::Vec3>& X, const std::vector<dem::Vec3>& x)
{
  const std::size_t n = std::min(X.size(), x.size());
  if (n < 3)
    return 0.0;
  Eigen::Vector3d cX = Eigen::Vector3d::Zero(), cx = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    cX += Eigen::Vector3d(X[k].x, X[k].y, X[k].z), cx += Eigen::Vector3d(x[k].x, x[k].y, x[k].z);
  cX /= static_cast<double>(n), cx /= static_cast<double>(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    H += (Eigen::Vector3d(X[k].x, X[k].y, X[k].z) - cX) *
         (Eigen::Vector3d(x[k].x, x[k].y, x[k].z) - cx).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // A collinear reference (rank H < 2) leaves the rotation about its line undetermined.
  const double rank_tolerance = 1e-12 * std::max(svd.singularValues()(0), 1e-300);
  if (svd.singularValues()(1) <= rank_tolerance)
    return 0.0;
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (V * U.transpose()).determinant() < 0 ? -1.0 : 1.0; // a rotation, not a reflection
  const Eigen::Matrix3d R = V * D * U.transpose();
  const Eigen::Vector3d t = cx - R * cX;
  double d2 = 0;
  for (std::size_t k = 0; k < n; ++k)
    d2 = std::max(d2, (Eigen::Vector3d(x[k].x, x[k].y, x[k].z) -
                       (R * Eigen::Vector3d(X[k].x, X[k].y, X[k].z) + t))
                          .squaredNorm());
  return std::sqrt(d2);
}
} // namespace tuberflow::coupling
