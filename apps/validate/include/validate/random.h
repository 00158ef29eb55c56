#pragma once
// A small deterministic random number generator for synthetic data and the analytic model:
// the same numbers on every platform and standard library (std::normal_distribution and
// std::binomial_distribution are implementation-defined, std::mt19937_64 itself is not).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

namespace tuberflow::validate
{
/// SplitMix64 finaliser (Steele, Lea & Flood 2014): mixes 64 bits into 64 bits; used to derive
/// independent seeds from (seed, stream, ...) tuples.
inline std::uint64_t mix64(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline std::uint64_t hash_combine(std::uint64_t h, std::uint64_t v)
{
  return mix64(h ^ mix64(v));
}

/// Hash of a double's bit pattern (+0 and -0 alike).
inline std::uint64_t hash_double(double v)
{
  if (v == 0)
    v = 0;
  std::uint64_t bits;
  static_assert(sizeof bits == sizeof v);
  std::memcpy(&bits, &v, sizeof v);
  return mix64(bits);
}

class Random
{
public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform on [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform integer in [0, n), n > 0.
  std::size_t index(std::size_t n)
  {
    return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n)));
  }
  /// Standard normal by the Box-Muller transform (both values used).
  double normal()
  {
    if (has_spare_)
    {
      has_spare_ = false;
      return spare_;
    }
    constexpr double two_pi = 6.283185307179586476925;
    const double u1 = 1.0 - uniform(), u2 = uniform(); // u1 in (0, 1]
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(two_pi * u2);
    has_spare_ = true;
    return r * std::cos(two_pi * u2);
  }
  /// Binomial(n, p) as the sum of n Bernoulli trials (n is a tuber count, at most a few hundred).
  int binomial(int n, double p)
  {
    int k = 0;
    for (int i = 0; i < n; ++i)
      k += uniform() < p ? 1 : 0;
    return k;
  }

private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};
} // namespace tuberflow::validate
