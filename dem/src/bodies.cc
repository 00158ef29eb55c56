#include "dem/bodies.h"

#include <algorithm>
#include <cstring>
#include <numeric>

namespace tuberflow::dem
{
void BodyStore::push_back(GlobalId id, double m, const Vec3& I, const Vec3& x, const Vec3& v,
                          const Quaternion& o, const Vec3& L_body)
{
  gid.push_back(id), mass.push_back(m), inertia.push_back(I), X.push_back(x), V.push_back(v);
  q.push_back(o), L.push_back(L_body), F.push_back({}), T.push_back({});
  flags.push_back(0);
}

void BodyStore::append(const BodyStore& o, std::size_t k)
{
  gid.push_back(o.gid[k]), mass.push_back(o.mass[k]), inertia.push_back(o.inertia[k]);
  X.push_back(o.X[k]), V.push_back(o.V[k]), q.push_back(o.q[k]), L.push_back(o.L[k]);
  F.push_back(o.F[k]), T.push_back(o.T[k]), flags.push_back(o.flags[k]);
}

std::int64_t BodyStore::find(GlobalId id) const
{
  const auto it = std::lower_bound(gid.begin(), gid.end(), id);
  return it != gid.end() && *it == id ? it - gid.begin() : -1;
}

void BodyStore::sort_by_id()
{
  std::vector<std::size_t> order(size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gid[a] < gid[b]; });
  BodyStore s;
  for (std::size_t k : order)
    s.append(*this, k);
  *this = std::move(s);
}

void BodyStore::pack(std::size_t k, std::vector<double>& b) const
{
  double id;
  std::memcpy(&id, &gid[k], sizeof id);
  b.push_back(id), b.push_back(mass[k]);
  for (const Vec3* v : {&inertia[k], &X[k], &V[k], &L[k], &F[k], &T[k]})
    b.push_back(v->x), b.push_back(v->y), b.push_back(v->z);
  b.push_back(q[k].w), b.push_back(q[k].x), b.push_back(q[k].y), b.push_back(q[k].z);
  b.push_back(static_cast<double>(flags[k])); // exact: 32-bit integers fit a double's mantissa
}

void BodyStore::unpack(const double* p)
{
  GlobalId id;
  std::memcpy(&id, p, sizeof id);
  auto v3 = [&](int o) { return Vec3{p[o], p[o + 1], p[o + 2]}; };
  push_back(id, p[1], v3(2), v3(5), v3(8), {p[20], p[21], p[22], p[23]}, v3(11));
  F.back() = v3(14), T.back() = v3(17);
  flags.back() = static_cast<std::uint32_t>(p[24]);
}
} // namespace tuberflow::dem
