#include "dem/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tuberflow::dem
{
std::int64_t find_owned(const ParticleStore& p, GlobalId g)
{
  const auto end = p.gid.begin() + static_cast<std::ptrdiff_t>(p.n_owned);
  const auto it = std::lower_bound(p.gid.begin(), end, g);
  return it != end && *it == g ? it - p.gid.begin() : -1;
}

namespace
{
/// Index of the record (owner, partner) in sorted records, or rec.size().
std::size_t find_record(const HistoryRecords& rec, GlobalId owner, GlobalId partner)
{
  for (std::size_t r = rec.find_owner(owner); r < rec.size() && rec.owner[r] == owner; ++r)
    if (rec.key[r] == partner)
      return r;
  return rec.size();
}

/// The two size classes of NeighborList::build(): spheres up to r_small are "small", r_max is the
/// largest radius.
struct SizeClasses
{
  double r_max, r_small;
};

/// r_max, and r_small = the 90th-percentile radius if r_max exceeds it by more than
/// NeighborList::large_radius_ratio, else r_max (one class); `scratch` keeps its storage.
SizeClasses size_classes(const ParticleStore& p, std::vector<double>& scratch)
{
  const std::size_t n = p.size();
  double r_max = 0;
  for (std::size_t i = 0; i < n; ++i)
    r_max = std::max(r_max, p.radius[i]);
  double r_small = r_max;
  scratch.assign(p.radius.begin(), p.radius.begin() + static_cast<std::ptrdiff_t>(n));
  const auto q = scratch.begin() + static_cast<std::ptrdiff_t>((n - 1) * 9 / 10);
  std::nth_element(scratch.begin(), q, scratch.end());
  if (r_max > NeighborList::large_radius_ratio * *q)
    r_small = *q;
  return {r_max, r_small};
}

/// Whether pair (i, j) may carry an intact bond: every pair while bonds form (bonds.all), else
/// those whose record (of the owned member) says intact. Always inlined into the candidate scan
/// of build(), as the lambda it was.
[[gnu::always_inline]] inline bool may_be_bonded(const BondReach& bonds, const ParticleStore& p,
                                                 std::uint32_t i, std::uint32_t j)
{
  if (bonds.all)
    return true;
  if (!bonds.records || bonds.records->size() == 0)
    return false;
  const bool i_owned = p.is_owned(i);
  const GlobalId owner = i_owned ? p.gid[i] : p.gid[j], partner = i_owned ? p.gid[j] : p.gid[i];
  const std::size_t r = find_record(*bonds.records, owner, partner);
  return r < bonds.records->size() &&
         bonds.records->data[r * bonds.records->width + bonds.state_slot] == 1.0;
}
} // namespace

NeighborList::Grid NeighborList::bin_particles(const ParticleStore& p, double cutoff)
{
  const std::size_t n = p.size();
  pos_.resize(n); // x + shift once per particle, not once per candidate pair (same bits)
  for (std::size_t i = 0; i < n; ++i)
    pos_[i] = p.position(i);
  // Cell grid over the particles' bounding box (not the whole region: a rig's domain is metres
  // wide and mostly empty, and clearing its cells cost more than the search), cells at least
  // `cutoff` wide, at most ~4M cells. The list is emitted in the canonical order
  // (emit_canonical), so the grid's extent does not change it.
  Vec3 lo = pos_[0], hi = pos_[0];
  for (std::size_t i = 1; i < n; ++i)
    for (int d = 0; d < 3; ++d)
      lo[d] = std::min(lo[d], pos_[i][d]), hi[d] = std::max(hi[d], pos_[i][d]);
  Grid grid;
  int* dims = grid.dims;
  double inv_h[3];
  Vec3 ext = hi - lo;
  for (int d = 0; d < 3; ++d)
    ext[d] = std::max(ext[d], cutoff); // one cell where all particles share a coordinate
  double h = cutoff;
  for (;;)
  {
    long total = 1;
    for (int d = 0; d < 3; ++d)
      total *= std::max(1L, static_cast<long>(ext[d] / h));
    if (total <= (1L << 22))
      break;
    h *= 1.26;
  }
  double h_min = ext[0];
  for (int d = 0; d < 3; ++d)
  {
    dims[d] = std::max(1, static_cast<int>(ext[d] / h));
    inv_h[d] = dims[d] / ext[d];
    h_min = std::min(h_min, ext[d] / dims[d]);
  }
  const std::size_t n_cells = std::size_t(dims[0]) * dims[1] * dims[2];
  cell_start_.assign(n_cells + 1, 0);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vec3 q = pos_[i] - lo;
    int c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp(static_cast<int>(q[d] * inv_h[d]), 0, dims[d] - 1);
    cell_of_[i] = static_cast<std::uint32_t>((std::size_t(c[2]) * dims[1] + c[1]) * dims[0] + c[0]);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 0; c < n_cells; ++c)
    cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      cell_items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  grid.h_min = h_min;
  return grid;
}

