#include "rsm/box_behnken.h"

#include <stdexcept>
#include <string>

namespace tuberflow::apps::rsm
{
Eigen::MatrixXd box_behnken_coded(int k, int centre_points)
{
  if (k < 3)
    throw std::invalid_argument("a Box-Behnken design needs at least 3 factors (got " +
                                std::to_string(k) + ")");
  if (centre_points < 1)
    throw std::invalid_argument("a Box-Behnken design needs at least one centre point (got " +
                                std::to_string(centre_points) + ")");
  const int edges = 2 * k * (k - 1);
  Eigen::MatrixXd z = Eigen::MatrixXd::Zero(edges + centre_points, k);
  int row = 0;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j)
      for (int s = 0; s < 4; ++s, ++row)
      {
        z(row, i) = (s % 2 == 0) ? -1.0 : 1.0;
        z(row, j) = (s < 2) ? -1.0 : 1.0;
      }
  return z; // the remaining rows are the centre points (zeros)
}

Eigen::MatrixXd box_behnken_real(const std::vector<FactorCoding>& factors, int centre_points)
{
  return decode(box_behnken_coded(static_cast<int>(factors.size()), centre_points), factors);
}
} // namespace tuberflow::apps::rsm
