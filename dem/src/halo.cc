#include "dem/halo.h"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <numeric>

namespace tuberflow::dem
{
namespace
{
// Integers travel inside double buffers bit for bit.
double bits(std::int64_t i)
{
  double d;
  std::memcpy(&d, &i, sizeof d);
  return d;
}
std::int64_t unbits(double d)
{
  std::int64_t i;
  std::memcpy(&i, &d, sizeof i);
  return i;
}

void put(std::vector<double>& buf, const Vec3& v) { buf.push_back(v.x), buf.push_back(v.y), buf.push_back(v.z); }
Vec3 get3(const double*& q)
{
  const Vec3 v{q[0], q[1], q[2]};
  q += 3;
  return v;
}

} // namespace

std::vector<std::pair<int, std::vector<double>>>
sparse_exchange(const std::vector<std::pair<int, std::vector<double>>>& out, MPI_Comm comm, int tag,
                std::int64_t* messages, std::int64_t* bytes)
{
  int rank;
  MPI_Comm_rank(comm, &rank);
  std::vector<std::pair<int, std::vector<double>>> in;
  std::vector<MPI_Request> sends;
  sends.reserve(out.size());
  for (const auto& [r, buf] : out)
  {
    if (r == rank) // to itself (periodic images): a copy, no message
    {
      in.emplace_back(r, buf);
      continue;
    }
    sends.emplace_back();
    MPI_Issend(buf.data(), static_cast<int>(buf.size()), MPI_DOUBLE, r, tag, comm, &sends.back());
    if (messages)
      ++*messages;
    if (bytes)
      *bytes += static_cast<std::int64_t>(buf.size() * sizeof(double));
  }
  // NBX: receive whatever arrives; once all own synchronous sends are matched, enter the
  // non-blocking barrier; when it completes, every rank's sends have been matched (received).
  MPI_Request barrier = MPI_REQUEST_NULL;
  bool in_barrier = false;
  for (;;)
  {
    int arrived = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, tag, comm, &arrived, &st);
    if (arrived)
    {
      int n = 0;
      MPI_Get_count(&st, MPI_DOUBLE, &n);
      in.emplace_back(st.MPI_SOURCE, std::vector<double>(static_cast<std::size_t>(n)));
      MPI_Recv(in.back().second.data(), n, MPI_DOUBLE, st.MPI_SOURCE, tag, comm, MPI_STATUS_IGNORE);
      continue;
    }
    int done = 0;
    if (!in_barrier)
    {
      MPI_Testall(static_cast<int>(sends.size()), sends.data(), &done, MPI_STATUSES_IGNORE);
      if (done)
      {
        MPI_Ibarrier(comm, &barrier);
        in_barrier = true;
      }
    }
    else
    {
      MPI_Test(&barrier, &done, MPI_STATUS_IGNORE);
      if (done)
        break;
    }
  }
  // One message per source and exchange: sorting by source gives the rank order.
  std::sort(in.begin(), in.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return in;
}

namespace
{
/// The arrivals of a sparse exchange flattened in rank order, with the count per rank.
std::vector<double> flatten(const std::vector<std::pair<int, std::vector<double>>>& in, int size,
                            std::vector<int>& recv_counts)
{
  recv_counts.assign(static_cast<std::size_t>(size), 0);
  std::size_t total = 0;
  for (const auto& [r, buf] : in)
    total += buf.size();
  std::vector<double> flat;
  flat.reserve(total);
  for (const auto& [r, buf] : in)
  {
    recv_counts[static_cast<std::size_t>(r)] = static_cast<int>(buf.size());
    flat.insert(flat.end(), buf.begin(), buf.end());
  }
  return flat;
}

std::vector<std::pair<int, std::vector<double>>> non_empty(const std::vector<std::vector<double>>& out)
{
  std::vector<std::pair<int, std::vector<double>>> sparse;
  for (std::size_t r = 0; r < out.size(); ++r)
    if (!out[r].empty())
      sparse.emplace_back(static_cast<int>(r), out[r]);
  return sparse;
}

/// Distance between two boxes (0 if they touch or overlap).
double box_distance(const Box& a, const Box& b)
{
  double d2 = 0;
  for (int k = 0; k < 3; ++k)
  {
    const double e = std::max({b.lo[k] - a.hi[k], 0.0, a.lo[k] - b.hi[k]});
    d2 += e * e;
  }
  return std::sqrt(d2);
}

constexpr int free_exchange_tag = 7101; ///< exchange_buffers (separated by a barrier)
constexpr int halo_exchange_tag = 7102; ///< Halo::exchange, alternating with tag + 1
constexpr int ghost_update_tag = 7;
} // namespace

std::vector<double> exchange_buffers(const std::vector<std::vector<double>>& out, MPI_Comm comm,
                                     std::vector<int>& recv_counts)
{
  int size;
  MPI_Comm_size(comm, &size);
  const auto in = sparse_exchange(non_empty(out), comm, free_exchange_tag);
  MPI_Barrier(comm); // nobody's next call may start while another rank still receives this one
  return flatten(in, size, recv_counts);
}

std::vector<double> Halo::exchange(const std::vector<std::vector<double>>& out,
                                   std::vector<int>& recv_counts)
{
  const int tag = halo_exchange_tag + (exchange_count_++ & 1);
  const auto in = sparse_exchange(non_empty(out), comm_, tag, &traffic_.rebuild_messages,
                                  &traffic_.rebuild_bytes);
  return flatten(in, size_, recv_counts);
}

std::vector<std::pair<int, int>> Halo::neighbours(const Domain& domain, const Decomposition& dec,
                                                  const Box& extent, int rank, double cutoff)
{
  const Vec3 L = domain.length();
  std::vector<std::pair<int, int>> out;
  for (int ix = -1; ix <= 1; ++ix)
    for (int iy = -1; iy <= 1; ++iy)
      for (int iz = -1; iz <= 1; ++iz)
      {
        if ((ix != 0 && !domain.periodic(0)) || (iy != 0 && !domain.periodic(1)) ||
            (iz != 0 && !domain.periodic(2)))
          continue;
        const int image = (ix + 1) * 9 + (iy + 1) * 3 + (iz + 1);
        const Vec3 s{ix * L.x, iy * L.y, iz * L.z};
        const Box shifted{extent.lo + s, extent.hi + s};
        for (int r = 0; r < dec.n_ranks(); ++r)
          if (!(r == rank && image == 13) && box_distance(dec.box(r), shifted) < cutoff)
            out.emplace_back(r, image);
      }
  return out;
}

std::vector<int> Halo::ghost_peers() const
{
  std::vector<int> r;
  for (const Link& l : links_)
    r.push_back(l.rank);
  return r;
}

namespace
{
void pack_particle(const ParticleStore& p, std::size_t i, std::vector<double>& buf)
{
  buf.push_back(bits(p.gid[i])), buf.push_back(p.material[i]), buf.push_back(p.radius[i]);
  buf.push_back(p.mass[i]), buf.push_back(p.inv_mass[i]), buf.push_back(p.inv_inertia[i]);
  put(buf, p.x[i]), put(buf, p.v[i]), put(buf, p.w[i]), put(buf, p.f[i]), put(buf, p.t[i]);
  buf.push_back(bits(p.clump[i])), put(buf, p.body_offset[i]);
}

void unpack_particle(const double*& q, ParticleStore& p)
{
  p.gid.push_back(unbits(q[0])), p.material.push_back(static_cast<int>(q[1]));
  p.radius.push_back(q[2]), p.mass.push_back(q[3]), p.inv_mass.push_back(q[4]);
  p.inv_inertia.push_back(q[5]);
  q += 6;
  p.x.push_back(get3(q)), p.v.push_back(get3(q)), p.w.push_back(get3(q));
  p.f.push_back(get3(q)), p.t.push_back(get3(q));
  p.shift.push_back({}), p.image.push_back(13);
  p.clump.push_back(unbits(*q++)), p.body_offset.push_back(get3(q));
}

/// The destination rank of every owned particle (-1: dropped), wrapping the positions of all but
/// clump members (which go where their clump goes, `member_dest`).
std::vector<int> migration_destinations(ParticleStore& p, const Domain& domain,
                                        const Decomposition& dec,
                                        const std::vector<int>& member_dest, int rank,
                                        const std::vector<int>& near_ranks)
{
  std::vector<int> dest(p.n_owned);
  for (std::size_t i = 0; i < p.n_owned; ++i)
  {
    if (!member_dest.empty() && p.is_member(i))
    {
      dest[i] = member_dest[i]; // clump members go where their clump goes, unwrapped
      continue;
    }
    p.x[i] = domain.wrap(p.x[i]);
    if (domain.outside(p.x[i]))
    {
      dest[i] = -1;
      continue;
    }
    // The owner is the one box that contains x (half-open boxes tile the domain): this rank's
    // or a neighbour's for all but the rare long jump; Decomposition::owner() decides the rest.
    dest[i] = -1;
    if (dec.box(rank).contains(p.x[i]))
      dest[i] = rank;
    else
      for (const int r : near_ranks)
        if (r < dec.n_ranks() && dec.box(r).contains(p.x[i]))
        {
          dest[i] = r;
          break;
        }
    if (dest[i] < 0)
      dest[i] = dec.owner(p.x[i]);
  }
  return dest;
}

/// Keeps, in place and in order, the records (sorted by owner) whose owner is among `staying`
/// (sorted gids): the records of the particles that stay on this rank.
void keep_records(HistoryRecords& r, const std::vector<GlobalId>& staying)
{
  const std::size_t w = static_cast<std::size_t>(r.width);
  std::size_t kept = 0, s = 0;
  for (std::size_t k = 0; k < r.size(); ++k)
  {
    while (s < staying.size() && staying[s] < r.owner[k])
      ++s;
    if (s == staying.size() || staying[s] != r.owner[k])
      continue;
    if (kept != k)
    {
      r.owner[kept] = r.owner[k], r.key[kept] = r.key[k];
      std::copy_n(r.data.begin() + k * w, w, r.data.begin() + kept * w);
    }
    ++kept;
  }
  r.owner.resize(kept), r.key.resize(kept), r.data.resize(kept * w);
}

/// Appends the records of owner g to a migrant's buffer: per record set their number, then
/// (key, data) of each.
void pack_records(const std::vector<HistoryRecords*>& records, GlobalId g, std::vector<double>& buf)
{
  for (auto* r : records)
  {
    const std::size_t first = r->find_owner(g);
    std::size_t n = 0;
    while (first + n < r->size() && r->owner[first + n] == g)
      ++n;
    buf.push_back(static_cast<double>(n));
    for (std::size_t k = first; k < first + n; ++k)
    {
      buf.push_back(bits(r->key[k]));
      buf.insert(buf.end(), r->data.begin() + k * r->width, r->data.begin() + (k + 1) * r->width);
    }
  }
}

/// Appends the arrived migrants (pack_particle, pack_records) to `keep` and their records to
/// `keep_rec`, in order of arrival.
void unpack_migrants(const std::vector<double>& in, ParticleStore& keep,
                     const std::vector<HistoryRecords*>& keep_rec)
{
  const double* q = in.data();
  const double* end = in.data() + in.size();
  while (q < end)
  {
    const GlobalId g = unbits(q[0]);
    unpack_particle(q, keep);
    for (auto* r : keep_rec)
    {
      const auto n = static_cast<std::size_t>(*q++);
      for (std::size_t k = 0; k < n; ++k)
      {
        const std::int64_t key = unbits(*q++);
        r->push_back(g, key, q);
        q += r->width;
      }
    }
  }
}

/// Sorts the owned particles [0, n) by global id (skipped when they already are).
void sort_by_gid(ParticleStore& p)
{
  if (std::is_sorted(p.gid.begin(), p.gid.end()))
    return;
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return p.gid[i] < p.gid[j]; });
  p.permute(0, order);
}
} // namespace

