#include "dem/solver.h"

#include "dem/fixed_point_sum.h"
#include "dem/gather.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace tuberflow::dem
{
namespace
{
constexpr int max_wall_hits = 32;

/// Listed pairs are screened in blocks of this many: the touching ones (the contacts) go to a
/// small buffer with their separation, then the contact laws run on the buffer. The two loops
/// have no data-dependent branch on "touching" in the expensive one, and the block stays in L1.
constexpr std::size_t pair_block = 256;

/// The contacts of one block of listed pairs: pair index and separation d = x_b - x_a.
struct ContactBlock
{
  std::uint32_t k[pair_block];
  double dx[pair_block], dy[pair_block], dz[pair_block], r2[pair_block];
  std::size_t n = 0;
};

/// Screens listed pairs [k0, k1): contacts (|d| < R_a + R_b) into `out`; a pair that stopped
/// touching has its history discarded. d = (x_b - x_a) + (s_b - s_a), the
/// shifts added only for pairs across a periodic boundary (for all others they are zero and the
/// sum would be the same bits).
inline void screen_pairs(std::size_t k0, std::size_t k1, const std::uint32_t* A, const std::uint32_t* B,
                         const std::uint8_t* periodic, const Vec3* X, const double* Rr, const Vec3* sh,
                         double* hist, int stride, int W, ContactBlock& out)
{
  out.n = 0;
  for (std::size_t k = k0; k < k1; ++k)
  {
    const std::uint32_t i = A[k], j = B[k];
    Vec3 d = X[j] - X[i];
    if (periodic[k])
      d += sh[j] - sh[i];
    const double r2 = norm2(d);
    const double rs = Rr[i] + Rr[j];
    if (r2 < rs * rs)
    {
      const std::size_t c = out.n++;
      out.k[c] = static_cast<std::uint32_t>(k);
      out.dx[c] = d.x, out.dy[c] = d.y, out.dz[c] = d.z, out.r2[c] = r2;
      continue;
    }
    double* h = hist + k * stride;
    bool stale = false; // a contact that ended discards its history (written only if set)
    for (int q = 0; q < W; ++q)
      stale = stale || h[q] != 0.0;
    if (stale)
      for (int q = 0; q < W; ++q)
        h[q] = 0.0;
  }
}

/// Tallies of one force evaluation (owned members only), and the per-particle contact counts of
/// the cost-weighted balancing (optional).
struct PairTally
{
  std::int64_t& contacts;
  double& max_ratio;
  std::vector<std::uint16_t>* contacts_of;
  std::size_t n_owned;
};

/// What the contact kinematics read of a pair member (references into the ParticleStore arrays).
struct Member
{
  double R;
  const Vec3& v;
  double inv_m;
  const Vec3& w;
  double m;
};

/// Counts an interaction of pair (i, j) for each owned member in the cost-weighted balancing's
/// per-particle counts (if kept).
[[gnu::always_inline]] inline void count_pair_cost(const PairTally& tally, std::uint32_t i,
                                                   std::uint32_t j)
{
  if (tally.contacts_of)
  {
    if (i < tally.n_owned)
      ++(*tally.contacts_of)[i];
    if (j < tally.n_owned)
      ++(*tally.contacts_of)[j];
  }
}

/// The contact law on the contacts of one block, in list order; the loads are added at once to
/// both members (force on b = - force on a), so every particle sums its contacts in list order.
template <class Law>
inline void block_contacts(const Law& law, const ContactBlock& cb, const std::uint32_t* A,
                           const std::uint32_t* B, const ParticleStore& p, const int* mat,
                           const MaterialTable& mt, double* hist, Vec3* f, Vec3* t, PairTally& tally)
{
  constexpr int W = Law::history_size;
  for (std::size_t c = 0; c < cb.n; ++c)
  {
    const std::uint32_t k = cb.k[c];
    const std::uint32_t i = A[k], j = B[k];
    const Member a{p.radius[i], p.v[i], p.inv_mass[i], p.w[i], p.mass[i]};
    const Member b{p.radius[j], p.v[j], p.inv_mass[j], p.w[j], p.mass[j]};
    const Vec3 d{cb.dx[c], cb.dy[c], cb.dz[c]};
    const double rs = a.R + b.R;
    const double dist = std::sqrt(cb.r2[c]);
    ContactKinematics ck;
    ck.n = (1.0 / dist) * d;
    ck.overlap = rs - dist;
    // Lever arms to the contact point (the middle of the overlap).
    const double la = a.R - 0.5 * ck.overlap, lb = b.R - 0.5 * ck.overlap;
    ck.v_rel = (b.v - lb * cross(b.w, ck.n)) - (a.v + la * cross(a.w, ck.n));
    ck.w_rel = a.w - b.w;
    ck.R_eff = a.R * b.R / rs;
    ck.m_eff = 1.0 / (a.inv_m + b.inv_m);
    if constexpr (W > 3)
    {
      const double Ia = 1.4 * a.m * a.R * a.R, Ib = 1.4 * b.m * b.R * b.R; // I + m R^2
      ck.I_roll_eff = Ia * Ib / (Ia + Ib);
    }
    const ContactResult res = law(ck, mt(mat[i], mat[j]), hist + std::size_t(k) * W);
    const Vec3 nxF = cross(ck.n, res.force_on_a);
    f[i] += res.force_on_a;
    t[i] += la * nxF + res.rolling_torque_on_a;
    f[j] -= res.force_on_a;
    t[j] += lb * nxF - res.rolling_torque_on_a;
    if (i < tally.n_owned)
    {
      ++tally.contacts;
      tally.max_ratio = std::max(tally.max_ratio, ck.overlap / std::min(a.R, b.R));
    }
    count_pair_cost(tally, i, j);
  }
}

/// Contact forces of all listed pairs (no bonds): screening and laws block by block. The sums
/// per particle are in list order, i.e. ascending partner (gid, image) on any number of ranks.
template <class Law>
void contact_forces(const Law& law, ParticleStore& p, NeighborList& nl, const MaterialTable& mt,
                    PairTally& tally)
{
  ContactBlock cb;
  const std::size_t n_pairs = nl.size();
  for (std::size_t k0 = 0; k0 < n_pairs; k0 += pair_block)
  {
    const std::size_t k1 = std::min(n_pairs, k0 + pair_block);
    screen_pairs(k0, k1, nl.a.data(), nl.b.data(), nl.periodic.data(), p.x.data(), p.radius.data(), p.shift.data(),
                 nl.history.data(), Law::history_size, Law::history_size, cb);
    block_contacts(law, cb, nl.a.data(), nl.b.data(), p, p.material.data(), mt,
                   nl.history.data(), p.f.data(), p.t.data(), tally);
  }
}

// The pieces of the pair loop (pair_forces) are always inlined: the compiler sees one loop body,
// as before they were split, whatever its unit-wide inlining budget would decide.

/// What the pair loop reads and writes of the particles: the ParticleStore arrays' data, taken
/// once per force evaluation.
struct PairArrays
{
  const Vec3* x;
  const Vec3* sh;
  const Vec3* v;
  const Vec3* w;
  const double* R;
  const double* m;
  const double* inv_m;
  const int* mat;
  Vec3* f;
  Vec3* t;
};

/// What a pair's contact and its bond share: the unit normal n from a to b, the overlap (< 0: the
/// gap of a bond), the lever arms la, lb to the contact point and its relative velocity v_rel.
struct PairGeometry
{
  Vec3 n;
  double overlap;
  double la, lb;
  Vec3 v_rel;
};

/// The geometry of pair (i, j) at separation d = x_j - x_i, |d|^2 = r2, radius sum rs.
[[gnu::always_inline]] inline PairGeometry pair_geometry(const PairArrays& ps, std::uint32_t i,
                                                         std::uint32_t j, const Vec3& d, double r2,
                                                         double rs)
{
  PairGeometry g;
  const double dist = std::sqrt(r2);
  g.n = (1.0 / dist) * d;
  g.overlap = rs - dist;
  // Lever arms to the contact point (the middle of the overlap, or of the gap of a bond).
  g.la = ps.R[i] - 0.5 * g.overlap, g.lb = ps.R[j] - 0.5 * g.overlap;
  g.v_rel = (ps.v[j] - g.lb * cross(ps.w[j], g.n)) - (ps.v[i] + g.la * cross(ps.w[i], g.n));
  return g;
}

/// Discards the contact-law history h[0, W) of a pair that stopped touching (written only if set).
template <int W>
[[gnu::always_inline]] inline void discard_contact_history(double* h)
{
  bool stale = false;
  for (int c = 0; c < W; ++c)
    stale = stale || h[c] != 0.0;
  if (stale)
    for (int c = 0; c < W; ++c)
      h[c] = 0.0;
}

/// Adds the load (F, M) on a of pair (i, j) to both members: f_a += F, t_a += la n x F + M,
/// f_b -= F, t_b += lb n x F - M.
[[gnu::always_inline]] inline void add_pair_load(const PairArrays& ps, std::uint32_t i,
                                                 std::uint32_t j, const PairGeometry& g,
                                                 const Vec3& F, const Vec3& M)
{
  const Vec3 nxF = cross(g.n, F);
  ps.f[i] += F;
  ps.t[i] += g.la * nxF + M;
  ps.f[j] -= F;
  ps.t[j] += g.lb * nxF - M;
}

/// The contact law on the touching pair (i, j) (radius sum rs, contact-law history h) and its
/// loads on both members; the contact is counted once, by the rank that owns a.
template <class Law>
[[gnu::always_inline]] inline void
sphere_contact(const Law& law, const PairArrays& ps, const MaterialTable& mt, std::uint32_t i,
               std::uint32_t j, const PairGeometry& g, double rs, double* h, PairTally& tally)
{
  constexpr int W = Law::history_size;
  ContactKinematics ck;
  ck.n = g.n;
  ck.overlap = g.overlap;
  ck.v_rel = g.v_rel;
  ck.w_rel = ps.w[i] - ps.w[j];
  ck.R_eff = ps.R[i] * ps.R[j] / rs;
  ck.m_eff = 1.0 / (ps.inv_m[i] + ps.inv_m[j]);
  if constexpr (W > 3)
  {
    // I + m R^2
    const double Ia = 1.4 * ps.m[i] * ps.R[i] * ps.R[i], Ib = 1.4 * ps.m[j] * ps.R[j] * ps.R[j];
    ck.I_roll_eff = Ia * Ib / (Ia + Ib);
  }
  const ContactResult res = law(ck, mt(ps.mat[i], ps.mat[j]), h);
  add_pair_load(ps, i, j, g, res.force_on_a, res.rolling_torque_on_a);
  if (i < tally.n_owned)
  {
    ++tally.contacts;
    tally.max_ratio = std::max(tally.max_ratio, ck.overlap / std::min(ps.R[i], ps.R[j]));
  }
  count_pair_cost(tally, i, j);
}

/// Advances the parallel bond of pair (i, j) (state hb, dem/bonds.h) and adds its loads while it
/// is intact; a bond that breaks is counted once, by the rank that owns a.
[[gnu::always_inline]] inline void pair_bond(const BondParameters& bp, double dt,
                                             const PairArrays& ps, std::uint32_t i, std::uint32_t j,
                                             const PairGeometry& g, double* hb, PairTally& tally,
                                             std::int64_t* broken)
{
  const int cls = bp.pair_class(ps.mat[i], ps.mat[j]);
  BondKinematics bk;
  bk.n = g.n;
  bk.gap = -g.overlap;
  bk.v_rel = g.v_rel;
  bk.w_rel = ps.w[j] - ps.w[i];
  bk.w_mean = 0.5 * (ps.w[i] + ps.w[j]);
  bk.R_a = ps.R[i], bk.R_b = ps.R[j];
  const BondResult res = advance_bond(bp, cls, bk, dt, hb);
  count_pair_cost(tally, i, j); // a bond costs the force loop about as much as a contact
  if (res.outcome != BondResult::Outcome::intact)
  {
    if (i < tally.n_owned) // counted once: by the rank that owns a
      ++broken[cls];
    return;
  }
  add_pair_load(ps, i, j, g, res.force_on_a, res.moment_on_a);
}

/// Sphere–sphere kinematics for the canonical pair (a, b) (input contract of the contact laws),
/// and the parallel bond of the pair (dem/bonds.h), whose state follows the contact law's history
/// in the pair's history. The bond acts whether or not the spheres touch, in addition to the
/// contact force; its loads are summed after the contact's, in the same pair order.
template <class Law, bool Bonded>
inline void pair_forces(const Law& law, ParticleStore& p, NeighborList& nl,
                        const MaterialTable& mt, std::int64_t& contacts, double& max_ratio,
                        std::vector<std::uint16_t>* contacts_of, const BondParameters& bp,
                        double dt, std::int64_t* broken)
{
  constexpr int W = Law::history_size;
  constexpr int stride = W + (Bonded ? bond_slot::count : 0);
  const std::size_t n_pairs = nl.size();
  const std::uint32_t* A = nl.a.data();
  const std::uint32_t* B = nl.b.data();
  double* hist = nl.history.data();
  const PairArrays ps{p.x.data(),      p.shift.data(), p.v.data(),        p.w.data(),
                      p.radius.data(), p.mass.data(),  p.inv_mass.data(), p.material.data(),
                      p.f.data(),      p.t.data()};
  PairTally tally{contacts, max_ratio, contacts_of, p.n_owned};

  const std::uint8_t* periodic = nl.periodic.data();
  constexpr std::size_t ahead = 8; // prefetch distance for the partner's data (latency bound)
  for (std::size_t k = 0; k < n_pairs; ++k)
  {
    if (k + ahead < n_pairs)
    {
      const std::uint32_t jn = B[k + ahead];
      __builtin_prefetch(&ps.x[jn]), __builtin_prefetch(&ps.v[jn]), __builtin_prefetch(&ps.w[jn]);
    }
    const std::uint32_t i = A[k], j = B[k];
    double* h = hist + k * stride;
    // (x_b - x_a) + (s_b - s_a): the shifts are added only for pairs across a periodic boundary;
    // for all others they are zero and the sum would be the same bits.
    Vec3 d = ps.x[j] - ps.x[i];
    if (periodic[k])
      d += ps.sh[j] - ps.sh[i];
    const double r2 = norm2(d);
    const double rs = ps.R[i] + ps.R[j];
    const bool touching = r2 < rs * rs;
    bool bonded = false;
    if constexpr (Bonded)
      bonded = h[W + bond_slot::state] == bond_intact;
    if (!touching)
    {
      discard_contact_history<W>(h); // contact ended
      if (!bonded)
        continue;
    }
    const PairGeometry g = pair_geometry(ps, i, j, d, r2, rs);
    if (touching)
      sphere_contact(law, ps, mt, i, j, g, rs, h, tally);
    if constexpr (Bonded)
      if (bonded)
        pair_bond(bp, dt, ps, i, j, g, h + W, tally, broken);
  }
}

/// Applies one wall contact to owned particle i; `hit` from the wall geometry.
template <class Law>
inline void wall_contact(const Law& law, ParticleStore& p, Wall& wall, const PairProperties& pp,
                         std::size_t i, const WallHit& hit, const Vec3& v_wall,
                         const Vec3& omega_wall, double* h, MeshGeometry* mesh)
{
  constexpr int W = Law::history_size;
  const double r = p.radius[i];
  ContactKinematics ck;
  ck.n = -hit.normal; // from the particle (a) to the wall (b)
  ck.overlap = r - hit.distance;
  const double la = r - 0.5 * ck.overlap;
  ck.v_rel = v_wall - (p.v[i] + la * cross(p.w[i], ck.n));
  ck.w_rel = p.w[i] - omega_wall;
  ck.R_eff = r;
  ck.m_eff = p.mass[i];
  if constexpr (W > 3)
    ck.I_roll_eff = 1.4 * p.mass[i] * r * r;
  const ContactResult res = law(ck, pp, h);
  p.f[i] += res.force_on_a;
  p.t[i] += la * cross(ck.n, res.force_on_a) + res.rolling_torque_on_a;
  wall.force -= res.force_on_a;
  for (int d = 0; d < 3; ++d) // exact, partition-independent copy (walls.h)
    wall.force_fixed[d] -= std::llround(res.force_on_a[d] * Wall::force_fixed_scale);
  const Vec3 torque_on_wall = cross(hit.point - wall.pose().c, -res.force_on_a) - res.rolling_torque_on_a;
  wall.torque += torque_on_wall;
  for (int d = 0; d < 3; ++d)
    wall.torque_fixed[d] += std::llround(torque_on_wall[d] * Wall::force_fixed_scale);
  if (mesh)
  {
    const auto& tri = mesh->triangles[hit.element];
    for (int c = 0; c < 3; ++c)
      mesh->vertex_forces[tri[c]] -= hit.bary[c] * res.force_on_a;
    if (wall.record_mesh_hits)
      wall.mesh_hits.push_back({static_cast<std::uint32_t>(i), hit.element, hit.bary, -1.0 * res.force_on_a});
  }
  else if (wall.record_mesh_hits) // a rod belt on carriers: element = the rod (carry_rods)
    wall.mesh_hits.push_back({static_cast<std::uint32_t>(i), hit.element, Vec3{}, -1.0 * res.force_on_a});
}

/// Finds the history of (i, element) in the previous list (cursor advances monotonically) and
/// appends a fresh entry to the next list; returns a pointer to the next entry's data.
inline double* carry_history(const WallHistory& old, std::size_t& cursor, WallHistory& next,
                             std::uint32_t i, std::int32_t element)
{
  const int W = old.width;
  while (cursor < old.size() && old.owner[cursor] < i)
    ++cursor;
  next.owner.push_back(i);
  next.element.push_back(element);
  const std::size_t base = next.data.size();
  next.data.resize(base + W, 0.0);
  for (std::size_t k = cursor; k < old.size() && old.owner[k] == i; ++k)
    if (old.element[k] == element)
    {
      std::copy_n(old.data.data() + k * W, W, next.data.data() + base);
      break;
    }
  return next.data.data() + base;
}

// The pieces of the wall loop (wall_forces) are always inlined, as those of the pair loop.

/// A sphere on an edge or vertex shared by several triangles touches the surface once: of the
/// hits with the same point (sphere radius r) it keeps one, the first face hit or, without one,
/// the first hit; returns the number kept, compacted in order. Two triangles can both report a
/// face hit on their shared edge (a barycentric coordinate of +-1 ulp on either side, e.g. with
/// FMA contraction): the second is dropped too.
[[gnu::always_inline]] inline int distinct_mesh_hits(WallHit* hits, int n_hits, double r)
{
  int kept = 0;
  for (int a = 0; a < n_hits; ++a)
  {
    bool duplicate = false;
    for (int b = 0; b < n_hits && !duplicate; ++b)
      if (b != a && (hits[a].face ? hits[b].face && b < a : hits[b].face || b < a) &&
          norm2(hits[a].point - hits[b].point) < 1e-18 + 1e-12 * r * r)
        duplicate = true;
    if (!duplicate)
      hits[kept++] = hits[a];
  }
  return kept;
}

/// The hits of wall geometry g on owned sphere i (centre xi, radius r), at most max_wall_hits:
/// meshes and rod belts in world coordinates, the primitives in the wall's body coordinates.
template <class G>
[[gnu::always_inline]] inline int wall_hits(const G& g, const Wall& wall, std::size_t i,
                                            const Vec3& xi, double r, WallHit* hits)
{
  int n_hits = 0;
  if constexpr (std::is_same_v<G, MeshGeometry>)
  {
    for (std::uint32_t c = wall.cand_start[i]; c < wall.cand_start[i + 1]; ++c)
    {
      const WallHit hh = g.closest_on_triangle(xi, wall.cand_tri[c]);
      if (hh.distance < r && n_hits < max_wall_hits)
        hits[n_hits++] = hh;
    }
    n_hits = distinct_mesh_hits(hits, n_hits, r);
  }
  else if constexpr (std::is_same_v<G, BoxGeometry>)
    n_hits = g.closest_all(wall.pose().to_body(xi), r, hits);
  else if constexpr (std::is_same_v<G, RodBeltGeometry>)
    n_hits = g.closest_all(xi, r, hits, max_wall_hits);
  else
    n_hits = g.closest(wall.pose().to_body(xi), r, hits[0]) ? 1 : 0;
  return n_hits;
}

/// The velocity of the wall's surface at a hit of geometry g; a primitive's hit is moved from
/// body to world coordinates first.
template <class G>
[[gnu::always_inline]] inline Vec3 wall_velocity_at_hit(const G& g, const Wall& wall, WallHit& hit)
{
  Vec3 v_wall;
  if constexpr (std::is_same_v<G, MeshGeometry>)
  {
    const auto& tri = g.triangles[hit.element];
    v_wall = hit.bary[0] * g.vertex_velocities[tri[0]] +
             hit.bary[1] * g.vertex_velocities[tri[1]] +
             hit.bary[2] * g.vertex_velocities[tri[2]] + wall.motion().surface_velocity;
  }
  else if constexpr (std::is_same_v<G, RodBeltGeometry>)
    v_wall = hit.velocity; // world coordinates already
  else
  {
    // primitives work in body coordinates: back to world
    hit.point = wall.pose().to_world(hit.point);
    hit.normal = wall.pose().R * hit.normal;
    v_wall = wall.velocity_at(hit.point) + wall.driven_velocity;
  }
  return v_wall;
}

/// The angular velocity of the wall's surface at a hit of geometry g (the wall's `omega`, but
/// none for a deforming mesh and the rod's own for a rod belt).
template <class G>
[[gnu::always_inline]] inline Vec3 wall_omega_at_hit(const G& g, const WallHit& hit,
                                                     const Vec3& omega)
{
  Vec3 om = omega;
  if constexpr (std::is_same_v<G, MeshGeometry>)
  {
    if (g.externally_driven) // a deforming surface has no single angular velocity
      om = Vec3{};
  }
  if constexpr (std::is_same_v<G, RodBeltGeometry>)
    om = hit.omega;
  return om;
}

template <class Law>
void wall_forces(const Law& law, ParticleStore& p, Wall& wall, int wall_material,
                 const MaterialTable& mt, std::int64_t& wall_contacts)
{
  WallHistory& old = wall.history;
  WallHistory& next = wall.history_next;
  next.clear();
  next.width = old.width = Law::history_size;
  wall.touched.clear();
  wall.mesh_hits.clear();
  std::size_t cursor = 0;
  const Vec3 omega = wall.pose().omega;
  WallHit hits[max_wall_hits];
  if (!wall.collides || (wall.is_mesh() && wall.cand_tri.empty())) // no owned particle near
  {
    std::swap(old, next);
    return;
  }
  std::visit(
      [&](auto& g) {
        using G = std::decay_t<decltype(g)>;
        // Bounded primitives visit their candidate spheres (ascending, as the full loop would).
        const std::vector<std::uint32_t>* cand = nullptr;
        if constexpr (!std::is_same_v<G, MeshGeometry>)
          cand = wall.sphere_candidates(p.n_owned);
        const std::size_t n_visit = cand ? cand->size() : p.n_owned;
        for (std::size_t c = 0; c < n_visit; ++c)
        {
          const std::size_t i = cand ? (*cand)[c] : c;
          const double r = p.radius[i];
          const Vec3 xi = p.x[i];
          if constexpr (!std::is_same_v<G, MeshGeometry>)
            if (!wall.may_touch(xi, r)) // outside the wall's bounding box by more than r
              continue;
          const int n_hits = wall_hits(g, wall, i, xi, r, hits);
          if (n_hits == 0)
            continue;
          if (wall.record_touches)
            wall.touched.push_back(static_cast<std::uint32_t>(i));
          const PairProperties& pp = mt(p.material[i], wall_material);
          for (int k = 0; k < n_hits; ++k)
          {
            WallHit hit = hits[k];
            const Vec3 v_wall = wall_velocity_at_hit(g, wall, hit);
            double* h = carry_history(old, cursor, next, static_cast<std::uint32_t>(i), hit.element);
            MeshGeometry* mesh = nullptr;
            if constexpr (std::is_same_v<G, MeshGeometry>)
              mesh = &g;
            const Vec3 om = wall_omega_at_hit(g, hit, omega);
            wall_contact(law, p, wall, pp, i, hit, v_wall, om, h, mesh);
            ++wall_contacts;
          }
        }
      },
      wall.geometry());
  std::swap(old, next);
}
} // namespace

DemSolver::DemSolver(MPI_Comm comm, const SolverParameters& params, const DomainParameters& domain,
                     MaterialTable materials, std::vector<Wall> walls)
    : comm_(comm), params_(params), domain_(domain), dec_(domain_, [&] {
        int s;
        MPI_Comm_size(comm, &s);
        return s;
      }()),
      materials_(std::move(materials)), walls_(std::move(walls)), halo_(comm)
{
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &n_ranks_);
  sunk_.assign(params_.sinks.size(), 0);
  if (!params_.sinks.empty())
  {
    if (domain_.periodic(0) && domain_.periodic(1) && domain_.periodic(2))
      throw std::invalid_argument("DemSolver: sinks need a non-periodic direction (a sunk sphere "
                                  "leaves the domain through it)");
    for (const auto& sink : params_.sinks)
    {
      if (sink.empty())
        throw std::invalid_argument("DemSolver: a sink without half-spaces would take every sphere");
      for (const auto& h : sink)
        if (!(norm2(h.normal) > 0) || !std::isfinite(norm2(h.normal)) || !std::isfinite(norm2(h.point)))
          throw std::invalid_argument("DemSolver: a sink half-space needs a finite point and a "
                                      "finite non-zero normal");
    }
  }
  if (!(params_.time_step > 0))
    throw std::invalid_argument("DemSolver: time step must be > 0");
  params_.contact.dt = params_.time_step;
  bool adaptive = false;
  for (int m = 0; m < materials_.size(); ++m)
    adaptive = adaptive || materials_.material(m).impact.type != ImpactLaw::Type::off;
  if (adaptive)
    params_.contact.beta_table =
        BetaTable::shared(materials_.restitution_mapping(), params_.contact.limit_normal_force);
  model_ = make_contact_model(params_.normal_model, params_.rolling_model, adaptive, params_.contact);
  nlist_.history_width = history_size(model_);
  contact_width_ = nlist_.history_width; // wall contacts: the contact law's history only
  if (params_.bonds.enabled())
  {
    params_.bonds.validate();
    if (params_.bonds.n_materials != materials_.size())
      throw std::invalid_argument("DemSolver: the bond class table must cover all " +
                                  std::to_string(materials_.size()) + " materials");
    bond_slot0_ = nlist_.history_width; // bond state after the contact law's history
    nlist_.history_width += bond_slot::count;
    bonds_formed_.assign(params_.bonds.classes.size(), 0);
    bonds_broken_.assign(params_.bonds.classes.size(), 0);
    dormant_.width = nlist_.history_width;
  }
  for (auto& w : walls_)
    w.history.width = w.history_next.width = contact_width_;
  pending_pairs_.width = nlist_.history_width;
  pending_walls_.width = contact_width_;
}

