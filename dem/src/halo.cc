#include "dem/halo.h"

#include <algorithm>
#include <cstring>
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

/// Exchanges variable-length double buffers with every rank (counts first).
std::vector<double> exchange_buffers(const std::vector<std::vector<double>>& out, MPI_Comm comm,
                             std::vector<int>& recv_counts)
{
  int size;
  MPI_Comm_size(comm, &size);
  std::vector<int> send_counts(size), sdispl(size + 1, 0), rdispl(size + 1, 0);
  recv_counts.assign(size, 0);
  for (int r = 0; r < size; ++r)
    send_counts[r] = static_cast<int>(out[r].size());
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm);
  std::vector<double> flat;
  for (int r = 0; r < size; ++r)
  {
    sdispl[r + 1] = sdispl[r] + send_counts[r];
    rdispl[r + 1] = rdispl[r] + recv_counts[r];
    flat.insert(flat.end(), out[r].begin(), out[r].end());
  }
  std::vector<double> in(static_cast<std::size_t>(rdispl[size]));
  MPI_Alltoallv(flat.data(), send_counts.data(), sdispl.data(), MPI_DOUBLE, in.data(),
                recv_counts.data(), rdispl.data(), MPI_DOUBLE, comm);
  return in;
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
} // namespace

Halo::Halo(MPI_Comm comm) : comm_(comm)
{
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
}

std::size_t Halo::migrate(ParticleStore& p, std::vector<HistoryRecords*> records,
                          const Domain& domain, const Decomposition& dec,
                          const std::vector<int>& member_dest)
{
  // Drop ghosts; wrap; find destinations.
  p.resize(p.n_owned);
  std::size_t dropped = 0;
  std::vector<int> dest(p.n_owned);
  for (std::size_t i = 0; i < p.n_owned; ++i)
  {
    if (!member_dest.empty() && p.is_member(i))
    {
      dest[i] = member_dest[i]; // clump members go where their clump goes, unwrapped
      continue;
    }
    p.x[i] = domain.wrap(p.x[i]);
    dest[i] = domain.outside(p.x[i]) ? -1 : dec.owner(p.x[i]);
  }
  for (auto* r : records)
    r->sort();

  std::vector<std::vector<double>> out(size_);
  ParticleStore keep;
  keep.reserve(p.n_owned);
  std::vector<HistoryRecords> keep_rec(records.size());
  for (std::size_t s = 0; s < records.size(); ++s)
    keep_rec[s].width = records[s]->width;
  for (std::size_t i = 0; i < p.n_owned; ++i)
  {
    if (dest[i] < 0)
    {
      ++dropped;
      continue;
    }
    if (dest[i] == rank_)
    {
      keep.push_back_from(p, i);
      for (std::size_t s = 0; s < records.size(); ++s)
      {
        const HistoryRecords& r = *records[s];
        for (std::size_t k = r.find_owner(p.gid[i]); k < r.size() && r.owner[k] == p.gid[i]; ++k)
          keep_rec[s].push_back(r.owner[k], r.key[k], r.data.data() + k * r.width);
      }
      continue;
    }
    auto& buf = out[dest[i]];
    pack_particle(p, i, buf);
    for (auto* r : records)
    {
      const std::size_t first = r->find_owner(p.gid[i]);
      std::size_t n = 0;
      while (first + n < r->size() && r->owner[first + n] == p.gid[i])
        ++n;
      buf.push_back(static_cast<double>(n));
      for (std::size_t k = first; k < first + n; ++k)
      {
        buf.push_back(bits(r->key[k]));
        buf.insert(buf.end(), r->data.begin() + k * r->width, r->data.begin() + (k + 1) * r->width);
      }
    }
  }

  std::vector<int> counts;
  const std::vector<double> in = exchange_buffers(out, comm_, counts);
  const double* q = in.data();
  const double* end = in.data() + in.size();
  while (q < end)
  {
    const GlobalId g = unbits(q[0]);
    unpack_particle(q, keep);
    for (std::size_t s = 0; s < records.size(); ++s)
    {
      const auto n = static_cast<std::size_t>(*q++);
      for (std::size_t k = 0; k < n; ++k)
      {
        const std::int64_t key = unbits(*q++);
        keep_rec[s].push_back(g, key, q);
        q += keep_rec[s].width;
      }
    }
  }

  // Owned particles sorted by global id.
  keep.n_owned = keep.size();
  std::vector<std::size_t> order(keep.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return keep.gid[i] < keep.gid[j]; });
  keep.permute(0, order);
  p = std::move(keep);
  for (std::size_t s = 0; s < records.size(); ++s)
  {
    keep_rec[s].sort();
    *records[s] = std::move(keep_rec[s]);
  }
  return dropped;
}

