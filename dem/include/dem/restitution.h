#pragma once
// Maps between the coefficient of restitution e and the damping ratio beta of the Tsuji-type
// dashpot F_d = -2 sqrt(5/6) beta sqrt(S m*) v used with a Hertz spring.

#include <memory>
#include <vector>

namespace tuberflow::dem
{
/// How the requested restitution e is turned into the damping ratio beta of the Tsuji-type dashpot.
enum class RestitutionMapping
{
  edem,  ///< beta = ln e / sqrt(ln^2 e + pi^2) (DEM Solutions)
  exact, ///< beta solved so that a Hertz contact with Tsuji damping rebounds with exactly e
         ///< (differs from edem only when the normal force is clamped at zero)
};

/// beta(e) = ln e / sqrt(ln^2 e + pi^2) (Tsuji et al. 1992 / DEM Solutions). With the factor
/// 2 sqrt(5/6) of the Tsuji dashpot it reproduces e for a Hertz spring as long as the contact may
/// pull at the end of the rebound; once the normal force is clamped at zero (no tension, as a
/// non-cohesive contact must) the rebound restitution is higher, by +10 % at e = 0.5 and +150 %
/// at e = 0.1 (measured here; cf. Thornton et al. 2013, Powder Technol. 233).
double beta_edem(double e);

/// Restitution produced by a Hertz spring with Tsuji damping of ratio beta, found by integrating
/// the contact ODE in its dimensionless form. With s = d/X, tau = t v0/X, X = (m* v0^2/K)^(2/5),
/// K = 4/3 E* sqrt(R*), the equation m* d'' = -K d^(3/2) - 2 sqrt(5/6) |beta| sqrt(S_n m*) d'
/// becomes s'' = -s^(3/2) - sqrt(5) |beta| s^(1/4) s', independent of v0, E*, R*, m*.
/// `limit_force`: the total normal force is clamped at zero (no tension), as in the DEM kernel.
/// `h`: RK4 step in the dimensionless time (the contact lasts ~3.2); 1e-4 gives ~1e-8.
/// A restitution below 1e-9 is returned as 0 (an energy bound ends the integration: without the
/// limit a contact with beta <= -1 sticks and never separates).
double hertz_restitution_from_beta(double beta, bool limit_force, double h = 1e-4);

/// Inverse of hertz_restitution_from_beta (bisection, |e_out - e| < 1e-9), remembered per process.
double beta_exact_hertz(double e, bool limit_force);

/// beta(e) for contacts that set their own e at first touch: the EDEM formula, or the exact Hertz
/// map tabulated once (e(beta) on 401 points, inverted by linear interpolation, error ~1e-4).
class BetaTable
{
public:
  BetaTable() = default;
  /// The table for (mapping, limit_normal_force) from the values integrated() gives, stored in
  /// dem/src/beta_table_data.h (written by tuberflow_generate_beta_table).
  BetaTable(RestitutionMapping mapping, bool limit_normal_force);
  /// The exact map's table computed now: 401 ODE solves (RK4, h = 4e-4), ~0.25 s.
  static BetaTable integrated(RestitutionMapping mapping, bool limit_normal_force);
  /// The table for (mapping, limit_normal_force), made once per process and shared.
  static std::shared_ptr<const BetaTable> shared(RestitutionMapping mapping, bool limit_normal_force);
  double operator()(double e) const;
  /// The tabulated e(beta_k), ascending (empty for the analytic edem map).
  const std::vector<double>& restitutions() const { return e_; }

private:
  RestitutionMapping mapping_ = RestitutionMapping::edem;
  std::vector<double> beta_, e_; ///< e ascending
};
} // namespace tuberflow::dem
