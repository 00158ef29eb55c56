// Unit tests of the load mapping: the face shape functions conserve force and moment (partition
// of unity, linear completeness), Q2 loads reach all nine nodes with the consistent weights of a
// uniform load, and the fixed-point sums are exact and independent of the summation order.
#include "coupling/face_shape.h"
#include "coupling/fixed_point.h"
#include "coupling/load_accumulator.h"
#include "coupling/surface_wall.h"

#include "spring_plate_part.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

using namespace tuberflow;
using namespace tuberflow::coupling;

namespace
{
std::vector<double> points(int p)
{
  std::vector<double> s;
  for (int i = 0; i <= p; ++i)
    s.push_back(static_cast<double>(i) / p);
  return s;
}

/// An affine face X(xi, eta) = X0 + xi A + eta B (skewed, tilted) with its nodes.
struct AffineFace
{
  dem::Vec3 X0{0.3, -0.2, 0.1}, A{0.5, 0.1, -0.05}, B{-0.08, 0.4, 0.2};
  dem::Vec3 at(double xi, double eta) const { return X0 + xi * A + eta * B; }
};
} // namespace

TEST(FaceShape, PartitionOfUnityAndLinearCompletenessConserveForceAndMoment)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0), uf(-5.0, 5.0);
  const AffineFace face;
  for (int p = 1; p <= 3; ++p)
  {
    const FaceShape shape(points(p));
    const int q = p + 1;
    for (int trial = 0; trial < 50; ++trial)
    {
      const double xi = u01(rng), eta = u01(rng);
      double N[FaceShape::max_nodes];
      shape.values(xi, eta, N);
      const dem::Vec3 F{uf(rng), uf(rng), uf(rng)};
      const dem::Vec3 Xc = face.at(xi, eta);
      dem::Vec3 force, moment, X;
      double sum = 0;
      for (int j = 0; j < q; ++j)
        for (int i = 0; i < q; ++i)
        {
          const double Na = N[j * q + i];
          const dem::Vec3 Xa = face.at(static_cast<double>(i) / p, static_cast<double>(j) / p);
          sum += Na;
          X += Na * Xa;
          force += Na * F;             // f_a = N_a F
          moment += cross(Xa, Na * F); // sum_a X_a x f_a
        }
      // Exact identities, evaluated in floating point: round-off of ~10 terms of size <= 1.
      constexpr double tol = 1e-14;
      EXPECT_NEAR(sum, 1.0, tol) << "p = " << p;
      EXPECT_LT(norm(X - Xc), tol) << "p = " << p;
      EXPECT_LT(norm(force - F), tol * norm(F)) << "p = " << p;
      EXPECT_LT(norm(moment - cross(Xc, F)), 10 * tol * norm(F)) << "p = " << p;
    }
  }
}

TEST(FaceShape, FixedPointValuesSumToExactlyOneAndRoundOnce)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int p = 1; p <= 4; ++p)
  {
    const FaceShape shape(points(p));
    for (int trial = 0; trial < 100; ++trial)
    {
      const double xi = u01(rng), eta = u01(rng);
      double N[FaceShape::max_nodes];
      std::int64_t Nf[FaceShape::max_nodes];
      shape.values(xi, eta, N);
      shape.fixed_values(xi, eta, Nf);
      std::int64_t sum = 0;
      for (int a = 0; a < shape.n_nodes(); ++a)
      {
        sum += Nf[a];
        // Each value within its rounding, except the one carrying the remainder (at most one ulp
        // of the fixed point per node).
        EXPECT_LE(std::abs(static_cast<double>(Nf[a]) - N[a] * shape_scale), 0.5 + shape.n_nodes());
      }
      EXPECT_EQ(sum, static_cast<std::int64_t>(shape_scale));
    }
  }
}

TEST(FaceShape, RejectsBadSupportPoints)
{
  EXPECT_THROW(FaceShape({0.0}), std::invalid_argument);
  EXPECT_THROW(FaceShape({0.0, 0.7, 0.5, 1.0}), std::invalid_argument);
  EXPECT_THROW(FaceShape({0.1, 1.0}), std::invalid_argument);
  EXPECT_THROW(FaceShape(points(5)), std::invalid_argument);
}