void DemSolver::add_particles(const ParticleStore& fresh)
{
  if (set_up_)
    throw std::logic_error("DemSolver::add_particles after setup()");
  // Keep the ones inside this rank's box (each particle lands on exactly one rank).
  ParticleStore mine = std::move(p_);
  mine.resize(mine.n_owned);
  for (std::size_t k = 0; k < fresh.size(); ++k)
  {
    const Vec3 x = domain_.wrap(fresh.x[k]);
    if (!domain_.outside(x) && dec_.owner(x) == rank_)
    {
      mine.push_back_from(fresh, k);
      mine.x.back() = x;
    }
  }
  mine.n_owned = mine.size();
  p_ = std::move(mine);
}

void DemSolver::add_clumps(const BodyStore& fresh, const ParticleStore& members)
{
  if (set_up_)
    throw std::logic_error("DemSolver::add_clumps after setup()");
  for (std::size_t k = 0; k < fresh.size(); ++k)
  {
    const Vec3 x = domain_.wrap(fresh.X[k]);
    if (!domain_.outside(x) && dec_.owner(x) == rank_)
    {
      bodies_.append(fresh, k);
      bodies_.X.back() = x;
    }
  }
  bodies_.sort_by_id();
  p_.resize(p_.n_owned);
  for (std::size_t i = 0; i < members.size(); ++i)
    if (const std::int64_t k = bodies_.find(members.clump[i]); k >= 0)
    {
      p_.push_back_from(members, i);
      p_.x.back() = bodies_.X[k] + bodies_.q[k].rotate(members.body_offset[i]);
    }
  p_.n_owned = p_.size();
  // Owned spheres sorted by global id (as after every migration).
  std::vector<std::size_t> order(p_.n_owned);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p_.gid[a] < p_.gid[b]; });
  p_.permute(0, order);
  link_members();
  place_members(true);
}