void NeighborList::canonical_order(const ParticleStore& p)
{
  const std::size_t n = p.size();
  // Canonical order of all local particles: merge owned (sorted by gid) and ghosts (sorted by
  // gid, image).
  order_.resize(n);
  rank_of_.resize(n);
  {
    std::size_t io = 0, ig = p.n_owned, k = 0;
    while (io < p.n_owned || ig < n)
    {
      const bool take_owned =
          ig >= n || (io < p.n_owned && (p.gid[io] < p.gid[ig] ||
                                         (p.gid[io] == p.gid[ig] && p.image[io] <= p.image[ig])));
      order_[k] = static_cast<std::uint32_t>(take_owned ? io++ : ig++);
      rank_of_[order_[k]] = static_cast<std::uint32_t>(k);
      ++k;
    }
  }
}

void NeighborList::emit_canonical(const ParticleStore& p)
{
  const std::size_t n = p.size();
  // Emit in the canonical order: by first member's rank, partners by (gid, image), so every owned
  // particle sums its contacts in ascending partner id on any number of ranks.
  bucket_start_.assign(n + 1, 0);
  for (const std::uint32_t i : found_a_)
    ++bucket_start_[rank_of_[i] + 1];
  for (std::size_t k = 0; k < n; ++k)
    bucket_start_[k + 1] += bucket_start_[k];
  scratch_.resize(found_b_.size());
  {
    std::vector<std::uint32_t> fill(bucket_start_.begin(), bucket_start_.end() - 1);
    for (std::size_t q = 0; q < found_a_.size(); ++q)
      scratch_[fill[rank_of_[found_a_[q]]]++] = found_b_[q];
  }
  a.reserve(found_a_.size()), b.reserve(found_a_.size()), periodic.reserve(found_a_.size());
  for (std::size_t k = 0; k < n; ++k)
  {
    const std::uint32_t i = order_[k];
    const auto first = scratch_.begin() + bucket_start_[k], last = scratch_.begin() + bucket_start_[k + 1];
    std::sort(first, last, [&](std::uint32_t u, std::uint32_t v) {
      return p.gid[u] != p.gid[v] ? p.gid[u] < p.gid[v] : p.image[u] < p.image[v];
    });
    for (auto it = first; it != last; ++it)
    {
      a.push_back(i), b.push_back(*it);
      periodic.push_back(p.image[i] != 13 || p.image[*it] != 13);
    }
  }
}

void NeighborList::build(const ParticleStore& p, double skin, const BondReach& bonds)
{
  const std::size_t n = p.size();
  a.clear(), b.clear(), periodic.clear();
  if (n == 0)
  {
    history.clear();
    return;
  }
  // Size classes. The cell width is set by the "small" spheres (radius <= r_small, the 90th
  // percentile): small-small pairs are found in the 27 neighbouring cells; every pair with a
  // large sphere (a tuber member among soil spheres, say) is found by the large sphere, which
  // scans as many cells as its own reach needs. With one width for all (set by the largest
  // sphere) every small sphere would scan (r_max / r_small)^3 times too many candidates.
  const SizeClasses sizes = size_classes(p, scratch_radius_);
  const double r_max = sizes.r_max, r_small = sizes.r_small;
  auto is_large = [&](std::uint32_t i) { return p.radius[i] > r_small; };
  // Extra reach of a bonded pair: BondParameters::reach of its larger radius, i.e. for a pair of
  // small spheres that of r_small, for any other pair the global one (bonds.reach).
  const double small_bond_reach = bonds.params ? std::min(bonds.reach, bonds.params->reach(r_small)) : bonds.reach;
  auto bond_reach = [&](std::uint32_t i, std::uint32_t j) {
    return is_large(i) || is_large(j) ? bonds.reach : small_bond_reach;
  };
  const double cutoff = 2.0 * r_small + skin + small_bond_reach;

  const Grid grid = bin_particles(p, cutoff);
  const int* dims = grid.dims;
  const double h_min = grid.h_min;
  canonical_order(p);

  // Candidate test of the pair (i, j), i the scanning sphere: listed when j is another sphere
  // (not of i's clump), one of them is owned, and they are within contact (+ skin) or bond reach.
  auto listed = [&](std::uint32_t i, std::uint32_t j) {
    if ((p.clump[i] != 0 && p.clump[i] == p.clump[j]) || // spheres of one rigid clump (or itself)
        p.gid[j] == p.gid[i] || (!p.is_owned(i) && !p.is_owned(j)))
      return false;
    const double reach = p.radius[i] + p.radius[j] + skin;
    const double r2 = norm2(pos_[j] - pos_[i]);
    if (r2 < reach * reach)
      return true;
    const double extra = bonds.reach > 0 ? bond_reach(i, j) : 0.0;
    // A pair beyond contact reach is listed if it may carry an intact bond.
    return extra > 0 && r2 < (reach + extra) * (reach + extra) && may_be_bonded(bonds, p, i, j);
  };
  // Pairs (lower gid first) in buckets by the canonical rank of their first member.
  found_a_.clear(), found_b_.clear();
  auto scan = [&](std::uint32_t i, int m, bool small_partners_only) {
    const int ci = static_cast<int>(cell_of_[i]);
    const int cx = ci % dims[0], cy = (ci / dims[0]) % dims[1], cz = ci / (dims[0] * dims[1]);
    for (int z = std::max(0, cz - m); z <= std::min(dims[2] - 1, cz + m); ++z)
      for (int y = std::max(0, cy - m); y <= std::min(dims[1] - 1, cy + m); ++y)
        for (int x = std::max(0, cx - m); x <= std::min(dims[0] - 1, cx + m); ++x)
        {
          const std::size_t c = (std::size_t(z) * dims[1] + y) * dims[0] + x;
          for (std::uint32_t s = cell_start_[c]; s < cell_start_[c + 1]; ++s)
          {
            const std::uint32_t j = cell_items_[s];
            if (small_partners_only ? (is_large(j) || p.gid[j] < p.gid[i]) // large: found by j
                                    : (is_large(j) && p.gid[j] < p.gid[i])) // large pairs once
              continue;
            if (!listed(i, j))
              continue;
            const bool i_first = p.gid[i] < p.gid[j];
            found_a_.push_back(i_first ? i : j), found_b_.push_back(i_first ? j : i);
          }
        }
  };
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto u = static_cast<std::uint32_t>(i);
    if (!is_large(u))
      scan(u, 1, true);
    else // as many cells as the reach of this sphere to the largest partner needs
      scan(u, static_cast<int>(std::ceil((p.radius[i] + r_max + skin + bonds.reach) / h_min)), false);
  }
  emit_canonical(p);
  history.assign(a.size() * static_cast<std::size_t>(history_width), 0.0);
  free_build_scratch();
}

