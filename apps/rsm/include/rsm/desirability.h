#pragma once
// Derringer–Suich desirability (G. Derringer, R. Suich, J. Qual. Technol. 12 (1980) 214) and its
// maximisation over the coded cube [-1, 1]^k.
//
// Individual desirability of a response to be maximised with acceptable range [L, U]:
//   d = 0 for y <= L,  ((y - L) / (U - L))^s for L < y < U,  1 for y >= U;
// to be minimised, the mirror image (d = 1 at or below L, 0 at or above U). The shape exponent s
// (Design-Expert's "weight") bends the ramp: s > 1 asks for values near U, s < 1 is content
// earlier. Overall desirability with importances r_i (Design-Expert's 1 ... 5, "+" ... "+++++"):
//   D = (prod_i d_i^{r_i})^{1 / sum_i r_i},
// a weighted geometric mean: a response with twice the importance counts twice in the logarithm.
#include <Eigen/Dense>

#include <functional>
#include <string>
#include <vector>

namespace tuberflow::apps::rsm
{
struct DesirabilityGoal
{
  enum class Kind
  {
    maximise,
    minimise
  };
  std::string response;
  Kind kind = Kind::maximise;
  double lower = 0;      ///< L
  double upper = 1;      ///< U > L
  double shape = 1;      ///< s > 0
  double importance = 3; ///< r > 0 (1 ... 5 by convention)
};

double individual_desirability(double y, const DesirabilityGoal& goal);

/// D for individual desirabilities d (same order as goals); 0 if any d_i is 0.
double overall_desirability(const std::vector<double>& d,
                            const std::vector<DesirabilityGoal>& goals);

using ResponseModel = std::function<double(const Eigen::VectorXd&)>;

struct DesirabilityOptimum
{
  Eigen::VectorXd point;          ///< coded coordinates in [-1, 1]^k
  double desirability = 0;        ///< D at point
  std::vector<double> predicted;  ///< model predictions at point, per goal
  std::vector<double> individual; ///< d_i at point
  int grid_points = 0;            ///< points evaluated in the global search
  int starts = 0;                 ///< local searches run
  /// Fraction of the grid points whose D is within 1e-9 of the optimum's: above zero when D is
  /// flat at its maximum (typically D = 1 on a region), i.e. the optimum is not unique.
  double plateau_fraction = 0;
};

struct OptimiserSettings
{
  int grid_points_per_factor = 0; ///< odd, >= 3; 0: automatic (41 for k <= 3, fewer for larger k)
  int starts = 10; ///< Nelder–Mead runs from the best, mutually distinct grid points
};

/// Maximises D over [-1, 1]^k: D on a regular grid (which contains the centre, faces and
/// corners), then box-constrained Nelder–Mead from the best `starts` grid points that are not
/// grid neighbours of each other (two spacings apart or more); the best local result wins.
/// models[i] predicts goals[i].response.
DesirabilityOptimum maximise_desirability(const std::vector<ResponseModel>& models,
                                          const std::vector<DesirabilityGoal>& goals, int k,
                                          const OptimiserSettings& settings = {});
} // namespace tuberflow::apps::rsm
