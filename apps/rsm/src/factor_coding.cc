#include "rsm/factor_coding.h"

#include <algorithm>
#include <stdexcept>

namespace tuberflow::apps::rsm
{
FactorCoding coding_from_data(const std::string& name, const std::vector<double>& values)
{
  if (values.empty())
    throw std::invalid_argument("factor '" + name + "' has no values");
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  if (!(*hi > *lo))
    throw std::invalid_argument("factor '" + name +
                                "' is held constant; it cannot be coded to [-1, 1]");
  return {name, *lo, *hi};
}

namespace
{
void check_columns(const Eigen::MatrixXd& m, const std::vector<FactorCoding>& factors)
{
  if (m.cols() != static_cast<Eigen::Index>(factors.size()))
    throw std::invalid_argument("design matrix has " + std::to_string(m.cols()) + " columns but " +
                                std::to_string(factors.size()) + " factors are coded");
}
} // namespace

Eigen::MatrixXd encode(const Eigen::MatrixXd& real, const std::vector<FactorCoding>& factors)
{
  check_columns(real, factors);
  Eigen::MatrixXd z(real.rows(), real.cols());
  for (Eigen::Index j = 0; j < real.cols(); ++j)
    for (Eigen::Index i = 0; i < real.rows(); ++i)
      z(i, j) = factors[j].code(real(i, j));
  return z;
}

Eigen::MatrixXd decode(const Eigen::MatrixXd& coded, const std::vector<FactorCoding>& factors)
{
  check_columns(coded, factors);
  Eigen::MatrixXd x(coded.rows(), coded.cols());
  for (Eigen::Index j = 0; j < coded.cols(); ++j)
    for (Eigen::Index i = 0; i < coded.rows(); ++i)
      x(i, j) = factors[j].decode(coded(i, j));
  return x;
}
} // namespace tuberflow::apps::rsm