void NeighborList::free_build_scratch()
{
  std::vector<Vec3>().swap(pos_);
  std::vector<std::uint32_t>().swap(found_a_);
  std::vector<std::uint32_t>().swap(found_b_);
  std::vector<std::uint32_t>().swap(scratch_);
}

void NeighborList::save_history(const ParticleStore& p, HistoryRecords& rec) const
{
  // Appends the records grouped by owner in gid order (owned particles are stored by gid), each
  // owner's in list order. The list is in canonical order, (gid_a, gid_b) ascending, and
  // gid_a < gid_b: an owner o first meets its pairs (x, o), x < o, by ascending x, then its
  // pairs (o, y) by ascending y. So the records come out sorted by (owner, key) without a
  // sort, and sized exactly: at a rebuild they are the largest temporary (issue 16, memory).
  rec.width = history_width;
  const int W = history_width;
  const auto touching = [&](std::size_t k) {
    const double* h = history.data() + k * W;
    for (int c = 0; c < W; ++c)
      if (h[c] != 0.0)
        return true;
    return false;
  };
  std::vector<std::size_t> start(p.n_owned + 1, 0); // records of owner i: [start[i], start[i+1])
  for (std::size_t k = 0; k < a.size(); ++k)
    if (touching(k))
    {
      if (p.is_owned(a[k]))
        ++start[a[k] + 1];
      if (p.is_owned(b[k]))
        ++start[b[k] + 1];
    }
  const std::size_t base = rec.size();
  start[0] = base;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    start[i + 1] += start[i];
  const std::size_t total = start[p.n_owned];
  rec.owner.resize(total), rec.key.resize(total);
  rec.data.resize(total * static_cast<std::size_t>(W));
  const auto put = [&](std::uint32_t owner, std::uint32_t partner, std::size_t k) {
    const std::size_t r = start[owner]++;
    rec.owner[r] = p.gid[owner], rec.key[r] = p.gid[partner];
    std::copy_n(history.data() + k * W, W, rec.data.data() + r * W);
  };
  for (std::size_t k = 0; k < a.size(); ++k)
    if (touching(k))
    {
      if (p.is_owned(a[k]))
        put(a[k], b[k], k);
      if (p.is_owned(b[k]))
        put(b[k], a[k], k);
    }
}

void NeighborList::release()
{
  std::vector<std::uint32_t>().swap(a);
  std::vector<std::uint32_t>().swap(b);
  std::vector<std::uint8_t>().swap(periodic);
  std::vector<double>().swap(history);
}

void NeighborList::restore_history(const ParticleStore& p, const HistoryRecords& rec,
                                   std::vector<char>* used)
{
  const int W = history_width;
  if (used)
    used->assign(rec.size(), 0);
  if (rec.size() == 0 || W == 0)
    return;
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    const bool a_owned = p.is_owned(a[k]);
    const GlobalId owner = a_owned ? p.gid[a[k]] : p.gid[b[k]];
    const GlobalId partner = a_owned ? p.gid[b[k]] : p.gid[a[k]];
    const std::size_t r = find_record(rec, owner, partner);
    if (r < rec.size())
    {
      std::copy_n(rec.data.data() + r * W, W, history.data() + k * W);
      if (used)
        (*used)[r] = 1;
    }
    if (used && a_owned && p.is_owned(b[k])) // both owned: b's copy of the state is consumed too
      if (const std::size_t rb = find_record(rec, partner, owner); rb < rec.size())
        (*used)[rb] = 1;
  }
}
} // namespace tuberflow::dem
