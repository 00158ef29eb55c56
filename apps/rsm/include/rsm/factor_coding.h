#pragma once
// Coded units of a response-surface factor: the low level maps to -1, the high level to +1,
//   z = (x - centre) / half_range,  centre = (low + high) / 2,  half_range = (high - low) / 2.
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace tuberflow::apps::rsm
{
struct FactorCoding
{
  std::string name; ///< column name, e.g. "tilt_angle_deg"
  double low = -1;  ///< real value at coded -1
  double high = 1;  ///< real value at coded +1

  double centre() const { return 0.5 * (low + high); }
  double half_range() const { return 0.5 * (high - low); }
  /// Exact at the ends: code(low) = -1, code(high) = +1.
  double code(double x) const { return (2.0 * x - (low + high)) / (high - low); }
  /// Exact at the ends: decode(-1) = low, decode(+1) = high (an optimum on a face of the cube
  /// reports the factor's bound itself, not a neighbouring double).
  double decode(double z) const { return 0.5 * ((1.0 - z) * low + (1.0 + z) * high); }
};

/// The coding of a factor from the range of its values in the data (min -> -1, max -> +1).
/// Throws std::invalid_argument when the values are empty or all equal.
FactorCoding coding_from_data(const std::string& name, const std::vector<double>& values);

/// Real -> coded for a design matrix (one row per run, one column per factor).
Eigen::MatrixXd encode(const Eigen::MatrixXd& real, const std::vector<FactorCoding>& factors);
/// Coded -> real for a design matrix.
Eigen::MatrixXd decode(const Eigen::MatrixXd& coded, const std::vector<FactorCoding>& factors);
} // namespace tuberflow::apps::rsm
