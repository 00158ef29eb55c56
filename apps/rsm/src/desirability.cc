#include "rsm/desirability.h"

#include "rsm/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>

namespace tuberflow::apps::rsm
{
double individual_desirability(double y, const DesirabilityGoal& g)
{
  if (!(g.upper > g.lower))
    throw std::invalid_argument("desirability of '" + g.response +
                                "': upper limit must exceed lower");
  double t = (y - g.lower) / (g.upper - g.lower);
  if (g.kind == DesirabilityGoal::Kind::minimise)
    t = 1.0 - t;
  if (std::isnan(t) || t <= 0)
    return 0.0;
  if (t >= 1)
    return 1.0;
  return std::pow(t, g.shape);
}

double overall_desirability(const std::vector<double>& d,
                            const std::vector<DesirabilityGoal>& goals)
{
  if (d.size() != goals.size() || d.empty())
    throw std::invalid_argument("overall_desirability: one desirability per goal needed");
  double log_sum = 0, weight = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
  {
    if (!(d[i] > 0))
      return 0.0;
    log_sum += goals[i].importance * std::log(d[i]);
    weight += goals[i].importance;
  }
  return std::exp(log_sum / weight);
}

namespace
{
/// Grid points per axis: odd (so 0 and +-1 are nodes), at most 41, about 2e5 points in all.
int automatic_grid(int k)
{
  int m = static_cast<int>(std::floor(std::pow(2.0e5, 1.0 / k)));
  if (m % 2 == 0)
    --m;
  return std::clamp(m, 3, 41);
}

/// Pseudo-random search points instead of a grid above this many grid points.
constexpr double max_grid_points = 1.0e6;
/// The number of pseudo-random search points, and their seed (fixed: results are reproducible).
constexpr int random_points = 200000;
constexpr std::uint64_t random_seed = 20240229;

/// The global search points: a regular grid of m points per axis on [-1, 1]^k, or (when that
/// would be too large) the centre and fixed pseudo-random points.
std::vector<Eigen::VectorXd> search_points(int k, int m, double spacing)
{
  std::vector<Eigen::VectorXd> points;
  if (std::pow(static_cast<double>(m), k) > max_grid_points)
  {
    std::mt19937_64 rng(random_seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    points.push_back(Eigen::VectorXd::Zero(k));
    for (int n = 0; n < random_points; ++n)
    {
      Eigen::VectorXd z(k);
      for (int i = 0; i < k; ++i)
        z(i) = u(rng);
      points.push_back(z);
    }
    return points;
  }
  std::vector<int> idx(k, 0);
  while (true)
  {
    Eigen::VectorXd z(k);
    for (int i = 0; i < k; ++i)
      z(i) = -1.0 + spacing * idx[i];
    points.push_back(z);
    int i = 0;
    while (i < k && ++idx[i] == m)
      idx[i++] = 0;
    if (i == k)
      return points;
  }
}

/// Starts of the local search: the best points, none a grid neighbour of one already taken.
std::vector<std::size_t> start_points(const std::vector<Eigen::VectorXd>& points,
                                      const std::vector<double>& values, int wanted, double spacing)
{
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return values[a] > values[b]; });
  std::vector<std::size_t> starts;
  for (auto i : order)
  {
    if (static_cast<int>(starts.size()) >= std::max(1, wanted))
      break;
    bool distinct = true;
    for (auto s : starts)
      distinct = distinct && (points[i] - points[s]).cwiseAbs().maxCoeff() > 1.5 * spacing;
    if (distinct)
      starts.push_back(i);
  }
  return starts;
}

void check_goals(const std::vector<ResponseModel>& models,
                 const std::vector<DesirabilityGoal>& goals, int k)
{
  if (models.size() != goals.size() || models.empty())
    throw std::invalid_argument("maximise_desirability: one model per goal needed");
  if (k < 1)
    throw std::invalid_argument("maximise_desirability: need at least one factor");
  for (const auto& g : goals)
    if (!(g.shape > 0) || !(g.importance > 0) || !(g.upper > g.lower))
      throw std::invalid_argument("desirability of '" + g.response +
                                  "': need shape > 0, importance > 0 and upper > lower");
}
} // namespace

DesirabilityOptimum maximise_desirability(const std::vector<ResponseModel>& models,
                                          const std::vector<DesirabilityGoal>& goals, int k,
                                          const OptimiserSettings& settings)
{
  check_goals(models, goals, k);
  auto desirability = [&](const Eigen::VectorXd& z)
  {
    std::vector<double> d(goals.size());
    for (std::size_t i = 0; i < goals.size(); ++i)
      d[i] = individual_desirability(models[i](z), goals[i]);
    return overall_desirability(d, goals);
  };
  // 1. Global search: a regular grid, or (when that would be too large) fixed pseudo-random points.
  const int m =
      settings.grid_points_per_factor > 0 ? settings.grid_points_per_factor : automatic_grid(k);
  if (m < 3 || m % 2 == 0)
    throw std::invalid_argument("grid points per factor must be odd and >= 3 (got " +
                                std::to_string(m) + ")");
  const double spacing = 2.0 / (m - 1);
  const std::vector<Eigen::VectorXd> points = search_points(k, m, spacing);
  std::vector<double> values(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    values[i] = desirability(points[i]);
  // 2. Starts: the best grid points, none a grid neighbour of one already taken.
  const std::vector<std::size_t> starts = start_points(points, values, settings.starts, spacing);
  // 3. Local refinement: Nelder–Mead on -D inside the cube.
  DesirabilityOptimum best;
  best.point = points[starts.front()];
  best.desirability = values[starts.front()];
  for (auto s : starts)
  {
    const NelderMeadResult r =
        nelder_mead_box([&](const Eigen::VectorXd& z) { return -desirability(z); }, points[s],
                        2.0 * spacing, -1.0, 1.0);
    if (-r.value > best.desirability)
    {
      best.desirability = -r.value;
      best.point = r.x;
    }
  }
  best.grid_points = static_cast<int>(points.size());
  const auto on_plateau = std::count_if(values.begin(), values.end(),
                                        [&](double v) { return v >= best.desirability - 1e-9; });
  best.plateau_fraction = static_cast<double>(on_plateau) / static_cast<double>(points.size());
  best.starts = static_cast<int>(starts.size());
  for (std::size_t i = 0; i < goals.size(); ++i)
  {
    best.predicted.push_back(models[i](best.point));
    best.individual.push_back(individual_desirability(best.predicted.back(), goals[i]));
  }
  return best;
}
} // namespace tuberflow::apps::rsm
