#pragma once
// Box–Behnken designs (G. E. P. Box, D. W. Behnken, Technometrics 2 (1960) 455): three-level
// designs for a full quadratic model that avoid the corners of the cube. For every pair of factors
// (i, j) the four runs (z_i, z_j) = (±1, ±1) with all other factors at 0, then the centre runs.
// For k = 3, 4, 5 factors this is exactly Box and Behnken's design (12, 24, 40 edge runs); for
// k >= 6 it is the all-pairs variant (as pyDOE's bbdesign), which has more runs than the
// original 3-factor-block designs but the same properties for fitting the quadratic.
#include "rsm/factor_coding.h"

#include <Eigen/Dense>

namespace tuberflow::apps::rsm
{
/// The coded design: 2 k (k - 1) edge runs in standard order (pairs (0,1), (0,2), ..., each as
/// (-1,-1), (+1,-1), (-1,+1), (+1,+1)), followed by `centre_points` rows of zeros.
/// Throws std::invalid_argument for k < 3 (with two factors the squares are not estimable) or
/// centre_points < 1 (the quadratic needs at least one centre run).
Eigen::MatrixXd box_behnken_coded(int k, int centre_points);

/// The same design in real units, factor j running from factors[j].low to factors[j].high.
Eigen::MatrixXd box_behnken_real(const std::vector<FactorCoding>& factors, int centre_points);
} // namespace tuberflow::apps::rsm