void Halo::build_ghosts(ParticleStore& p, const Domain& domain, const Decomposition& dec,
                        double cutoff)
{
  p.resize(p.n_owned);
  const Box& mine = dec.box(rank_);
  const Vec3 L = domain.length();
  // Per destination: (owned index, image) pairs, in owned order.
  std::vector<std::vector<std::pair<std::uint32_t, int>>> to(size_);
  for (std::size_t i = 0; i < p.n_owned; ++i)
  {
    const Vec3& x = p.x[i];
    bool deep = true;
    for (int d = 0; d < 3; ++d)
      deep = deep && x[d] - mine.lo[d] >= cutoff && mine.hi[d] - x[d] >= cutoff;
    if (deep)
      continue;
    for (int ix = -1; ix <= 1; ++ix)
      for (int iy = -1; iy <= 1; ++iy)
        for (int iz = -1; iz <= 1; ++iz)
        {
          if ((ix != 0 && !domain.periodic(0)) || (iy != 0 && !domain.periodic(1)) ||
              (iz != 0 && !domain.periodic(2)))
            continue;
          const int image = (ix + 1) * 9 + (iy + 1) * 3 + (iz + 1);
          const Vec3 s{ix * L.x, iy * L.y, iz * L.z};
          const Vec3 xs = x + s;
          for (int r = 0; r < size_; ++r)
          {
            if (r == rank_ && image == 13)
              continue;
            if (dec.box(r).distance(xs) < cutoff)
              to[r].push_back({static_cast<std::uint32_t>(i), image});
          }
        }
  }
  // Ghost records: gid, material, radius, mass, inv_mass, inv_inertia, image, x, v, w.
  std::vector<std::vector<double>> out(size_);
  for (int r = 0; r < size_; ++r)
    for (const auto& [i, image] : to[r])
    {
      auto& buf = out[r];
      buf.push_back(bits(p.gid[i])), buf.push_back(p.material[i]), buf.push_back(p.radius[i]);
      buf.push_back(p.mass[i]), buf.push_back(p.inv_mass[i]), buf.push_back(p.inv_inertia[i]);
      buf.push_back(image);
      put(buf, p.x[i]), put(buf, p.v[i]), put(buf, p.w[i]);
      buf.push_back(bits(p.clump[i]));
    }
  constexpr int ghost_slots = 17;
  std::vector<int> counts;
  const std::vector<double> in = exchange_buffers(out, comm_, counts);

  const std::size_t n_ghost = in.size() / ghost_slots;
  ParticleStore& g = p;
  g.reserve(p.n_owned + n_ghost);
  std::vector<int> source(n_ghost);
  {
    std::size_t k = 0;
    for (int r = 0; r < size_; ++r)
      for (int c = 0; c < counts[r] / ghost_slots; ++c)
        source[k++] = r;
  }
  const double* q = in.data();
  for (std::size_t k = 0; k < n_ghost; ++k, q += ghost_slots)
  {
    const int image = static_cast<int>(q[6]);
    const int ix = image / 9 - 1, iy = (image / 3) % 3 - 1, iz = image % 3 - 1;
    g.gid.push_back(unbits(q[0])), g.material.push_back(static_cast<int>(q[1]));
    g.radius.push_back(q[2]), g.mass.push_back(q[3]), g.inv_mass.push_back(q[4]);
    g.inv_inertia.push_back(q[5]), g.image.push_back(image);
    g.shift.push_back({ix * L.x, iy * L.y, iz * L.z});
    g.x.push_back({q[7], q[8], q[9]}), g.v.push_back({q[10], q[11], q[12]});
    g.w.push_back({q[13], q[14], q[15]}), g.f.push_back({}), g.t.push_back({});
    g.clump.push_back(unbits(q[16])), g.body_offset.push_back({});
  }
  // Sort ghosts by (gid, image); remember where each arrival went.
  std::vector<std::size_t> order(n_ghost);
  std::iota(order.begin(), order.end(), 0);
  const std::size_t o = p.n_owned;
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return g.gid[o + i] != g.gid[o + j] ? g.gid[o + i] < g.gid[o + j] : g.image[o + i] < g.image[o + j];
  });
  p.permute(o, order);
  std::vector<std::uint32_t> slot_of_arrival(n_ghost);
  for (std::size_t k = 0; k < n_ghost; ++k)
    slot_of_arrival[order[k]] = static_cast<std::uint32_t>(o + k);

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
    requests_.emplace_back();
    MPI_Irecv(recvbuf_[l].data(), static_cast<int>(recvbuf_[l].size()), MPI_DOUBLE, k.rank, 7,
              comm_, &requests_.back());
    requests_.emplace_back();
    MPI_Isend(sb.data(), static_cast<int>(sb.size()), MPI_DOUBLE, k.rank, 7, comm_,
              &requests_.back());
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