TEST(LoadMapping, UniformLoadGivesTheConsistentQ2NodalLoadsOnAllNineNodes)
{
  // One Q2 face; point forces at the 3 x 3 Gauss points, each weighted by its Gauss weight, are
  // the quadrature of a uniform pressure, exact for the biquadratic N_a: the nodal loads must be
  // the consistent ones, corner 1/36, mid-side 4/36, centre 16/36 of the total (Zienkiewicz &
  // Taylor 2000, vol. 1, sec. 2.4). Vertex lumping would give the mid-side and centre nodes
  // nothing.
  test::SpringPlateOptions o;
  o.degree = 2, o.nx = o.ny = 1;
  test::SpringPlatePart part(o);
  const SurfaceTriangles tri = triangulate(part.surface());
  LoadAccumulator acc(part.surface(), tri);
  const double g = std::sqrt(0.6);
  const double gp[3] = {0.5 - 0.5 * g, 0.5, 0.5 + 0.5 * g}, gw[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  const dem::Vec3 F{0, 0, -1};
  std::vector<double> f(27, 0.0);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      acc.map_point(gp[i], gp[j], gw[i] * gw[j] * F, f.data());
  const double expected[3] = {1.0 / 6, 4.0 / 6, 1.0 / 6}; // 1D weights; 2D = products
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
    {
      EXPECT_NEAR(f[3 * (3 * j + i) + 2], -expected[i] * expected[j], 1e-15)
          << "node " << i << "," << j;
      EXPECT_LT(f[3 * (3 * j + i) + 2], 0.0); // every node, mid-side and centre included
    }
  EXPECT_NEAR(part.weights()[4], 16.0 / 36, 1e-15); // the test part's weights are the same
}

TEST(LoadMapping, FixedPointSumsAreExactAndOrderIndependent)
{
  // Random contacts on a 3 x 2 Q2 plate: the nodal sums in fixed point are the same integers in
  // any order and for any split into partial sums (ranks), the nodal loads of the contacts add
  // up to exactly 2^40 times their rounded forces, and agree with the double mapping to the
  // fixed-point resolution.
  test::SpringPlateOptions o;
  o.degree = 2, o.nx = 3, o.ny = 2;
  test::SpringPlatePart part(o);
  const FemSurface& s = part.surface();
  const SurfaceTriangles tri = triangulate(s);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0), uf(-40.0, 40.0);
  std::uniform_int_distribution<int> ut(0, static_cast<int>(tri.mesh.triangles.size()) - 1);
  std::vector<dem::MeshHit> hits;
  for (int c = 0; c < 500; ++c)
  {
    double b0 = u01(rng), b1 = u01(rng);
    if (b0 + b1 > 1)
      b0 = 1 - b0, b1 = 1 - b1;
    hits.push_back({0, ut(rng), {b0, b1, 1 - b0 - b1}, {uf(rng), uf(rng), uf(rng) * 1e-3}});
  }
  LoadAccumulator all(s, tri), reversed(s, tri), parts(s, tri), piece(s, tri);
  all.add(hits, 2);
  std::vector<dem::MeshHit> rev(hits.rbegin(), hits.rend());
  reversed.add(rev, 2);
  // Three "ranks" of unequal size, summed as integers afterwards.
  for (std::size_t begin : {std::size_t(0), std::size_t(123), std::size_t(321)})
  {
    const std::size_t end = begin == 0 ? 123 : (begin == 123 ? 321 : hits.size());
    piece.clear();
    piece.add(std::vector<dem::MeshHit>(hits.begin() + begin, hits.begin() + end), 2);
    for (std::size_t k = 0; k < piece.nodal().size(); ++k)
      parts.nodal()[k] += piece.nodal()[k];
    for (int d = 0; d < 3; ++d)
      parts.total()[d] += piece.total()[d];
  }
  EXPECT_TRUE(all.nodal() == reversed.nodal());
  EXPECT_TRUE(all.nodal() == parts.nodal());
  EXPECT_TRUE(all.total() == parts.total());
  for (int d = 0; d < 3; ++d)
  {
    fixed128 sum = 0;
    for (std::size_t a = 0; a < s.n_nodes(); ++a)
      sum += all.nodal()[3 * a + d];
    EXPECT_TRUE(sum ==
                all.total()[d] * static_cast<fixed128>(static_cast<std::int64_t>(shape_scale)))
        << "component " << d;
  }
  // Against the double mapping: per contact and node |error| <= 2 (F ulp + N ulp |F|).
  std::vector<double> f(3 * s.n_nodes(), 0.0), local(27, 0.0);
  for (const auto& h : hits)
  {
    double xi, eta;
    all.face_coordinates(h.triangle, h.bary, xi, eta);
    std::fill(local.begin(), local.end(), 0.0);
    all.map_point(xi, eta, 2.0 * h.force, local.data());
    const std::int32_t* nodes = s.faces.data() + 9 * tri.face[h.triangle];
    for (int a = 0; a < 9; ++a)
      for (int d = 0; d < 3; ++d)
        f[3 * nodes[a] + d] += local[3 * a + d];
  }
  const double resolution =
      2 * 500 * 2 * (40.0 * 10) / shape_scale; // contacts x weight x (|F| N-ulps + F-ulps)
  for (std::size_t k = 0; k < f.size(); ++k)
    EXPECT_NEAR(fixed_to_double(all.nodal()[k], 80), f[k], resolution) << "dof " << k;
}