void DemSolver::link_members()
{
  member_arm_valid_ = false; // the member indices change
  body_of_.assign(p_.n_owned, -1);
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    if (p_.clump[i] != 0)
    {
      body_of_[i] = static_cast<std::int32_t>(bodies_.find(p_.clump[i]));
      if (body_of_[i] < 0)
        throw std::logic_error("clump member without its clump on this rank");
    }
}

void DemSolver::place_members(bool positions)
{
  // x_i = X + q r_i, v_i = V + omega x (x_i - X), omega_i = omega (rigid-body kinematics).
  if (bodies_.size() == 0)
    return; // free spheres only: no pass over them, no arms kept
  std::vector<Vec3>& omega = body_omega_; // scratch kept between steps: no allocation per step
  omega.resize(bodies_.size());
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    omega[k] = bodies_.omega(k);
  const bool reuse = !positions && member_arm_valid_ && member_arm_.size() == p_.n_owned;
  member_arm_.resize(p_.n_owned);
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    if (const std::int32_t k = body_of_[i]; k >= 0)
    {
      const Vec3 r = reuse ? member_arm_[i] : bodies_.q[k].rotate(p_.body_offset[i]);
      member_arm_[i] = r;
      if (positions)
        p_.x[i] = bodies_.X[k] + r;
      p_.v[i] = bodies_.V[k] + cross(omega[k], r);
      p_.w[i] = omega[k];
    }
  member_arm_valid_ = positions; // a velocity pass uses the arms once: q turns in the next step
}