Halo::Halo(MPI_Comm comm) : comm_(comm)
{
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

std::size_t Halo::migrate(ParticleStore& p, std::vector<HistoryRecords*> records,
                          const Domain& domain, const Decomposition& dec,
                          const std::vector<int>& member_dest, std::vector<GlobalId>* dropped_ids)
{
  // Drop ghosts; wrap; find destinations.
  p.resize(p.n_owned);
  std::size_t dropped = 0;
  const std::vector<int> dest =
      migration_destinations(p, domain, dec, member_dest, rank_, near_ranks_);
  for (auto* r : records)
    r->sort();

  // The migrants are packed, the particles that stay are compacted in place (in order), the
  // arrivals appended, then all sorted by gid: no second copy of the store or of the records.
  std::vector<std::vector<double>> out(size_);
  std::vector<GlobalId> staying; // in store order
  std::size_t kept = 0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
  {
    if (dest[i] < 0)
    {
      ++dropped;
      if (dropped_ids)
        dropped_ids->push_back(p.gid[i]);
      continue;
    }
    if (dest[i] == rank_)
    {
      staying.push_back(p.gid[i]);
      if (kept != i)
        p.copy_within(kept, i);
      ++kept;
      continue;
    }
    auto& buf = out[dest[i]];
    ++traffic_.migrated;
    pack_particle(p, i, buf);
    pack_records(records, p.gid[i], buf);
  }
  p.resize(kept);
  std::sort(staying.begin(), staying.end());
  for (auto* r : records)
    keep_records(*r, staying);

  std::vector<int> counts;
  unpack_migrants(exchange(out, counts), p, records);

  // Owned particles sorted by global id.
  p.n_owned = p.size();
  sort_by_gid(p);
  for (auto* r : records)
    r->sort();
  return dropped;
}

namespace
{
/// Record slots of a ghost (pack_ghost).
constexpr int ghost_slots = 17;

/// The periodic shift of image code `image` ((ix+1)*9 + (iy+1)*3 + (iz+1), 13: none) in a
/// domain of lengths L.
Vec3 image_shift(int image, const Vec3& L)
{
  const int ix = image / 9 - 1, iy = (image / 3) % 3 - 1, iz = image % 3 - 1;
  return {ix * L.x, iy * L.y, iz * L.z};
}

/// The box `mine` grown to hold every owned particle (clump members may sit outside it by their
/// offset).
Box owned_extent(const ParticleStore& p, const Box& mine)
{
  Box extent = mine;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (int d = 0; d < 3; ++d)
      extent.lo[d] = std::min(extent.lo[d], p.x[i][d]), extent.hi[d] = std::max(extent.hi[d], p.x[i][d]);
  return extent;
}

/// Per destination rank, the (owned index, image) pairs that become ghosts there: owned
/// particles within `cutoff` of the neighbour's box shifted by the image (near, near_shift), in
/// owned order and, per particle, ascending image (the order of `near`).
std::vector<std::vector<std::pair<std::uint32_t, int>>>
ghost_sends(const ParticleStore& p, const Box& mine, const Decomposition& dec,
            const std::vector<std::pair<int, int>>& near, const std::vector<Vec3>& near_shift,
            double cutoff, int size)
{
  std::vector<std::vector<std::pair<std::uint32_t, int>>> to(size);
  for (std::size_t i = 0; i < p.n_owned; ++i)
  {
    const Vec3& x = p.x[i];
    bool deep = true;
    for (int d = 0; d < 3; ++d)
      deep = deep && x[d] - mine.lo[d] >= cutoff && mine.hi[d] - x[d] >= cutoff;
    if (deep)
      continue;
    for (std::size_t k = 0; k < near.size(); ++k)
    {
      const auto [r, image] = near[k];
      if (dec.box(r).distance(x + near_shift[k]) < cutoff)
        to[r].push_back({static_cast<std::uint32_t>(i), image});
    }
  }
  return to;
}

/// Appends the ghost record of owned particle i seen through `image`: gid, material, radius,
/// mass, inv_mass, inv_inertia, image, x, v, w, clump (ghost_slots doubles).
void pack_ghost(const ParticleStore& p, std::size_t i, int image, std::vector<double>& buf)
{
  buf.push_back(bits(p.gid[i])), buf.push_back(p.material[i]), buf.push_back(p.radius[i]);
  buf.push_back(p.mass[i]), buf.push_back(p.inv_mass[i]), buf.push_back(p.inv_inertia[i]);
  buf.push_back(image);
  put(buf, p.x[i]), put(buf, p.v[i]), put(buf, p.w[i]);
  buf.push_back(bits(p.clump[i]));
}

/// Appends the ghost of record q (pack_ghost) to g, with the periodic shift of its image.
void unpack_ghost(const double* q, const Vec3& L, ParticleStore& g)
{
  const int image = static_cast<int>(q[6]);
  g.gid.push_back(unbits(q[0])), g.material.push_back(static_cast<int>(q[1]));
  g.radius.push_back(q[2]), g.mass.push_back(q[3]), g.inv_mass.push_back(q[4]);
  g.inv_inertia.push_back(q[5]), g.image.push_back(image);
  g.shift.push_back(image_shift(image, L));
  g.x.push_back({q[7], q[8], q[9]}), g.v.push_back({q[10], q[11], q[12]});
  g.w.push_back({q[13], q[14], q[15]}), g.f.push_back({}), g.t.push_back({});
  g.clump.push_back(unbits(q[16])), g.body_offset.push_back({});
}

/// Sorts the n_ghost ghosts after the owned particles by (gid, image); returns the slot each
/// arrival went to.
std::vector<std::uint32_t> sort_ghosts(ParticleStore& p, std::size_t n_ghost)
{
  std::vector<std::size_t> order(n_ghost);
  std::iota(order.begin(), order.end(), 0);
  const std::size_t o = p.n_owned;
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return p.gid[o + i] != p.gid[o + j] ? p.gid[o + i] < p.gid[o + j] : p.image[o + i] < p.image[o + j];
  });
  p.permute(o, order);
  std::vector<std::uint32_t> slot_of_arrival(n_ghost);
  for (std::size_t k = 0; k < n_ghost; ++k)
    slot_of_arrival[order[k]] = static_cast<std::uint32_t>(o + k);
  return slot_of_arrival;
}
} // namespace

