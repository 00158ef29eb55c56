// FixedPointSum (dem/fixed_point_sum.h): a sum of doubles that does not depend on how the terms
// are split over ranks or ordered, and that is as accurate as a correctly rounded sum to a few
// ulps. The "ranks" here are chunks of one list, each with its own limbs, added like MPI_SUM.
#include "dem/fixed_point_sum.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace
{
using tuberflow::dem::FixedPointSum;

/// Terms spanning 15 decades (kinetic energies of resting and flying particles), signs mixed.
std::vector<double> terms(std::size_t n, unsigned seed, bool signed_terms)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> decade(-12.0, 3.0), sign(0.0, 1.0);
  std::vector<double> t(n);
  for (double& x : t)
    x = std::pow(10.0, decade(rng)) * (signed_terms && sign(rng) < 0.5 ? -1.0 : 1.0);
  return t;
}

double max_abs(const std::vector<double>& t)
{
  double m = 0;
  for (double x : t)
    m = std::max(m, std::abs(x));
  return m;
}

/// The sum with the terms dealt to `ranks` chunks in the order of `order`.
double fixed_sum(const std::vector<double>& t, const std::vector<std::size_t>& order, int ranks)
{
  const double m = max_abs(t);
  std::vector<FixedPointSum> rank(ranks, FixedPointSum(m));
  for (std::size_t k = 0; k < order.size(); ++k)
    rank[(k * ranks) / order.size()].add(t[order[k]]);
  std::int64_t hi = 0, lo = 0;
  for (const auto& r : rank)
    hi += r.hi, lo += r.lo;
  return rank[0].value(hi, lo);
}

double naive_sum(const std::vector<double>& t, const std::vector<std::size_t>& order, int ranks)
{
  std::vector<double> rank(ranks, 0.0);
  for (std::size_t k = 0; k < order.size(); ++k)
    rank[(k * ranks) / order.size()] += t[order[k]];
  return std::accumulate(rank.begin(), rank.end(), 0.0);
}

/// Reference: Neumaier's compensated sum in long double (error ~ 1e-19 relative here).
long double reference_sum(const std::vector<double>& t)
{
  long double s = 0, c = 0;
  for (double x : t)
  {
    const long double y = x, u = s + y;
    c += std::abs(s) >= std::abs(y) ? (s - u) + y : (y - u) + s;
    s = u;
  }
  return s + c;
}
} // namespace

// Bitwise the same result for 1 to 7 "ranks" and 20 orders of 10,000 terms, where the ordinary
// double sum of the same splits takes several different values (so the check is not vacuous).
TEST(FixedPointSum, IndependentOfPartitionAndOrder)
{
  for (const bool with_signs : {false, true})
  {
    const std::vector<double> t = terms(10000, 7, with_signs);
    std::vector<std::size_t> order(t.size());
    std::iota(order.begin(), order.end(), 0);
    const double first = fixed_sum(t, order, 1);
    std::vector<double> naive;
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 20; ++trial)
    {
      for (int ranks = 1; ranks <= 7; ++ranks)
      {
        EXPECT_EQ(fixed_sum(t, order, ranks), first) << "trial " << trial << ", ranks " << ranks;
        naive.push_back(naive_sum(t, order, ranks));
      }
      std::shuffle(order.begin(), order.end(), rng);
    }
    std::sort(naive.begin(), naive.end());
    EXPECT_GT(std::unique(naive.begin(), naive.end()) - naive.begin(), 3)
        << "the ordinary sums should differ between splits";
  }
}

// Within 4 ulps of the compensated long-double reference (the bound of the header: N q / 2 plus
// the final rounding, N q / 2 = 1e4 x 2^-71 M ~ 4e-18 M here).
TEST(FixedPointSum, AccurateToAFewUlps)
{
  for (const bool with_signs : {false, true})
    for (unsigned seed = 1; seed <= 5; ++seed)
    {
      const std::vector<double> t = terms(10000, seed, with_signs);
      std::vector<std::size_t> order(t.size());
      std::iota(order.begin(), order.end(), 0);
      const double ref = static_cast<double>(reference_sum(t));
      const double tol = 4 * std::numeric_limits<double>::epsilon() * std::abs(ref) +
                         t.size() * std::ldexp(max_abs(t), -FixedPointSum::fraction_bits - 1);
      EXPECT_NEAR(fixed_sum(t, order, 3), ref, tol) << "seed " << seed;
    }
}

// Exact cancellation, a zero scale (all terms zero), and a non-finite term gives NaN.
TEST(FixedPointSum, ZeroCancellationAndNonFinite)
{
  const std::vector<double> t = {1.5e-3, -1.5e-3, 2.0e-9, -2.0e-9};
  FixedPointSum s(1.5e-3);
  for (double x : t)
    s.add(x);
  EXPECT_EQ(s.value(s.hi, s.lo), 0.0);
  FixedPointSum zero(0.0);
  zero.add(0.0), zero.add(0.0);
  EXPECT_EQ(zero.value(zero.hi, zero.lo), 0.0);
  FixedPointSum bad(std::numeric_limits<double>::infinity());
  bad.add(1.0);
  EXPECT_TRUE(std::isnan(bad.value(bad.hi, bad.lo)));
}
