// The contact states a rebuild carries (dem/history.h, NeighborList::save_history /
// restore_history) against a brute-force reference (label unit). save_history writes the records
// in (owner, key) order without sorting them (the memory of a rebuild, issue 16): the test checks
// that the records are in strict order, that they are exactly the reference set (one record per
// owned member of every pair with a state, the pair's state as data), and that restoring them
// onto a list built again from the same particles gives every pair its state back.
#include "dem/history.h"
#include "dem/neighbor_list.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

using namespace tuberflow::dem;

namespace
{
constexpr double radius = 5e-3;  ///< [m]
constexpr double skin = 1e-3;    ///< [m]
constexpr double box = 0.06;     ///< cube edge of the random cloud [m]
constexpr double density = 1500; ///< [kg/m^3] (not used by the list)
constexpr int n_spheres = 400;
constexpr int n_owned = 260; ///< the rest are ghosts (another rank's particles)
constexpr int width = 3;     ///< doubles per state (a tangential spring)

/// Owned particles [0, n_owned) and ghosts after them, each part sorted by gid (the store's
/// layout, dem/particles.h), gids a random permutation so that owned and ghosts interleave.
ParticleStore random_cloud(std::mt19937_64& rng)
{
  std::vector<GlobalId> ids(n_spheres);
  std::iota(ids.begin(), ids.end(), GlobalId{1});
  std::shuffle(ids.begin(), ids.end(), rng);
  std::sort(ids.begin(), ids.begin() + n_owned);
  std::sort(ids.begin() + n_owned, ids.end());
  std::uniform_real_distribution<double> u(0, box);
  ParticleStore p;
  for (const GlobalId id : ids)
    p.push_back_sphere(id, 0, radius, 4.0 / 3.0 * 3.14159265358979 * radius * radius * radius * density,
                       {u(rng), u(rng), u(rng)}, {}, {});
  p.n_owned = n_owned;
  return p;
}

using Record = std::pair<GlobalId, std::int64_t>; // (owner, key)
} // namespace

TEST(HistoryRecords, SavedSortedExactAndRestored)
{
  std::mt19937_64 rng(2026);
  const ParticleStore p = random_cloud(rng);
  NeighborList list;
  list.history_width = width;
  list.build(p, skin);
  ASSERT_GT(list.size(), 500u) << "the cloud must be dense enough to have many pairs";

  // States on about 60 % of the pairs (the others never touched: all zeros, no record), each
  // state a distinct triple so that a record given the wrong pair's state is caught.
  std::uniform_real_distribution<double> u01(0, 1);
  std::map<Record, std::vector<double>> expected;
  std::size_t with_state = 0;
  for (std::size_t k = 0; k < list.size(); ++k)
  {
    if (u01(rng) < 0.4)
      continue;
    ++with_state;
    double* h = list.history.data() + k * width;
    for (int c = 0; c < width; ++c)
      h[c] = static_cast<double>(k) + 0.25 * (c + 1);
    const std::uint32_t a = list.a[k], b = list.b[k];
    if (p.is_owned(a))
      expected[{p.gid[a], p.gid[b]}] = std::vector<double>(h, h + width);
    if (p.is_owned(b))
      expected[{p.gid[b], p.gid[a]}] = std::vector<double>(h, h + width);
  }
  ASSERT_GT(with_state, 300u);

  HistoryRecords rec;
  list.save_history(p, rec);
  ASSERT_EQ(rec.width, width);
  ASSERT_EQ(rec.size(), expected.size());
  for (std::size_t r = 1; r < rec.size(); ++r)
    ASSERT_LT(std::tie(rec.owner[r - 1], rec.key[r - 1]), std::tie(rec.owner[r], rec.key[r]))
        << "records " << r - 1 << " and " << r << " are not in strict (owner, key) order";
  std::size_t r = 0;
  for (const auto& [id, state] : expected) // the map iterates in (owner, key) order
  {
    EXPECT_EQ(rec.owner[r], id.first);
    EXPECT_EQ(rec.key[r], id.second);
    for (int c = 0; c < width; ++c)
      EXPECT_EQ(rec.data[r * width + c], state[static_cast<std::size_t>(c)]) << "record " << r;
    ++r;
  }

  // A rebuild: the old list freed, a new one built from the same particles, the states restored.
  const std::vector<double> before = list.history;
  list.release();
  EXPECT_EQ(list.size(), 0u);
  list.build(p, skin);
  std::vector<char> used;
  list.restore_history(p, rec, &used);
  ASSERT_EQ(list.history.size(), before.size());
  for (std::size_t k = 0; k < before.size(); ++k)
    ASSERT_EQ(list.history[k], before[k]) << "pair " << k / width;
  EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](char c) { return c != 0; }))
      << "every record belongs to a listed pair";
}
