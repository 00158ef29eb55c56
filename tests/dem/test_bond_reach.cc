// The neighbour list's bond reach (dem/neighbor_list.h, BondReach) against a brute-force O(N^2)
// search (label unit). Between rebuilds each sphere moves at most skin/2, so a pair whose bond can
// still be intact before the next rebuild, gap < max_intact_gap(R_a, R_b) + skin
// (BondParameters::max_intact_gap), must be listed; a pair of two small spheres (radius <= the
// list's r_small) is listed only to reach(r_small) + skin, not to the reach of the largest spheres.
#include "dem/bonds.h"
#include "dem/neighbor_list.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>

using namespace tuberflow::dem;

namespace
{
constexpr double r_soil = 5e-3, r_potato = 35e-3; ///< [m]: the Paper 2 sizes
constexpr double skin = 1e-3;                     ///< [m]
constexpr double node_spacing = 0.15;             ///< isolated pairs on a lattice [m]
constexpr double density = 1500;                  ///< [kg/m^3] (not used by the list)

BondParameters paper2_bonds()
{
  BondParameters bp;
  BondClass c;
  c.name = "soil_soil";
  c.normal_stiffness = 1.7e8, c.shear_stiffness = 9e7; // Paper 2, Table 3
  c.normal_strength = 45000, c.shear_strength = 6000;
  bp.classes = {c};
  bp.set_materials(1);
  bp.set_class(0, 0, 0);
  bp.formation_gap = 5e-4;       // Paper 2: 0.5 mm
  bp.contact_radius_ratio = 1.1; // Paper 2: 5.5 mm / 5 mm
  return bp;
}

void add(ParticleStore& p, GlobalId id, double r, const Vec3& x)
{
  p.push_back_sphere(id, 0, r, 4.0 / 3.0 * 3.14159265358979 * r * r * r * density, x, {}, {});
}
} // namespace

TEST(NeighbourListBondReach, ListedPairsEqualBruteForceAtTheStatedReach)
{
  const BondParameters bp = paper2_bonds();
  const double reach_small = bp.reach(r_soil), reach_large = bp.reach(r_potato);
  ASSERT_GT(reach_large - reach_small, 4 * skin) << "the two reaches must be distinguishable";

  // Isolated pairs on lattice nodes: 240 soil-soil and 12 potato-soil, at surface gaps uniform in
  // [-skin, reach_large + 2 skin], in random directions; bond records: intact, broken or none.
  // Then a dense cluster of 150 soil spheres for the contact pairs.
  ParticleStore p;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  const int n_pairs = 252, n_side = 7;
  std::vector<int> state(static_cast<std::size_t>(n_pairs)); // 1 intact, -1 broken, 0 no record
  GlobalId id = 1;
  for (int k = 0; k < n_pairs; ++k)
  {
    const Vec3 node{(k % n_side) * node_spacing, (k / n_side % n_side) * node_spacing,
                    (k / (n_side * n_side)) * node_spacing};
    const double ra = k % 21 == 0 ? r_potato : r_soil, rb = r_soil;
    const double gap = -skin + u01(rng) * (reach_large + 3 * skin);
    const double ct = 2 * u01(rng) - 1, ph = 2 * 3.14159265358979 * u01(rng);
    const Vec3 n{std::sqrt(1 - ct * ct) * std::cos(ph), std::sqrt(1 - ct * ct) * std::sin(ph), ct};
    add(p, id++, ra, node);
    add(p, id++, rb, node + (ra + rb + gap) * n);
    const double q = u01(rng);
    state[static_cast<std::size_t>(k)] = q < 0.6 ? 1 : q < 0.8 ? -1 : 0;
  }
  const Vec3 cluster{-0.3, -0.3, -0.3};
  for (int k = 0; k < 150; ++k)
    add(p, id++, r_soil, cluster + 0.06 * Vec3{u01(rng), u01(rng), u01(rng)});
  p.n_owned = p.size();

  HistoryRecords rec;
  rec.width = 1; // the bond state only
  for (int k = 0; k < n_pairs; ++k)
    if (const int st = state[static_cast<std::size_t>(k)]; st != 0)
    {
      const double h = st;
      const GlobalId a = 2 * k + 1, b = 2 * k + 2;
      rec.push_back(a, b, &h), rec.push_back(b, a, &h); // both members own (one rank)
    }
  rec.sort();

  NeighborList nl;
  nl.build(p, skin, BondReach{reach_large, false, &rec, 0, &bp});
  std::set<std::pair<GlobalId, GlobalId>> listed;
  for (std::size_t k = 0; k < nl.size(); ++k)
    listed.emplace(std::min(p.gid[nl.a[k]], p.gid[nl.b[k]]), std::max(p.gid[nl.a[k]], p.gid[nl.b[k]]));

  auto intact = [&](GlobalId a, GlobalId b)
  { return b == a + 1 && a % 2 == 1 && b <= 2 * n_pairs && state[static_cast<std::size_t>((a - 1) / 2)] == 1; };
  long must = 0, must_not = 0, bonded_beyond_contact = 0, small_pairs_cut = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
    {
      const GlobalId a = p.gid[i], b = p.gid[j];
      const double ra = p.radius[i], rb = p.radius[j];
      const double gap = norm(p.x[j] - p.x[i]) - ra - rb;
      const bool is_listed = listed.count({a, b}) > 0;
      const bool bond = intact(a, b);
      const bool small_pair = ra <= r_soil && rb <= r_soil;
      if (gap < skin || (bond && gap < bp.max_intact_gap(0, ra, rb) + skin))
      {
        ++must;
        bonded_beyond_contact += gap >= skin;
        EXPECT_TRUE(is_listed) << a << "-" << b << " gap " << gap << (bond ? " bonded" : "");
      }
      else if (!bond || (small_pair && gap >= reach_small + skin) ||
               gap >= reach_large + skin)
      {
        ++must_not;
        small_pairs_cut += bond && small_pair;
        EXPECT_FALSE(is_listed) << a << "-" << b << " gap " << gap << (bond ? " bonded" : "");
      }
    }
  // Every listed pair is accounted for, and each case is exercised.
  EXPECT_GT(bonded_beyond_contact, 10);
  EXPECT_GT(small_pairs_cut, 30) << "bonded soil pairs between the two reaches are left out";
  EXPECT_GT(must, 150);
  EXPECT_GT(must_not, 1000);
}
