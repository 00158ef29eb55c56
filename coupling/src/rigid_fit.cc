#include "coupling/rigid_fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace tuberflow::coupling
{
namespace
{
Eigen::Vector3d e(const dem::Vec3& v)
{
  return Eigen::Vector3d(v.x, v.y, v.z);
}
} // namespace

RigidFit::RigidFit(const std::vector<dem::Vec3>& X) : X_(X)
{
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : X)
    c += e(p);
  if (!X.empty())
    c /= static_cast<double>(X.size());
  cX_ = {c(0), c(1), c(2)};
  dX_.reserve(X.size());
  for (const auto& p : X)
  {
    const Eigen::Vector3d d = e(p) - c;
    dX_.push_back({d(0), d(1), d(2)});
  }
}

double RigidFit::max_deviation(const std::vector<dem::Vec3>& x) const
{
  const std::size_t n = std::min(X_.size(), x.size());
  if (n < 3)
    return 0.0;
  Eigen::Vector3d cx = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    cx += e(x[k]);
  cx /= static_cast<double>(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    H += e(dX_[k]) * (e(x[k]) - cx).transpose();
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
  const Eigen::Vector3d t = cx - R * e(cX_);
  double d2 = 0;
  for (std::size_t k = 0; k < n; ++k)
    d2 = std::max(d2, (e(x[k]) - (R * e(X_[k]) + t)).squaredNorm());
  return std::sqrt(d2);
}

double max_rigid_fit_deviation(const std::vector<dem::Vec3>& X, const std::vector<dem::Vec3>& x)
{
  if (X.size() > x.size()) // the first n of X, as RigidFit takes all of its reference
    return RigidFit(std::vector<dem::Vec3>(X.begin(), X.begin() + static_cast<std::ptrdiff_t>(x.size())))
        .max_deviation(x);
  return RigidFit(X).max_deviation(x);
}
} // namespace tuberflow::coupling