double DemSolver::ghost_cutoff()
{
  // Members may sit up to their offset outside their rank's box (the clump's centre decides the
  // owner), so the ghost range grows by the largest member offset. With bonds it grows by the bond
  // reach too: an intact bond's gap never exceeds BondParameters::reach (a bond found beyond its
  // max_intact_gap breaks), so both members of every bond are present wherever one is owned.
  double local[2] = {0, 0};
  for (std::size_t i = 0; i < p_.n_owned; ++i)
  {
    local[0] = std::max(local[0], p_.radius[i]);
    if (p_.clump[i] != 0)
      local[1] = std::max(local[1], norm(p_.body_offset[i]));
  }
  double g[2] = {0, 0};
  MPI_Allreduce(local, g, 2, MPI_DOUBLE, MPI_MAX, comm_);
  // Bonded pairs interact up to the bond reach beyond contact (BondParameters::reach).
  bond_reach_ = params_.bonds.enabled() ? params_.bonds.reach(g[0]) : 0.0;
  return 2.0 * g[0] + params_.skin + g[1] + bond_reach_;
}

std::int64_t DemSolver::migrate_clumps(std::vector<int>& member_dest)
{
  // Each clump goes to the rank owning its (wrapped) centre of mass, its members with it; a clump
  // whose centre left a non-periodic side is removed with its members.
  std::vector<int> body_dest(bodies_.size());
  std::vector<Vec3> wrap_shift(bodies_.size());
  for (std::size_t k = 0; k < bodies_.size(); ++k)
  {
    const Vec3 xw = domain_.wrap(bodies_.X[k]);
    wrap_shift[k] = xw - bodies_.X[k];
    bodies_.X[k] = xw;
    body_dest[k] = domain_.outside(xw) ? -1 : dec_.owner(xw);
  }
  member_dest.assign(p_.n_owned, -1);
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    if (const std::int32_t k = body_of_[i]; k >= 0)
    {
      p_.x[i] += wrap_shift[k];
      member_dest[i] = body_dest[k];
    }
  std::vector<std::vector<double>> out(n_ranks_);
  BodyStore keep;
  for (std::size_t k = 0; k < bodies_.size(); ++k)
  {
    if (body_dest[k] == rank_)
      keep.append(bodies_, k);
    else if (body_dest[k] >= 0)
      bodies_.pack(k, out[body_dest[k]]);
  }
  std::vector<int> counts;
  const std::vector<double> in = halo_.exchange(out, counts);
  for (std::size_t o = 0; o + BodyStore::slots <= in.size(); o += BodyStore::slots)
    keep.unpack(in.data() + o);
  keep.sort_by_id();
  bodies_ = std::move(keep);
  return static_cast<std::int64_t>(std::count(body_dest.begin(), body_dest.end(), -1));
}

