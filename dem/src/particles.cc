#include "dem/particles.h"

namespace tuberflow::dem
{
void ParticleStore::resize(std::size_t n)
{
  gid.resize(n), material.resize(n), radius.resize(n), mass.resize(n), inv_mass.resize(n);
  inv_inertia.resize(n), x.resize(n), v.resize(n), w.resize(n), f.resize(n), t.resize(n);
  shift.resize(n), image.resize(n, 13), clump.resize(n, 0), body_offset.resize(n);
  if (n_owned > n)
    n_owned = n;
}

void ParticleStore::reserve(std::size_t n)
{
  gid.reserve(n), material.reserve(n), radius.reserve(n), mass.reserve(n), inv_mass.reserve(n);
  inv_inertia.reserve(n), x.reserve(n), v.reserve(n), w.reserve(n), f.reserve(n), t.reserve(n);
  shift.reserve(n), image.reserve(n), clump.reserve(n), body_offset.reserve(n);
}

void ParticleStore::push_back_from(const ParticleStore& o, std::size_t j)
{
  gid.push_back(o.gid[j]), material.push_back(o.material[j]), radius.push_back(o.radius[j]);
  mass.push_back(o.mass[j]), inv_mass.push_back(o.inv_mass[j]);
  inv_inertia.push_back(o.inv_inertia[j]), x.push_back(o.x[j]), v.push_back(o.v[j]);
  w.push_back(o.w[j]), f.push_back(o.f[j]), t.push_back(o.t[j]), shift.push_back(o.shift[j]);
  image.push_back(o.image[j]), clump.push_back(o.clump[j]), body_offset.push_back(o.body_offset[j]);
}

void ParticleStore::copy_within(std::size_t to, std::size_t from)
{
  gid[to] = gid[from], material[to] = material[from], radius[to] = radius[from];
  mass[to] = mass[from], inv_mass[to] = inv_mass[from], inv_inertia[to] = inv_inertia[from];
  x[to] = x[from], v[to] = v[from], w[to] = w[from], f[to] = f[from], t[to] = t[from];
  shift[to] = shift[from], image[to] = image[from], clump[to] = clump[from];
  body_offset[to] = body_offset[from];
}

void ParticleStore::push_back_sphere(GlobalId id, int mat, double r, double m, const Vec3& pos,
                                     const Vec3& vel, const Vec3& omega)
{
  gid.push_back(id), material.push_back(mat), radius.push_back(r), mass.push_back(m);
  inv_mass.push_back(1.0 / m), inv_inertia.push_back(1.0 / (2.0 / 5.0 * m * r * r));
  x.push_back(pos), v.push_back(vel), w.push_back(omega), f.push_back({}), t.push_back({});
  shift.push_back({}), image.push_back(13), clump.push_back(0), body_offset.push_back({});
}

namespace
{
template <class T>
void apply(std::vector<T>& a, std::size_t begin, const std::vector<std::size_t>& order,
           std::vector<T>& tmp)
{
  tmp.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    tmp[k] = a[begin + order[k]];
  for (std::size_t k = 0; k < order.size(); ++k)
    a[begin + k] = tmp[k];
}
} // namespace

void ParticleStore::permute(std::size_t begin, const std::vector<std::size_t>& order)
{
  std::vector<GlobalId> ti;
  std::vector<int> tm;
  std::vector<double> td;
  std::vector<Vec3> tv;
  apply(gid, begin, order, ti), apply(material, begin, order, tm), apply(image, begin, order, tm);
  apply(radius, begin, order, td), apply(mass, begin, order, td), apply(inv_mass, begin, order, td);
  apply(inv_inertia, begin, order, td);
  apply(x, begin, order, tv), apply(v, begin, order, tv), apply(w, begin, order, tv);
  apply(f, begin, order, tv), apply(t, begin, order, tv), apply(shift, begin, order, tv);
  apply(clump, begin, order, ti), apply(body_offset, begin, order, tv);
}
} // namespace tuberflow::dem
