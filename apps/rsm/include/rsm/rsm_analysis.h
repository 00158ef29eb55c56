#pragma once
// The response-surface study behind `tuberflow rsm`: from a data table to the fitted quadratics,
// their ANOVA and the desirability optimum. No output here; every check on the data happens
// before anything is fitted and fails with tuberflow::InputError naming the file and line.
#include "rsm/anova.h"
#include "rsm/csv_table.h"
#include "rsm/desirability.h"
#include "rsm/factor_coding.h"

#include <Eigen/Dense>

#include <map>
#include <string>
#include <vector>

namespace tuberflow::apps::rsm
{
/// The columns of inputs/paper2/table7.csv (Paper 2, Tables 5 and 7).
inline const std::vector<std::string> default_factors = {"tilt_angle_deg", "blade_speed_m_s",
                                                         "chain_speed_m_s"};
inline const std::vector<std::string> default_responses = {
    "debris_removal_rate", "bond_breakage_potato_soil", "bond_breakage_soil_soil"};

/// Importance of the first (primary) response and of the others when not given: 5 ("+++++") for
/// the primary one, 3 ("+++", Design-Expert's default) for the rest. With the default responses
/// debris removal is primary: it carries 5 / 11 of the weight in log D, each breakage 3 / 11.
constexpr double primary_importance = 5.0;
constexpr double secondary_importance = 3.0;

struct RsmOptions
{
  std::vector<std::string> factors = default_factors;
  /// Empty: every column that is not a factor.
  std::vector<std::string> responses = default_responses;
  std::map<std::string, double> importance; ///< by response; missing: primary/secondary defaults
  std::map<std::string, double> shape;      ///< by response; missing: 1
  /// Desirability limits [L, U] by response; missing: the observed min and max of the response
  /// (Design-Expert's default), so a prediction at or above the best run has d = 1.
  std::map<std::string, std::pair<double, double>> limits;
  OptimiserSettings optimiser;
};

struct RsmAnalysis
{
  std::string data_file;
  std::vector<FactorCoding> factors; ///< coding from the min/max of each factor in the data
  std::vector<std::string> responses;
  std::vector<int> run_lines;          ///< file line of each run
  Eigen::MatrixXd real;                ///< runs x factors, real units
  Eigen::MatrixXd coded;               ///< runs x factors, coded units
  Eigen::MatrixXd y;                   ///< runs x responses
  std::vector<QuadraticFit> fits;      ///< per response, coefficients in coded units
  std::vector<DesirabilityGoal> goals; ///< maximise each response within its observed range
  DesirabilityOptimum optimum;         ///< coded point, predictions, desirabilities

  std::vector<std::string> factor_names() const;
  Eigen::VectorXd optimum_real() const; ///< the optimum in real units
};

RsmAnalysis analyse(const CsvTable& table, const RsmOptions& options);

/// The letter Design-Expert uses for factor i (A, B, ..., Z, then F27, ...).
std::string factor_symbol(int i);
} // namespace tuberflow::apps::rsm
