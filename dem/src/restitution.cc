#include "dem/restitution.h"

#include "beta_table_data.h"
#include "dem/memo.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tuberflow::dem
{
namespace
{
constexpr double pi = 3.14159265358979323846;
}

double beta_edem(double e)
{
  if (e >= 1.0)
    return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + pi * pi);
}

double hertz_restitution_from_beta(double beta, bool limit_force, double h)
{
  // s'' = -s^(3/2) - c s^(1/4) s',  s(0) = 0, s'(0) = 1, c = sqrt(5) |beta|  (see header).
  // Classical RK4; the undamped contact lasts tau ~ 3.2 in these units, so h = 1e-4 gives
  // ~3e4 steps and a restitution accurate to better than 1e-7 (checked against h = 2e-5 in the
  // unit tests).
  const double c = std::sqrt(5.0) * std::abs(beta);
  auto accel = [&](double s, double v) {
    if (s <= 0.0)
      return 0.0;
    const double r = std::sqrt(s);
    double f = s * r + c * std::sqrt(r) * v; // s^(3/2) + c s^(1/4) s'
    if (limit_force)
      f = std::max(f, 0.0);
    return -f;
  };
  // The energy E = s'^2 / 2 + (2/5) s^(5/2) never grows (dE/dt = -c s^(1/4) s'^2 while the force
  // pushes, s' s^(3/2) < 0 while the limit clamps it) and is e^2 / 2 at separation, so once
  // E < e_min^2 / 2 the restitution is below e_min: reported as 0. Without the force limit a
  // contact with beta <= -1 sticks (the overlap creeps to zero and never crosses it, as the
  // analytic map e = exp(beta pi / sqrt(1 - beta^2)) says); the bound ends that integration
  // instead of the step cap. With the limit every e >= 0.01 (beta >= -4) is far above e_min.
  constexpr double e_min = 1e-9;
  double s = 0.0, v = 1.0;
  for (int it = 0; it < 10000000; ++it)
  {
    if (it > 0 && 0.5 * v * v + 0.4 * s * s * std::sqrt(s) < 0.5 * e_min * e_min)
      return 0.0;
    const double k1s = v, k1v = accel(s, v);
    const double k2s = v + 0.5 * h * k1v, k2v = accel(s + 0.5 * h * k1s, v + 0.5 * h * k1v);
    const double k3s = v + 0.5 * h * k2v, k3v = accel(s + 0.5 * h * k2s, v + 0.5 * h * k2v);
    const double k4s = v + h * k3v, k4v = accel(s + h * k3s, v + h * k3v);
    const double s_new = s + h / 6.0 * (k1s + 2 * k2s + 2 * k3s + k4s);
    const double v_new = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (s_new <= 0.0 && it > 0) // separation: velocity interpolated to the crossing s = 0
      return -(v + (v_new - v) * s / (s - s_new));
    s = s_new, v = v_new;
  }
  return 0.0;
}

namespace
{
double beta_exact_hertz_solve(double e, bool limit_force);
}

double beta_exact_hertz(double e, bool limit_force)
{
  // A pure function of (e, limit_force) costing ~50 ODE solves: remembered for the process, so
  // that a sweep or a validation loop running hundreds of cases in one process solves each
  // material pair's restitution once (the values are the same bits either way).
  static Memo<std::pair<double, bool>, double> known;
  return known.get({e, limit_force}, [&] { return beta_exact_hertz_solve(e, limit_force); });
}

namespace
{
double beta_exact_hertz_solve(double e, bool limit_force)
{
  if (e >= 1.0)
    return 0.0;
  // e(beta) falls monotonically from 1 at beta = 0; bracket in beta in [-1, 0] (e(-1) ~ 0.02).
  double lo = -1.0, hi = 0.0;
  if (hertz_restitution_from_beta(lo, limit_force) > e)
  {
    // Very low restitution: extend the bracket (beta -> -inf means overdamped).
    while (hertz_restitution_from_beta(lo, limit_force) > e && lo > -1e3)
      lo *= 2.0;
  }
  for (int it = 0; it < 48; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    if (hertz_restitution_from_beta(mid, limit_force) > e)
      hi = mid;
    else
      lo = mid;
  }
  return 0.5 * (lo + hi);
}
} // namespace

std::shared_ptr<const BetaTable> BetaTable::shared(RestitutionMapping mapping, bool limit_normal_force)
{
  static Memo<std::pair<RestitutionMapping, bool>, std::shared_ptr<const BetaTable>> known;
  return known.get({mapping, limit_normal_force},
                   [&] { return std::make_shared<const BetaTable>(mapping, limit_normal_force); });
}

BetaTable::BetaTable(RestitutionMapping mapping, bool limit_normal_force) : mapping_(mapping)
{
  if (mapping == RestitutionMapping::edem)
    return; // analytic
  // The exact map's e(beta) on the grid beta_k = -4 k / n, as BetaTable::integrated() computes it
  // (beta_table_data.h holds its output; the test Adaptive.StoredBetaTableIsTheIntegratedOne
  // compares the two). Stored, because the 401 ODE solves cost ~0.25 s at every start.
  namespace data = beta_table_data;
  const double* e = limit_normal_force ? data::limited : data::unlimited;
  const int sticking = limit_normal_force ? data::limited_sticking : data::unlimited_sticking;
  constexpr int n = data::n;
  beta_.resize(n + 1), e_.assign(static_cast<std::size_t>(sticking), 0.0); // e = 0: sticks
  e_.insert(e_.end(), e, e + (n + 1 - sticking));
  for (int k = 0; k <= n; ++k)
    beta_[static_cast<std::size_t>(n - k)] = -4.0 * k / n; // e ascending
}

BetaTable BetaTable::integrated(RestitutionMapping mapping, bool limit_normal_force)
{
  BetaTable table;
  table.mapping_ = mapping;
  if (mapping == RestitutionMapping::edem)
    return table; // analytic
  // Forward solves e(beta) on a grid of beta in [-4, 0] (e from ~0.01 to 1), inverted by
  // interpolation: one ODE solve per point instead of a bisection per contact.
  // Solved from beta = 0 towards -4: e falls monotonically with the damping, so once a contact
  // sticks (e = 0: without the force limit from beta = -1 on) every stronger damping sticks too
  // and is not integrated (each of those solves creeps to the step bound).
  constexpr int n = beta_table_data::n;
  table.beta_.resize(n + 1), table.e_.resize(n + 1);
  bool sticking = false;
  for (int k = 0; k <= n; ++k)
  {
    const double beta = -4.0 * k / n;
    const auto slot = static_cast<std::size_t>(n - k); // e ascending
    table.beta_[slot] = beta;
    table.e_[slot] = sticking ? 0.0 : hertz_restitution_from_beta(beta, limit_normal_force, 4e-4);
    sticking = table.e_[slot] == 0.0;
  }
  return table;
}

double BetaTable::operator()(double e) const
{
  if (mapping_ == RestitutionMapping::edem)
    return beta_edem(e);
  if (e <= e_.front())
    return beta_.front();
  if (e >= 1.0)
    return 0.0;
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(e_.begin(), e_.end(), e) - e_.begin());
  const double s = (e - e_[k - 1]) / (e_[k] - e_[k - 1]);
  return beta_[k - 1] + s * (beta_[k] - beta_[k - 1]);
}
} // namespace tuberflow::dem