std::int64_t DemSolver::remove_free_spheres_before_setup(
    const std::function<bool(const Vec3& x, double r)>& remove)
{
  if (set_up_)
    throw std::logic_error("DemSolver::remove_free_spheres_before_setup after setup()");
  // Moved beyond the upper face of every non-periodic direction: the setup's migration drops
  // them (remove_sunk() does the same).
  Vec3 outside = domain_.box().hi;
  for (int d = 0; d < 3; ++d)
    if (!domain_.periodic(d))
      outside[d] += 1.0;
  std::int64_t local = 0, global = 0;
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    if (p_.clump[i] == 0 && remove(p_.x[i], p_.radius[i]))
    {
      p_.x[i] = outside;
      ++local;
    }
  MPI_Allreduce(&local, &global, 1, MPI_INT64_T, MPI_SUM, comm_);
  return global;
}

void DemSolver::setup()
{
  link_members();
  const double cutoff = ghost_cutoff();
  for (int d = 0; d < 3; ++d)
    if (domain_.periodic(d) && domain_.length()[d] < 2.0 * cutoff)
      throw std::invalid_argument("the periodic box length along axis " + std::to_string(d) +
                                  " must be at least twice the interaction range (" +
                                  std::to_string(2 * cutoff) + " m)");
  carry_rods(); // the walls' positions of setup time (an observer may have set carriers)
  rebuild(true);
  if (!restarted_)
  {
    compute_forces();
    notify_after_forces();
  }
  set_up_ = true;
}

void DemSolver::add_observer(StepObserver& observer)
{
  if (std::find(observers_.begin(), observers_.end(), &observer) != observers_.end())
    throw std::logic_error("DemSolver::add_observer: this observer was already added");
  observers_.push_back(&observer);
}

void DemSolver::remove_observer(const StepObserver& observer)
{
  observers_.erase(std::remove(observers_.begin(), observers_.end(), &observer), observers_.end());
}

void DemSolver::notify_after_forces()
{
  for (StepObserver* o : observers_)
    o->after_forces(*this);
}

// A rebuild: collect the contact histories, rebalance if due, remove the spheres in sinks,
// migrate, rebuild ghosts and the pair list (histories restored), then the walls' histories and
// mesh candidates. The phases below run in this order on every rank.
void DemSolver::rebuild(bool force_balance, bool bond_formation)
{
  member_arm_valid_ = false; // the owned particles are reordered
  HistoryRecords pairs, wrec;
  if (set_up_ || !restarted_)
  {
    pairs.width = nlist_.history_width;
    wrec.width = contact_width_;
    collect_history(pairs, wrec);
  }
  else
  {
    pairs = std::move(pending_pairs_);
    wrec = std::move(pending_walls_);
  }
  nlist_.release(); // its states are in `pairs` now; the new list is built after migration
  p_.resize(p_.n_owned);
  balance_load(force_balance);
  remove_sunk();
  const std::vector<GlobalId> gone = migrate(pairs, wrec);
  const double cutoff = ghost_cutoff(); // collective
  halo_.build_ghosts(p_, domain_, dec_, cutoff);
  build_pair_list(pairs, bond_formation, gone);
  restore_wall_histories(wrec);
  x_ref_.assign(p_.x.begin(), p_.x.begin() + static_cast<std::ptrdiff_t>(p_.n_owned));
  // Until the next rebuild no sphere moves more than skin / 2 from x_ref_ (step()'s criterion;
  // sunk spheres, which do not trigger it, drop the lists when they stray).
  for (auto& w : walls_)
    w.set_sphere_candidates(p_.x, p_.radius, p_.n_owned, 0.5 * params_.skin);
  contacts_of_.assign(p_.n_owned, 0);
  ++rebuilds_;
  last_rebuild_step_ = step_;
}

void DemSolver::balance_load(bool force_balance)
{
  // Recursive bisection on particle counts or contact-weighted costs.
  const bool due = params_.balance_interval > 0 && step_ - last_balance_ >= params_.balance_interval;
  if (n_ranks_ <= 1 || !(force_balance || due))
    return;
  std::vector<double> weight(p_.n_owned, 1.0);
  if (params_.balance_weight == SolverParameters::BalanceWeight::contacts && contacts_of_.size() == p_.n_owned)
    for (std::size_t i = 0; i < p_.n_owned; ++i)
      weight[i] += contacts_of_[i];
  double local = std::accumulate(weight.begin(), weight.end(), 0.0), mx = 0, sum = 0;
  MPI_Allreduce(&local, &mx, 1, MPI_DOUBLE, MPI_MAX, comm_);
  MPI_Allreduce(&local, &sum, 1, MPI_DOUBLE, MPI_SUM, comm_);
  if (force_balance || mx > params_.balance_tolerance * sum / n_ranks_)
  {
    std::vector<Vec3> wrapped(p_.n_owned);
    for (std::size_t i = 0; i < p_.n_owned; ++i)
      wrapped[i] = domain_.wrap(p_.x[i]);
    dec_.balance(domain_, wrapped, weight, p_.n_owned, comm_);
    ++rebalances_;
  }
  last_balance_ = step_;
}

void DemSolver::remove_sunk()
{
  // Free spheres inside a sink leave the run like spheres outside the domain (moved out of the
  // box, the migration drops them), counted per sink.
  if (params_.sinks.empty())
    return;
  std::vector<std::int64_t> local(params_.sinks.size(), 0), global(params_.sinks.size(), 0);
  Vec3 outside = domain_.box().hi; // beyond the upper face of every non-periodic direction
  for (int d = 0; d < 3; ++d)
    if (!domain_.periodic(d))
      outside[d] += 1.0;
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    if (p_.clump[i] == 0)
      if (const int k = sink_of(p_.x[i]); k >= 0)
      {
        p_.x[i] = outside;
        ++local[static_cast<std::size_t>(k)];
      }
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_INT64_T, MPI_SUM, comm_);
  sunk_.resize(params_.sinks.size(), 0);
  for (std::size_t k = 0; k < global.size(); ++k)
    sunk_[k] += global[k];
}

std::vector<GlobalId> DemSolver::migrate(HistoryRecords& pairs, HistoryRecords& wrec)
{
  std::vector<int> member_dest;
  const std::int64_t clumps_dropped = migrate_clumps(member_dest);
  std::int64_t members_dropped = 0;
  for (std::size_t i = 0; i < member_dest.size(); ++i)
    members_dropped += p_.clump[i] != 0 && member_dest[i] < 0;
  std::vector<GlobalId> gone; // particles that left the run here (bonds: dormant records pruned)
  const std::size_t dropped =
      halo_.migrate(p_, {&pairs, &wrec}, domain_, dec_, member_dest, bond_slot0_ >= 0 ? &gone : nullptr);
  link_members();
  // Removed bodies: free spheres, and whole clumps (a clump counts once, not per member sphere).
  std::int64_t d = static_cast<std::int64_t>(dropped) - members_dropped + clumps_dropped, dg = 0;
  MPI_Allreduce(&d, &dg, 1, MPI_INT64_T, MPI_SUM, comm_);
  dropped_ += dg;
  if (bond_slot0_ >= 0 && dg > 0) // every rank needs the ids: partners of its dormant records
  {
    gone = allgather(gone, comm_);
    std::sort(gone.begin(), gone.end());
  }
  return gone;
}

void DemSolver::build_pair_list(HistoryRecords& pairs, bool bond_formation, const std::vector<GlobalId>& gone)
{
  if (bond_slot0_ < 0)
  {
    nlist_.build(p_, params_.skin);
    nlist_.restore_history(p_, pairs);
    return;
  }
  nlist_.build(p_, params_.skin,
               BondReach{bond_reach_, bond_formation, &pairs, bond_slot0_ + bond_slot::state, &params_.bonds});
  std::vector<char> used;
  nlist_.restore_history(p_, pairs, &used);
  // Records of bonds whose pair is not listed (broken and drifted apart) stay as dormant broken
  // bonds, so that the pair is never bonded again unless asked; those whose partner has just
  // left the run go (it cannot come back), so that the records do not accumulate.
  dormant_.clear();
  dormant_.width = pairs.width;
  std::vector<double> h(static_cast<std::size_t>(pairs.width), 0.0); // contact state: none
  break_bond(h.data() + bond_slot0_);
  for (std::size_t r = 0; r < pairs.size(); ++r)
    if (!used[r] && pairs.data[r * pairs.width + bond_slot0_ + bond_slot::state] != 0.0 &&
        !std::binary_search(gone.begin(), gone.end(), static_cast<GlobalId>(pairs.key[r])))
      dormant_.push_back(pairs.owner[r], pairs.key[r], h.data());
}

