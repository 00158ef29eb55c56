#pragma once
// Fixed-point sums for the DEM -> FEM load exchange: exact integers, so the nodal loads are the
// same bits at any rank count and domain decomposition (integer addition is associative; floating
// point addition is not, and the contacts of a surface node are split over ranks differently in
// every decomposition). The same idea as dem::Wall::force_fixed (the servo's input), with more
// range and resolution.
//
// Quantities and scales (all quanta are powers of two, so the scalings are exact):
//   contact force component  F_fix = round(F * 2^40)         int64: |F| < 2^22 N ~ 4.2e6 N,
//                                                             resolution 2^-40 N ~ 9.1e-13 N
//   shape function value     N_fix = round(N * 2^40)         int64, |N| <= 2 (Lagrange, p <= 4)
//   nodal load contribution  w F_fix N_fix                   int128 exact (w = 1 or 2, below),
//                                                             unit 2^-80 N
//   window sums              A = sum over contacts and steps  int128: |A| < 2^127, i.e. the sum
//                                                             of w |F N| over a window < 2^47 N
// Each contact's force and shape values are rounded once, by the rank that owns the particle;
// everything after that is exact integer arithmetic. The shape values of a contact are rounded so
// that they sum to exactly 2^40 (partition of unity kept in fixed point), hence the nodal loads
// of a contact sum to exactly its rounded force: the load handed to the FEM and the force the
// wall received are the same integers.
#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tuberflow::coupling
{
using fixed128 = __int128;

constexpr int force_fraction_bits = 40;         ///< F_fix = F * 2^40 [1/N]
constexpr int shape_fraction_bits = 40;         ///< N_fix = N * 2^40 [-]
constexpr double force_scale = 1099511627776.0; ///< 2^40 [1/N]
constexpr double shape_scale = 1099511627776.0; ///< 2^40 [-]
/// Largest |F| per contact and component (round_fixed's limit 2^62 / force_scale) [N].
constexpr double max_contact_force = 4194304.0; ///< 2^22 N

/// Rounds y to the nearest integer, ties to even, for |y| < 2^62, without a library call
/// (std::llrint is one unless errno handling is off): below 2^52, adding and subtracting 1.5 * 2^52
/// rounds in the default rounding mode; from 2^52 on every double is an integer already.
inline std::int64_t round_to_int64(double y)
{
  constexpr double two52 = 4503599627370496.0; // 2^52
  constexpr double magic = 1.5 * two52;
  if (std::fabs(y) < two52)
    return static_cast<std::int64_t>((y + magic) - magic);
  return static_cast<std::int64_t>(y);
}

/// Rounds x * scale to the nearest integer (ties to even); throws std::overflow_error if
/// |x * scale| >= 2^62 or x is not finite.
inline std::int64_t round_fixed(double x, double scale)
{
  const double y = x * scale;
  constexpr double limit = 4611686018427387904.0; // 2^62
  if (!(std::fabs(y) < limit))
    throw std::overflow_error("coupling fixed point: value " + std::to_string(x) +
                              " is out of range (|value| < " + std::to_string(limit / scale) + ")");
  return round_to_int64(y);
}

/// The value of a fixed-point integer in units of 2^-bits, rounded once to double.
inline double fixed_to_double(fixed128 a, int bits)
{
  // x 2^-bits is exact (or, for a subnormal result, correctly rounded) as std::ldexp is, and for
  // a constant `bits` the factor is folded: no library call per value.
  return static_cast<double>(a) * std::ldexp(1.0, -bits);
}

/// MPI sum of fixed128 arrays with a user reduction (MPI has no 128-bit integer type). The
/// datatype and the operation are created on construction and freed on destruction (before
/// MPI_Finalize). Integer sums do not depend on the reduction tree, so every rank gets the same
/// bits at any rank count.
class FixedSum
{
public:
  FixedSum();
  ~FixedSum();
  FixedSum(const FixedSum&) = delete;
  FixedSum& operator=(const FixedSum&) = delete;

  /// Collective: data[k] = sum over ranks of data[k].
  void allreduce(fixed128* data, std::size_t count, MPI_Comm comm) const;
  void allreduce(std::vector<fixed128>& data, MPI_Comm comm) const
  {
    allreduce(data.data(), data.size(), comm);
  }
  /// Collective: the same sums for data that are mostly zero (a coupling window's nodal loads:
  /// only the faces under contacts are loaded). Each rank sends its nonzero entries (index and
  /// value) to all (two MPI_Allgatherv), and every rank adds them up; integer sums do not depend
  /// on the order, so the result is the dense allreduce's bits. One rank: nothing to do.
  void allreduce_sparse(std::vector<fixed128>& data, MPI_Comm comm);

private:
  std::vector<std::int32_t> index_, all_index_; ///< allreduce_sparse's buffers, kept
  std::vector<fixed128> value_, all_value_;
  std::vector<int> counts_, displs_, byte_counts_, byte_displs_;
  MPI_Datatype type_ = MPI_DATATYPE_NULL;
  MPI_Op op_ = MPI_OP_NULL;
};
} // namespace tuberflow::coupling