TEST(FixedPoint, RoundsToNearestAndRejectsOutOfRange)
{
  EXPECT_EQ(round_fixed(1.0, force_scale), static_cast<std::int64_t>(force_scale));
  EXPECT_EQ(round_fixed(-2.5 / force_scale, force_scale), -2); // ties to even
  EXPECT_EQ(round_fixed(3.5 / force_scale, force_scale), 4);
  EXPECT_NO_THROW(round_fixed(0.99 * max_contact_force, force_scale));
  EXPECT_THROW(round_fixed(max_contact_force, force_scale), std::overflow_error);
  EXPECT_THROW(round_fixed(std::nan(""), force_scale), std::overflow_error);
  const fixed128 big = static_cast<fixed128>(1) << 100;
  EXPECT_EQ(fixed_to_double(big, 80), 1048576.0);
}

TEST(FixedPoint, MpiSumIsExactBeyondSixtyFourBits)
{
  // Values beyond 64 bits and of both signs: the user reduction adds them as 128-bit integers.
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const fixed128 big = static_cast<fixed128>(1) << 90;
  std::vector<fixed128> v = {big * (rank + 1) + 7, -big + rank, 0};
  FixedSum sum;
  sum.allreduce(v, MPI_COMM_WORLD);
  const fixed128 n = size;
  EXPECT_TRUE(v[0] == big * (n * (n + 1) / 2) + 7 * n);
  EXPECT_TRUE(v[1] == -big * n + n * (n - 1) / 2);
  EXPECT_TRUE(v[2] == 0);
}

TEST(FixedPoint, SparseMpiSumIsTheDenseSum)
{
  // allreduce_sparse sends only nonzero entries: mostly-zero data with rank-dependent nonzeros
  // (some shared by several ranks, some cancelling to zero, values beyond 64 bits) sums to the
  // dense allreduce's values, entry by entry.
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const fixed128 big = static_cast<fixed128>(1) << 100;
  std::vector<fixed128> v(1000, 0);
  v[3] = big + rank;                       // on every rank
  v[10 + rank] = -big * (rank + 2);        // one rank each
  v[500] = rank % 2 == 0 ? 5 : -5;         // cancels for an even rank count
  v[999] = static_cast<fixed128>(rank) * 7; // zero on rank 0
  std::vector<fixed128> dense = v;
  FixedSum sum;
  sum.allreduce(dense, MPI_COMM_WORLD);
  for (int repeat = 0; repeat < 2; ++repeat) // the kept buffers are reused
  {
    std::vector<fixed128> sparse = v;
    sum.allreduce_sparse(sparse, MPI_COMM_WORLD);
    for (std::size_t k = 0; k < v.size(); ++k)
      EXPECT_TRUE(sparse[k] == dense[k]) << "entry " << k;
  }
}
