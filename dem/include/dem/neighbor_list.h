#pragma once
// Verlet neighbour list built from a cell list: all pairs (a, b) with gid_a < gid_b, at least one
// of them owned, and |x_b - x_a| < r_a + r_b + skin. Cells are sized for the bulk of the spheres;
// the few much larger ones (tuber members among soil) search their own, wider neighbourhood. Pairs are stored sorted by (gid_a, gid_b):
// the force loop adds pair forces in that order, so every owned particle sums its contacts in
// ascending partner id on any number of ranks (the basis of bitwise reproducibility).
//
// Bonded pairs (dem/bonds.h) are kept beyond contact range: a pair whose record says its bond is
// intact is listed while |x_b - x_a| < r_a + r_b + skin + reach, with `reach` the largest gap an
// intact bond can have (BondParameters::reach). Between rebuilds no particle moves more than
// skin/2, so a bond that is intact at any time until the next rebuild is always in the list. With
// BondReach::params, a pair of two small spheres (radius <= r_small, build()) reaches only the
// largest intact gap of such a pair, params->reach(r_small), so that the cells stay sized for
// the small spheres when a few large ones (potato members) carry bonds of a longer reach
// (tests/dem/test_bond_reach.cc checks the list against a brute-force search).
#include "dem/domain.h"
#include "dem/bonds.h"
#include "dem/history.h"
#include "dem/particles.h"

#include <cstdint>
#include <vector>

namespace tuberflow::dem
{
/// How far bonded pairs reach (see above). Default: no bonds.
struct BondReach
{
  double reach = 0;                       ///< extra gap for bonded pairs [m]
  bool all = false;                       ///< list every pair within the extra reach (formation)
  const HistoryRecords* records = nullptr; ///< pair records (sorted): which pairs are bonded
  int state_slot = -1;                    ///< record slot holding the bond state (1: intact)
  /// When set, a bonded pair of two small spheres (radius <= the list's r_small) reaches only
  /// params->reach(r_small) beyond contact (the largest intact gap of such a pair, dem/bonds.h),
  /// every other pair `reach`: small-small pairs then do not scan as far as the bonds of the
  /// largest spheres reach.
  const BondParameters* params = nullptr;
};

class NeighborList
{
public:
  /// Rebuilds the list over owned particles and ghosts (cell grid over their bounding box).
  void build(const ParticleStore& p, double skin, const BondReach& bonds = {});

  /// Appends the state of every touching pair as records of its owned member(s), sorted by
  /// (owner, key) when `rec` was empty.
  void save_history(const ParticleStore& p, HistoryRecords& rec) const;
  /// Frees the pairs and their states (a rebuild, once the states are saved: the old list and
  /// the new one never coexist).
  void release();
  /// Restores pair states from records (sorted) after a rebuild. With `used`, marks every record
  /// that belongs to a listed pair (rec.size() flags).
  void restore_history(const ParticleStore& p, const HistoryRecords& rec,
                       std::vector<char>* used = nullptr);

  std::size_t size() const { return a.size(); }

  int history_width = 0;
  std::vector<std::uint32_t> a, b; ///< local indices of the pair members
  std::vector<std::uint8_t> periodic; ///< 1 if a member carries a periodic shift (rare)
  std::vector<double> history;     ///< history_width doubles per pair

  /// Spheres larger than this times the 90th-percentile radius are "large": they find their own
  /// pairs over as many cells as they need, and the cells are sized for the others (build()).
  static constexpr double large_radius_ratio = 1.5;

private:
  struct Grid
  {
    int dims[3];  ///< cells per axis
    double h_min; ///< smallest cell width [m]
  };
  /// pos_ (positions with their periodic shifts) binned on a grid over their bounding box, cells
  /// at least `cutoff` wide: cell_of_, cell_start_, cell_items_.
  Grid bin_particles(const ParticleStore& p, double cutoff);
  /// order_ / rank_of_: owned (by gid) merged with ghosts (by gid, image).
  void canonical_order(const ParticleStore& p);
  /// a, b, periodic from the found pairs, in the canonical order.
  void emit_canonical(const ParticleStore& p);
  /// Frees what only build() uses (positions, candidate pairs: a few bytes per pair), so that
  /// it is not kept between rebuilds, which are rare.
  void free_build_scratch();

  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_;
  std::vector<std::uint32_t> order_, rank_of_, scratch_, bucket_start_, found_a_, found_b_;
  std::vector<double> scratch_radius_;
  std::vector<Vec3> pos_; ///< x + shift of every particle, during build() only
};

/// Local index of owned particle with global id g (owned are sorted by gid), or -1.
std::int64_t find_owned(const ParticleStore& p, GlobalId g);
} // namespace tuberflow::dem