void Halo::build_ghosts(ParticleStore& p, const Domain& domain, const Decomposition& dec,
                        double cutoff)
{
  p.resize(p.n_owned);
  const Box& mine = dec.box(rank_);
  const Vec3 L = domain.length();
  // The geometric neighbours (rank, image) of the region holding the owned particles (clump
  // members may sit outside the box by their offset), then per destination the (owned index,
  // image) pairs, in owned order and, per particle, ascending image.
  const std::vector<std::pair<int, int>> near =
      neighbours(domain, dec, owned_extent(p, mine), rank_, cutoff);
  near_ranks_.clear();
  for (const auto& [r, image] : near)
    near_ranks_.push_back(r);
  std::sort(near_ranks_.begin(), near_ranks_.end());
  near_ranks_.erase(std::unique(near_ranks_.begin(), near_ranks_.end()), near_ranks_.end());
  std::vector<Vec3> near_shift(near.size());
  for (std::size_t k = 0; k < near.size(); ++k)
    near_shift[k] = image_shift(near[k].second, L);
  const auto to = ghost_sends(p, mine, dec, near, near_shift, cutoff, size_);
  std::vector<std::vector<double>> out(size_);
  for (int r = 0; r < size_; ++r)
    for (const auto& [i, image] : to[r])
      pack_ghost(p, i, image, out[r]);
  std::vector<int> counts;
  const std::vector<double> in = exchange(out, counts);

  const std::size_t n_ghost = in.size() / ghost_slots;
  p.reserve(p.n_owned + n_ghost);
  for (std::size_t k = 0; k < n_ghost; ++k)
    unpack_ghost(in.data() + k * ghost_slots, L, p);
  // Sort ghosts by (gid, image); remember where each arrival went.
  const std::vector<std::uint32_t> slot_of_arrival = sort_ghosts(p, n_ghost);

  links_.clear();
  std::size_t arrival = 0;
  for (int r = 0; r < size_; ++r)
  {
    const std::size_t n_in = static_cast<std::size_t>(counts[r] / ghost_slots);
    if (to[r].empty() && n_in == 0)
      continue;
    Link l{r, {}, {}};
    for (const auto& [i, image] : to[r])
      l.send.push_back(i);
    for (std::size_t k = 0; k < n_in; ++k)
      l.recv.push_back(slot_of_arrival[arrival++]);
    links_.push_back(std::move(l));
  }
  sendbuf_.resize(links_.size());
  recvbuf_.resize(links_.size());
}

