#pragma once
// The deformation of a moving surface without its rigid motion: the least-squares rigid motion
// x ~ R X + t of the nodes (Kabsch 1976, Acta Cryst. A32: 922; with the reflection correction of
// Kabsch 1978, Acta Cryst. A34: 827), every node weighted equally:
//
//   c_X = mean X_k, c_x = mean x_k,  H = sum_k (X_k - c_X) (x_k - c_x)^T = U S V^T (SVD),
//   R = V diag(1, 1, det(V U^T)) U^T,  t = c_x - R c_X,
//
// and the largest distance of a node from it, max_k |x_k - (R X_k + t)|. For a part on a turning
// hub or a moving support this is its bending, where max |u| would be dominated by the motion.
#include "dem/vec3.h"

#include <vector>

namespace tuberflow::coupling
{
/// max_k |x_k - (R X_k + t)| for the best-fit rigid motion (R, t) above [m]; 0 for fewer than
/// three nodes or a degenerate (collinear) reference, where the rotation is not determined.
double max_rigid_fit_deviation(const std::vector<dem::Vec3>& X, const std::vector<dem::Vec3>& x);

/// The same for one reference X and many x (a coupled surface at every window end): c_X and
/// X_k - c_X are computed once, with the same operations as above (the same bits).
class RigidFit
{
public:
  explicit RigidFit(const std::vector<dem::Vec3>& X);
  double max_deviation(const std::vector<dem::Vec3>& x) const;

private:
  const std::vector<dem::Vec3>& X_;
  dem::Vec3 cX_{};
  std::vector<dem::Vec3> dX_; ///< X_k - c_X
};
} // namespace tuberflow::coupling
