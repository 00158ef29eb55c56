// DemSolver::form_bonds(reform, accept) and DemSolver::local_pairs against a brute-force O(N^2)
// search over the same positions (label verification): accepting every pair forms exactly the
// bonds of form_bonds(), accepting none forms none, a geometric filter forms exactly the pairs
// within the formation distance that the filter admits, and local_pairs(max_gap) lists exactly
// the pairs with a surface gap below max_gap.
#include "test_util.h"

#include "dem/bonds.h"

#include <cmath>
#include <random>
#include <set>
#include <utility>

using namespace tuberflow::dem;
using namespace tuberflow::dem::test;

namespace
{
using PairSet = std::set<std::pair<std::int64_t, std::int64_t>>;

constexpr double R = 5e-3;              ///< sphere radius [m]
constexpr double formation_gap = 5e-4;  ///< Paper 2: 0.5 mm [m]
constexpr double spacing = 2 * R + 6e-4; ///< lattice spacing: mean gap 0.6 mm [m]
constexpr double jitter = 4e-4;         ///< uniform jitter per axis, +-[m]
constexpr int n_side = 6;               ///< 6^3 = 216 spheres

/// A jittered cubic lattice: surface gaps spread around the formation gap (some pairs overlap,
/// some are beyond it), at rest, no gravity: the state form_bonds sees is the one placed.
System lattice()
{
  System s;
  const int soil = s.material("soil", 1.2e6, 0.3, 1500);
  s.interaction(soil, soil, 0.13, 0.56);
  s.params.time_step = 1e-5;
  s.params.skin = 1e-3;
  BondClass c;
  c.name = "soil_soil";
  c.normal_stiffness = 1.7e8, c.shear_stiffness = 9e7; // Paper 2, Table 3
  c.normal_strength = 45000, c.shear_strength = 6000;
  s.params.bonds.classes = {c};
  s.params.bonds.set_materials(1);
  s.params.bonds.set_class(soil, soil, 0);
  s.params.bonds.formation_gap = formation_gap;
  s.domain = {{-0.01, -0.01, -0.01}, {0.08, 0.08, 0.08}, {false, false, false}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  GlobalId id = 1;
  for (int i = 0; i < n_side; ++i)
    for (int j = 0; j < n_side; ++j)
      for (int k = 0; k < n_side; ++k)
        s.sphere(id++, soil, R, {i * spacing + u(rng), j * spacing + u(rng), k * spacing + u(rng)});
  return s;
}

PairSet bonded(const DemSolver& s)
{
  PairSet out;
  for (const BondView& b : s.local_bonds())
    if (b.state == bond_intact)
      out.emplace(b.a, b.b);
  return out;
}

/// Brute force over the placed positions: pairs (a < b) with surface gap < max_gap and pred.
template <class Pred>
PairSet brute_force(const System& sys, double max_gap, Pred pred)
{
  PairSet out;
  const ParticleStore& p = sys.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
    {
      const double gap = norm(p.x[j] - p.x[i]) - p.radius[i] - p.radius[j];
      if (gap < max_gap && pred(p.gid[i], p.gid[j], gap))
        out.emplace(std::min(p.gid[i], p.gid[j]), std::max(p.gid[i], p.gid[j]));
    }
  return out;
}
} // namespace

TEST(BondVerification, FilterAcceptingAllEqualsFormBondsAndNoneFormsNone)
{
  System sys = lattice();
  auto plain = sys.build();
  const std::int64_t n_plain = plain->form_bonds()[0];
  const PairSet expected = brute_force(sys, formation_gap, [](auto, auto, double) { return true; });
  EXPECT_EQ(bonded(*plain), expected) << "form_bonds(): every pair within the formation gap";
  ASSERT_GT(expected.size(), 50u) << "the lattice has candidate pairs";
  ASSERT_LT(expected.size(), 3u * 216u) << "... and pairs beyond the formation gap";

  auto all = sys.build();
  EXPECT_EQ(all->form_bonds(false, [](std::int64_t, std::int64_t, int, double) { return true; })[0],
            n_plain);
  EXPECT_EQ(bonded(*all), bonded(*plain));

  auto none = sys.build();
  EXPECT_EQ(none->form_bonds(false, [](std::int64_t, std::int64_t, int, double) { return false; })[0],
            0);
  EXPECT_TRUE(bonded(*none).empty());
  EXPECT_EQ(none->bond_counts().formed[0], 0);
}

TEST(BondVerification, GeometricFilterFormsExactlyTheAdmittedPairs)
{
  // Admit pairs with a gap below half the formation gap whose gid sum is not divisible by 3: a
  // filter on every argument it gets (gids and gap), checked against the brute force.
  System sys = lattice();
  auto s = sys.build();
  int calls_bad_class = 0;
  auto accept = [&](std::int64_t a, std::int64_t b, int cls, double gap)
  {
    calls_bad_class += cls != 0 || !(a < b);
    return gap < 0.5 * formation_gap && (a + b) % 3 != 0;
  };
  const std::int64_t formed = s->form_bonds(false, accept)[0];
  const PairSet expected = brute_force(sys, formation_gap, [](std::int64_t a, std::int64_t b, double gap)
                                       { return gap < 0.5 * formation_gap && (a + b) % 3 != 0; });
  EXPECT_EQ(calls_bad_class, 0) << "called with the pair's class and a < b";
  EXPECT_EQ(bonded(*s), expected);
  EXPECT_EQ(formed, static_cast<std::int64_t>(expected.size()));
  ASSERT_GT(expected.size(), 10u);
}

TEST(BondVerification, LocalPairsListThePairsBelowTheGap)
{
  // local_pairs(max_gap) for max_gap within the skin: exactly the brute-force pairs, with the
  // same gaps (to rounding) and the members' radii and materials.
  System sys = lattice();
  auto s = sys.build();
  for (const double max_gap : {0.0, 0.5 * formation_gap, formation_gap})
  {
    PairSet listed;
    for (const DemSolver::PairGap& q : s->local_pairs(max_gap))
    {
      listed.emplace(q.a, q.b);
      EXPECT_LT(q.a, q.b);
      const Vec3 d = sys.particles.x[q.b - 1] - sys.particles.x[q.a - 1]; // gid = index + 1
      EXPECT_NEAR(q.gap, norm(d) - 2 * R, 1e-15);
      EXPECT_EQ(q.R_a, R);
      EXPECT_EQ(q.material_b, 0);
    }
    EXPECT_EQ(listed, brute_force(sys, max_gap, [](auto, auto, double) { return true; }))
        << "max_gap = " << max_gap;
  }
}
