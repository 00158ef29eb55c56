#pragma once
// Sums of doubles over ranks that do not depend on the partition (the kinetic energies of
// DemSolver::stats, so that a summary is bitwise the same on any rank count and after a restart,
// which may partition differently).
//
// A floating-point sum depends on the order of its terms, hence on which rank holds which
// particle. Here every term t is first rounded to a multiple of the quantum
//   q = 2^(ilogb(M) - fraction_bits),   M = max |t| over all ranks (one MPI_MAX before),
// and the multiples n = round(t / q) are summed as integers, which is exact and associative.
// Each n (|n| < 2^(fraction_bits + 1)) is split into two limbs, n = hi 2^limb_bits + lo with
// 0 <= lo < 2^limb_bits, summed with MPI_SUM on int64: exact for up to 2^(63 - limb_bits) =
// 2^27 (~1.3e8) terms. The result, (sum hi 2^limb_bits + sum lo) q, is rounded once to a double; its error
// is at most N q / 2 + 1 ulp, i.e. below N 2^-71 M, far beneath the double rounding of any term
// (the same idea as the wall forces' Wall::force_fixed and the coupling loads'
// coupling/fixed_point.h, which have fixed scales; here the scale comes from the data, because
// kinetic energies span many decades from case to case, and two int64 limbs keep MPI_SUM).
#include <cmath>
#include <cstdint>
#include <limits>

namespace tuberflow::dem
{
class FixedPointSum
{
public:
  static constexpr int fraction_bits = 70; ///< q = 2^(ilogb(M) - 70)
  static constexpr int limb_bits = 36;     ///< hi, lo limbs of round(t / q)

  /// `global_max_abs`: M, the largest |term| of every rank (+inf if any term is not finite).
  explicit FixedPointSum(double global_max_abs)
      : finite_(std::isfinite(global_max_abs)),
        shift_(global_max_abs > 0 && finite_ ? fraction_bits - std::ilogb(global_max_abs) : 0)
  {
  }

  /// Adds t (|t| <= M).
  void add(double t)
  {
    if (!finite_)
      return;
    const double n = std::nearbyint(std::ldexp(t, shift_)); // an integer, |n| < 2^71
    const double h = std::floor(std::ldexp(n, -limb_bits));
    hi += static_cast<std::int64_t>(h);
    lo += static_cast<std::int64_t>(n - std::ldexp(h, limb_bits)); // exact, in [0, 2^36)
  }

  /// The sum from the limbs summed over all ranks (NaN if a term was not finite).
  double value(std::int64_t global_hi, std::int64_t global_lo) const
  {
    if (!finite_)
      return std::numeric_limits<double>::quiet_NaN();
    return std::ldexp(std::ldexp(static_cast<double>(global_hi), limb_bits) +
                          static_cast<double>(global_lo),
                      -shift_);
  }

  std::int64_t hi = 0, lo = 0; ///< this rank's limbs

private:
  bool finite_;
  int shift_;
};
} // namespace tuberflow::dem