void DemSolver::restore_wall_histories(const HistoryRecords& wrec)
{
  // A wall record's key holds the wall index (high 32 bits) and the element (low 32 bits).
  for (std::size_t w = 0; w < walls_.size(); ++w)
  {
    WallHistory& h = walls_[w].history;
    h.clear();
    h.width = contact_width_;
    for (std::size_t r = 0; r < wrec.size(); ++r)
      if ((wrec.key[r] >> 32) == static_cast<std::int64_t>(w))
      {
        const std::int64_t i = find_owned(p_, wrec.owner[r]);
        if (i < 0)
          continue;
        h.owner.push_back(static_cast<std::uint32_t>(i));
        h.element.push_back(static_cast<std::int32_t>(wrec.key[r] & 0xffffffff));
        h.data.insert(h.data.end(), wrec.data.begin() + r * wrec.width,
                      wrec.data.begin() + (r + 1) * wrec.width);
      }
    if (walls_[w].is_mesh())
      build_mesh_candidates(walls_[w]);
  }
}

int DemSolver::sink_of(const Vec3& x) const
{
  for (std::size_t k = 0; k < params_.sinks.size(); ++k)
  {
    bool inside = true;
    for (const auto& h : params_.sinks[k])
      inside = inside && dot(x - h.point, h.normal) < 0.0;
    if (inside)
      return static_cast<int>(k);
  }
  return -1;
}

void DemSolver::collect_history(HistoryRecords& pairs, HistoryRecords& wrec) const
{
  pairs.width = nlist_.history_width;
  wrec.width = contact_width_;
  nlist_.save_history(p_, pairs);
  for (std::size_t r = 0; r < dormant_.size(); ++r)
    pairs.push_back(dormant_.owner[r], dormant_.key[r], dormant_.data.data() + r * dormant_.width);
  for (std::size_t w = 0; w < walls_.size(); ++w)
  {
    const WallHistory& h = walls_[w].history;
    for (std::size_t k = 0; k < h.size(); ++k)
      wrec.push_back(p_.gid[h.owner[k]], wall_key(static_cast<int>(w), h.element[k]),
                     h.data.data() + k * h.width);
  }
}

void DemSolver::restore(std::int64_t step, std::int64_t dropped, ParticleStore owned,
                        BodyStore bodies, HistoryRecords pairs, HistoryRecords walls)
{
  step_ = step;
  last_balance_ = step;
  dropped_ = dropped;
  p_ = std::move(owned);
  p_.n_owned = p_.size();
  bodies_ = std::move(bodies);
  bodies_.sort_by_id();
  link_members();
  pending_pairs_ = std::move(pairs);
  pending_walls_ = std::move(walls);
  restarted_ = true;
  for (auto& w : walls_)
    w.move_to(time());
  carry_rods();
}

void DemSolver::triangle_boxes(const MeshGeometry& m, MeshBins& bins)
{
  bins.tri_lo.resize(m.triangles.size());
  bins.tri_hi.resize(m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
  {
    const Vec3 &a = m.vertices[m.triangles[t][0]], &b = m.vertices[m.triangles[t][1]],
               &c = m.vertices[m.triangles[t][2]];
    bins.tri_lo[t] = {std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}), std::min({a.z, b.z, c.z})};
    bins.tri_hi[t] = {std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y}), std::max({a.z, b.z, c.z})};
  }
}

void DemSolver::bin_mesh(const MeshGeometry& m, const double reach, const double margin,
                         MeshBins& bins)
{
  // Uniform grid over the mesh's bounding box, triangles binned by their boxes expanded by the
  // reach plus the margin: while no vertex moves farther than the margin, every triangle within
  // the reach of a point is still in the point's cell.
  const double grow = reach + margin;
  Box& bb = bins.box;
  m.bounds(bb.lo, bb.hi);
  for (int k = 0; k < 3; ++k)
    bb.lo[k] -= grow, bb.hi[k] += grow;
  for (int k = 0; k < 3; ++k)
  {
    const double e = bb.hi[k] - bb.lo[k];
    bins.dims[k] = std::clamp(static_cast<int>(e / std::max(2.0 * reach, 1e-12)), 1, 48);
    bins.h[k] = e / bins.dims[k];
  }
  const int* dims = bins.dims;
  const std::size_t n_cells = std::size_t(dims[0]) * dims[1] * dims[2];
  triangle_boxes(m, bins);
  // Cells touched by triangle t's box expanded by the reach.
  const auto for_cells = [&](std::size_t t, auto&& f) {
    int c0[3], c1[3];
    for (int k = 0; k < 3; ++k)
    {
      c0[k] = std::clamp(static_cast<int>((bins.tri_lo[t][k] - grow - bb.lo[k]) / bins.h[k]), 0, dims[k] - 1);
      c1[k] = std::clamp(static_cast<int>((bins.tri_hi[t][k] + grow - bb.lo[k]) / bins.h[k]), 0, dims[k] - 1);
    }
    for (int z = c0[2]; z <= c1[2]; ++z)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int x = c0[0]; x <= c1[0]; ++x)
          f((std::size_t(z) * dims[1] + y) * dims[0] + x);
  };
  // Triangles per cell in compressed rows (a count pass, then a fill pass in triangle order).
  bins.start.assign(n_cells + 1, 0);
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for_cells(t, [&](std::size_t cell) { ++bins.start[cell + 1]; });
  for (std::size_t cell = 0; cell < n_cells; ++cell)
    bins.start[cell + 1] += bins.start[cell];
  bins.tri.resize(bins.start[n_cells]);
  bins.cursor.assign(bins.start.begin(), bins.start.end() - 1);
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for_cells(t, [&](std::size_t cell) { bins.tri[bins.cursor[cell]++] = static_cast<std::int32_t>(t); });
  bins.reach = reach;
  bins.margin = margin;
  if (margin > 0)
    bins.vertices = m.vertices;
}

bool DemSolver::bins_valid(const Wall& w, const double reach, const MeshBins& bins)
{
  const MeshGeometry& m = w.mesh();
  if (bins.reach != reach || bins.tri_lo.size() != m.triangles.size())
    return false;
  if (w.motion().type == Kinematics::Type::fixed && !m.externally_driven)
    return true; // a mesh at rest
  if (bins.vertices.size() != m.vertices.size())
    return false;
  const double limit2 = bins.margin * bins.margin;
  for (std::size_t k = 0; k < m.vertices.size(); ++k)
    if (norm2(m.vertices[k] - bins.vertices[k]) > limit2)
      return false;
  return true;
}

void DemSolver::build_mesh_candidates(Wall& w)
{
  MeshGeometry& m = w.mesh();
  w.cand_start.assign(p_.n_owned + 1, 0);
  w.cand_tri.clear();
  if (!w.collides) // a rod carrier: touched by no particle
    return;
  double r_max = 0;
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    r_max = std::max(r_max, p_.radius[i]);
  const double reach = r_max + params_.skin;
  // A mesh that never moves keeps its bins while the reach is the same; a moving one (a
  // prescribed motion, or driven by the coupling) is binned with a margin of one reach and
  // binned again once a vertex has moved farther than that.
  const std::size_t index = static_cast<std::size_t>(&w - walls_.data());
  if (mesh_bins_.size() != walls_.size())
    mesh_bins_.resize(walls_.size());
  MeshBins& bins = mesh_bins_[index];
  const bool at_rest = w.motion().type == Kinematics::Type::fixed && !m.externally_driven;
  if (!bins_valid(w, reach, bins))
    bin_mesh(m, reach, at_rest ? 0.0 : reach, bins);
  else if (!at_rest)
    triangle_boxes(m, bins); // the boxes of now, for the box test below
  const Box& bb = bins.box;
  for (std::size_t i = 0; i < p_.n_owned; ++i)
  {
    const Vec3& x = p_.x[i];
    if (bb.distance(x) == 0.0)
    {
      int c[3];
      for (int k = 0; k < 3; ++k)
        c[k] = std::clamp(static_cast<int>((x[k] - bb.lo[k]) / bins.h[k]), 0, bins.dims[k] - 1);
      const std::size_t cell = (std::size_t(c[2]) * bins.dims[1] + c[1]) * bins.dims[0] + c[0];
      const double r = p_.radius[i] + params_.skin;
      for (std::uint32_t e = bins.start[cell]; e < bins.start[cell + 1]; ++e)
      {
        // A triangle within r of x has its box within r of x in every coordinate: the box test
        // rejects only triangles the exact test would (the same candidates, fewer queries).
        const std::int32_t t = bins.tri[e];
        const Vec3 &lo = bins.tri_lo[t], &hi = bins.tri_hi[t];
        if (x.x < lo.x - r || x.x > hi.x + r || x.y < lo.y - r || x.y > hi.y + r ||
            x.z < lo.z - r || x.z > hi.z + r)
          continue;
        if (m.closest_on_triangle(x, t).distance < r)
          w.cand_tri.push_back(t);
      }
    }
    w.cand_start[i + 1] = static_cast<std::uint32_t>(w.cand_tri.size());
  }
  w.mark_reference();
}