void Halo::update_ghosts(ParticleStore& p)
{
  constexpr int slots = 9;
  requests_.clear();
  for (std::size_t l = 0; l < links_.size(); ++l)
  {
    const Link& k = links_[l];
    auto& sb = sendbuf_[l];
    sb.clear();
    for (std::uint32_t i : k.send)
      put(sb, p.x[i]), put(sb, p.v[i]), put(sb, p.w[i]);
    recvbuf_[l].resize(k.recv.size() * slots);
    if (k.rank == rank_)
    {
      recvbuf_[l] = sb;
      continue;
    }
    // A one-way link (ghosts only in one direction) carries one message, not an empty second.
    if (!k.recv.empty())
    {
      requests_.emplace_back();
      MPI_Irecv(recvbuf_[l].data(), static_cast<int>(recvbuf_[l].size()), MPI_DOUBLE, k.rank,
                ghost_update_tag, comm_, &requests_.back());
    }
    if (sb.empty())
      continue;
    requests_.emplace_back();
    MPI_Isend(sb.data(), static_cast<int>(sb.size()), MPI_DOUBLE, k.rank, ghost_update_tag, comm_,
              &requests_.back());
    ++traffic_.update_messages;
    traffic_.update_bytes += static_cast<std::int64_t>(sb.size() * sizeof(double));
  }
  MPI_Waitall(static_cast<int>(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
  for (std::size_t l = 0; l < links_.size(); ++l)
  {
    const double* q = recvbuf_[l].data();
    for (std::uint32_t slot : links_[l].recv)
    {
      p.x[slot] = get3(q), p.v[slot] = get3(q), p.w[slot] = get3(q);
    }
  }
}
} // namespace tuberflow::dem