void DemSolver::compute_forces()
{
  const std::size_t n = p_.size();
  std::fill(p_.f.begin(), p_.f.begin() + static_cast<std::ptrdiff_t>(n), Vec3{});
  std::fill(p_.t.begin(), p_.t.begin() + static_cast<std::ptrdiff_t>(n), Vec3{});
  local_contacts_ = 0;
  local_wall_contacts_ = 0;
  local_max_overlap_ratio_ = 0;
  const bool count = params_.balance_weight == SolverParameters::BalanceWeight::contacts;
  if (count)
    std::fill(contacts_of_.begin(), contacts_of_.end(), 0);
  for (auto& w : walls_)
  {
    w.force = {}, w.torque = {};
    w.force_fixed = {}, w.torque_fixed = {};
    if (w.is_mesh())
      std::fill(w.mesh().vertex_forces.begin(), w.mesh().vertex_forces.end(), Vec3{});
  }
  std::visit(
      [&](const auto& law) {
        if (bond_slot0_ < 0)
        {
          PairTally tally{local_contacts_, local_max_overlap_ratio_, count ? &contacts_of_ : nullptr,
                          p_.n_owned};
          contact_forces(law, p_, nlist_, materials_, tally);
        }
        else
          pair_forces<std::decay_t<decltype(law)>, true>(
              law, p_, nlist_, materials_, local_contacts_, local_max_overlap_ratio_,
              count ? &contacts_of_ : nullptr, params_.bonds, params_.time_step, bonds_broken_.data());
        for (auto& w : walls_)
          wall_forces(law, p_, w, w.material(), materials_, local_wall_contacts_);
      },
      model_);
  hand_rod_hits_to_carriers();
  // Gravity last, after all contact forces (fixed summation order). Clump members carry no
  // gravity of their own: their clump's weight acts at its centre of mass.
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    if (body_of_[i] < 0)
      p_.f[i] += p_.mass[i] * params_.gravity;
  // Sum the members' contact forces onto their clumps: F = sum f_i, T = sum (x_i - X) x f_i + t_i,
  // in ascending member id (the owned order), then the clump's weight.
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    bodies_.F[k] = {}, bodies_.T[k] = {};
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    if (const std::int32_t k = body_of_[i]; k >= 0)
    {
      bodies_.F[k] += p_.f[i];
      bodies_.T[k] += cross(p_.x[i] - bodies_.X[k], p_.f[i]) + p_.t[i];
    }
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    bodies_.F[k] += bodies_.mass[k] * params_.gravity;
}

bool DemSolver::rebuild_due()
{
  // Due when any particle moved more than skin/2 since the last build or left the box (collective).
  double crit = 0;
  const double limit2 = 0.25 * params_.skin * params_.skin;
  const Box& gb = domain_.box();
  for (std::size_t i = 0; i < p_.n_owned; ++i)
  {
    if (body_of_[i] < 0 && !params_.sinks.empty() && sink_of(p_.x[i]) >= 0)
    {
      // sunk: leaves at the next rebuild, whatever triggers it, and triggers none; but a sunk
      // sphere that strays beyond skin / 2 may reach walls whose candidate lists lack it
      if (norm2(p_.x[i] - x_ref_[i]) > limit2)
        for (auto& w : walls_)
          w.drop_sphere_candidates();
      continue;
    }
    crit = std::max(crit, norm2(p_.x[i] - x_ref_[i]) / limit2);
    if (body_of_[i] < 0 && !gb.contains(p_.x[i]))
      crit = 2.0;
  }
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    if (!gb.contains(bodies_.X[k]))
      crit = 2.0;
  double g = 0;
  MPI_Allreduce(&crit, &g, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return g > 1.0;
}

void DemSolver::step()
{
  const double dt = params_.time_step;
  const double half = 0.5 * dt;
  // Velocity Verlet (Swope et al. 1982), first half: v(t+dt/2) = v(t) + dt/2 F(t)/m,
  // x(t+dt) = x(t) + dt v(t+dt/2); the same for omega with I = 2/5 m R^2 (spheres).
  for (std::size_t i = 0; i < p_.n_owned; ++i)
  {
    if (body_of_[i] >= 0)
      continue; // clump members move with their clump
    p_.v[i] += (half * p_.inv_mass[i]) * p_.f[i];
    p_.w[i] += (half * p_.inv_inertia[i]) * p_.t[i];
    p_.x[i] += dt * p_.v[i];
  }
  // Clumps: V(t+dt/2) = V + dt/2 F/M, L_b += dt/2 q^-1 T, X += dt V, then the free rotation.
  for (std::size_t k = 0; k < bodies_.size(); ++k)
  {
    bodies_.V[k] += (half / bodies_.mass[k]) * bodies_.F[k];
    bodies_.L[k] += half * bodies_.q[k].unrotate(bodies_.T[k]);
    bodies_.X[k] += dt * bodies_.V[k];
    rotate_free(bodies_.q[k], bodies_.L[k], bodies_.inertia[k], dt);
  }
  place_members(true);
  ++step_;
  const double t = time();
  for (StepObserver* o : observers_)
    o->before_wall_update(*this, t);
  for (auto& w : walls_)
    w.move_to(t);
  carry_rods();

  if (rebuild_due())
    rebuild(false);
  else
  {
    halo_.update_ghosts(p_);
    for (auto& w : walls_)
      if (w.is_mesh() && w.max_displacement_since_reference() > 0.5 * params_.skin)
        build_mesh_candidates(w);
  }

  compute_forces();
  notify_after_forces();

  // Second half: v(t+dt) = v(t+dt/2) + dt/2 F(t+dt)/m.
  for (std::size_t i = 0; i < p_.n_owned; ++i)
  {
    if (body_of_[i] >= 0)
      continue;
    p_.v[i] += (half * p_.inv_mass[i]) * p_.f[i];
    p_.w[i] += (half * p_.inv_inertia[i]) * p_.t[i];
  }
  for (std::size_t k = 0; k < bodies_.size(); ++k)
  {
    bodies_.V[k] += (half / bodies_.mass[k]) * bodies_.F[k];
    bodies_.L[k] += half * bodies_.q[k].unrotate(bodies_.T[k]);
  }
  place_members(false);
  for (StepObserver* o : observers_)
    o->end_of_step(*this);
}

SolverStats DemSolver::stats()
{
  SolverStats s;
  // Kinetic energies E_t = sum m v^2 / 2, E_r = sum w.I.w / 2 (free spheres; clumps from their
  // angular momentum L in the body frame, sum L_i^2 / (2 I_i)), summed rank-independently
  // (fixed_point_sum.h): one MPI_MAX for the scale, then integers.
  const auto each_energy = [&](auto&& f)
  {
    for (std::size_t i = 0; i < p_.n_owned; ++i)
      if (body_of_[i] < 0)
        f(0.5 * p_.mass[i] * norm2(p_.v[i]), 0.5 / p_.inv_inertia[i] * norm2(p_.w[i]));
    for (std::size_t k = 0; k < bodies_.size(); ++k)
    {
      const Vec3 &L = bodies_.L[k], &I = bodies_.inertia[k];
      f(0.5 * bodies_.mass[k] * norm2(bodies_.V[k]),
        0.5 * (L.x * L.x / I.x + L.y * L.y / I.y + L.z * L.z / I.z));
    }
  };
  const double inf = std::numeric_limits<double>::infinity();
  double mx[3] = {local_max_overlap_ratio_, 0, 0}, mg[3];
  each_energy(
      [&](double et, double er)
      {
        mx[1] = std::isfinite(et) ? std::max(mx[1], et) : inf;
        mx[2] = std::isfinite(er) ? std::max(mx[2], er) : inf;
      });
  MPI_Allreduce(mx, mg, 3, MPI_DOUBLE, MPI_MAX, comm_);
  FixedPointSum et(mg[1]), er(mg[2]);
  each_energy([&](double a, double b) { et.add(a), er.add(b); });
  std::int64_t free_spheres = 0;
  for (std::size_t i = 0; i < p_.n_owned; ++i)
    free_spheres += body_of_[i] < 0;
  std::int64_t c[7] = {free_spheres + static_cast<std::int64_t>(bodies_.size()),
                       local_contacts_,
                       local_wall_contacts_,
                       et.hi,
                       et.lo,
                       er.hi,
                       er.lo};
  std::int64_t cg[7];
  MPI_Allreduce(c, cg, 7, MPI_INT64_T, MPI_SUM, comm_);
  const double mo = mg[0];
  // Wall totals from the per-contact fixed-point copies: integer sums, so bitwise the same at any
  // rank count (a sum of the per-rank double partials rounds differently per decomposition).
  std::vector<std::int64_t> fixed_local(6 * walls_.size()), fixed_global(6 * walls_.size());
  for (std::size_t k = 0; k < walls_.size(); ++k)
    for (int d = 0; d < 3; ++d)
      fixed_local[6 * k + d] = walls_[k].force_fixed[d], fixed_local[6 * k + 3 + d] = walls_[k].torque_fixed[d];
  MPI_Allreduce(fixed_local.data(), fixed_global.data(), static_cast<int>(fixed_local.size()),
                MPI_INT64_T, MPI_SUM, comm_);
  const auto unfix = [](std::int64_t v) { return static_cast<double>(v) / Wall::force_fixed_scale; };
  for (std::size_t k = 0; k < walls_.size(); ++k)
  {
    const std::int64_t* g = &fixed_global[6 * k];
    walls_[k].total_force = {unfix(g[0]), unfix(g[1]), unfix(g[2])};
    walls_[k].total_torque = {unfix(g[3]), unfix(g[4]), unfix(g[5])};
  }
  const double eg[2] = {et.value(cg[3], cg[4]), er.value(cg[5], cg[6])};
  s.particles = cg[0], s.contacts = cg[1], s.wall_contacts = cg[2];
  s.kinetic_translational = eg[0], s.kinetic_rotational = eg[1];
  s.max_overlap_ratio = mo;
  if (params_.bonds.enabled())
    s.bonds = bond_counts();
  return s;
}

std::vector<std::int64_t> DemSolver::form_bonds(bool reform_broken)
{
  return form_bonds(reform_broken, BondFilter{});
}

std::vector<DemSolver::PairGap> DemSolver::local_pairs(double max_gap) const
{
  std::vector<PairGap> out;
  for (std::size_t k = 0; k < nlist_.size(); ++k)
  {
    const std::uint32_t i = nlist_.a[k], j = nlist_.b[k];
    if (!p_.is_owned(i))
      continue;
    Vec3 d = p_.x[j] - p_.x[i];
    if (nlist_.periodic[k])
      d += p_.shift[j] - p_.shift[i];
    const double gap = std::sqrt(norm2(d)) - p_.radius[i] - p_.radius[j];
    if (gap < max_gap)
      out.push_back({p_.gid[i], p_.gid[j], p_.material[i], p_.material[j], p_.radius[i], p_.radius[j], gap});
  }
  return out;
}

std::vector<std::int64_t> DemSolver::form_bonds(bool reform_broken, const BondFilter& accept)
{
  if (!params_.bonds.enabled())
    throw std::logic_error("DemSolver::form_bonds without bond parameters");
  if (!set_up_)
    throw std::logic_error("DemSolver::form_bonds before setup()");
  // List every pair within the bond reach: a pair may bond at a gap beyond the contact skin.
  rebuild(false, true);
  const BondParameters& bp = params_.bonds;
  const int stride = nlist_.history_width;
  std::vector<std::int64_t> local(bp.classes.size(), 0), formed(bp.classes.size(), 0);
  for (std::size_t k = 0; k < nlist_.size(); ++k)
  {
    const std::uint32_t i = nlist_.a[k], j = nlist_.b[k];
    const int cls = bp.pair_class(p_.material[i], p_.material[j]);
    if (cls < 0)
      continue;
    double* s = nlist_.history.data() + k * stride + bond_slot0_;
    if (s[bond_slot::state] == bond_intact || (s[bond_slot::state] == bond_broken && !reform_broken))
      continue;
    // The separation exactly as the force loop computes it (bitwise the same on every rank).
    Vec3 d = p_.x[j] - p_.x[i];
    if (nlist_.periodic[k])
      d += p_.shift[j] - p_.shift[i];
    const double dist = std::sqrt(norm2(d));
    if (dist < bp.formation_distance(p_.radius[i], p_.radius[j]) &&
        (!accept || accept(p_.gid[i], p_.gid[j], cls, dist - p_.radius[i] - p_.radius[j])))
    {
      form_bond(s, (1.0 / dist) * d);
      if (p_.is_owned(i)) // counted once: by the rank that owns a
        ++local[cls];
    }
  }
  MPI_Allreduce(local.data(), formed.data(), static_cast<int>(local.size()), MPI_INT64_T, MPI_SUM, comm_);
  for (std::size_t c = 0; c < formed.size(); ++c)
    bonds_formed_[c] += formed[c];
  return formed;
}

BondCounts DemSolver::bond_counts() const
{
  BondCounts out;
  const std::size_t nc = params_.bonds.classes.size();
  for (const auto& c : params_.bonds.classes)
    out.names.push_back(c.name);
  out.formed = bonds_formed_;
  out.intact.assign(nc, 0);
  out.broken.assign(nc, 0);
  if (nc == 0)
    return out;
  std::vector<std::int64_t> local(2 * nc, 0), global(2 * nc, 0);
  const int stride = nlist_.history_width;
  for (std::size_t k = 0; k < nlist_.size(); ++k)
    if (p_.is_owned(nlist_.a[k]) &&
        nlist_.history[k * stride + bond_slot0_ + bond_slot::state] == bond_intact)
      ++local[static_cast<std::size_t>(params_.bonds.pair_class(p_.material[nlist_.a[k]], p_.material[nlist_.b[k]]))];
  for (std::size_t c = 0; c < nc; ++c)
    local[nc + c] = bonds_broken_[c];
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(2 * nc), MPI_INT64_T, MPI_SUM, comm_);
  for (std::size_t c = 0; c < nc; ++c)
    out.intact[c] = global[c], out.broken[c] = global[nc + c];
  return out;
}

std::vector<BondView> DemSolver::local_bonds() const
{
  std::vector<BondView> out;
  if (bond_slot0_ < 0)
    return out;
  const int stride = nlist_.history_width;
  for (std::size_t k = 0; k < nlist_.size(); ++k)
  {
    const std::uint32_t i = nlist_.a[k], j = nlist_.b[k];
    const double* s = nlist_.history.data() + k * stride + bond_slot0_;
    if (!p_.is_owned(i) || s[bond_slot::state] == 0.0)
      continue;
    BondView b;
    b.a = p_.gid[i], b.b = p_.gid[j];
    b.bond_class = params_.bonds.pair_class(p_.material[i], p_.material[j]);
    b.state = s[bond_slot::state];
    b.F_n = s[bond_slot::F_n], b.M_n = s[bond_slot::M_n];
    b.F_t = {s[bond_slot::F_t], s[bond_slot::F_t + 1], s[bond_slot::F_t + 2]};
    b.M_t = {s[bond_slot::M_t], s[bond_slot::M_t + 1], s[bond_slot::M_t + 2]};
    b.normal = {s[bond_slot::normal], s[bond_slot::normal + 1], s[bond_slot::normal + 2]};
    out.push_back(b);
  }
  return out;
}

void DemSolver::restore_bond_counters(const std::vector<std::int64_t>& formed,
                                      const std::vector<std::int64_t>& broken)
{
  const std::size_t nc = params_.bonds.classes.size();
  if (formed.size() != nc || broken.size() != nc)
    throw std::invalid_argument("the checkpoint has bond counters for " + std::to_string(formed.size()) +
                                " bond classes, the input defines " + std::to_string(nc));
  bonds_formed_ = formed; // global totals on every rank
  bonds_broken_.assign(nc, 0);
  if (rank_ == 0) // break events are summed over ranks: the restored total counts once
    bonds_broken_ = broken;
}

void DemSolver::restore_sunk(const std::vector<std::int64_t>& sunk)
{
  if (sunk.size() != params_.sinks.size())
    throw std::invalid_argument("the checkpoint counts removed spheres for " + std::to_string(sunk.size()) +
                                " sinks, the input defines " + std::to_string(params_.sinks.size()));
  sunk_ = sunk; // global totals on every rank
}
} // namespace tuberflow::dem
