#include "dem/domain.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace tuberflow::dem
{
double Box::distance(const Vec3& p) const
{
  double d2 = 0;
  for (int k = 0; k < 3; ++k)
  {
    const double e = std::max({lo[k] - p[k], 0.0, p[k] - hi[k]});
    d2 += e * e;
  }
  return std::sqrt(d2);
}

Domain::Domain(const DomainParameters& p) : box_{p.lower, p.upper}, periodic_(p.periodic) {}

Vec3 Domain::wrap(Vec3 p) const
{
  for (int d = 0; d < 3; ++d)
    if (periodic_[d])
    {
      const double L = box_.hi[d] - box_.lo[d];
      while (p[d] >= box_.hi[d])
        p[d] -= L;
      while (p[d] < box_.lo[d])
        p[d] += L;
    }
  return p;
}

bool Domain::outside(const Vec3& p) const
{
  for (int d = 0; d < 3; ++d)
    if (!periodic_[d] && (p[d] < box_.lo[d] || p[d] >= box_.hi[d]))
      return true;
  return false;
}

namespace
{
int longest_axis(const Box& b)
{
  const Vec3 e = b.extent();
  return e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
}

/// Recursively splits `box` among ranks [r0, r0 + n); `cut(box, axis, fraction)` returns the cut
/// coordinate that leaves `fraction` of the weight below it.
void bisect(const Box& box, int r0, int n, std::vector<Box>& out,
            const std::function<double(const Box&, int, double)>& cut)
{
  if (n == 1)
  {
    out[r0] = box;
    return;
  }
  const int n_lo = n / 2;
  const int axis = longest_axis(box);
  const double c = cut(box, axis, static_cast<double>(n_lo) / n);
  Box lo = box, hi = box;
  lo.hi[axis] = c;
  hi.lo[axis] = c;
  bisect(lo, r0, n_lo, out, cut);
  bisect(hi, r0 + n_lo, n - n_lo, out, cut);
}
} // namespace

Decomposition::Decomposition(const Domain& domain, int n_ranks) : boxes_(n_ranks)
{
  bisect(domain.box(), 0, n_ranks, boxes_, [](const Box& b, int axis, double fraction) {
    return b.lo[axis] + fraction * (b.hi[axis] - b.lo[axis]);
  });
}

void Decomposition::balance(const Domain& domain, const std::vector<Vec3>& positions,
                            const std::vector<double>& weights, std::size_t n, MPI_Comm comm)
{
  // Weighted median along `axis` of the particles inside `b`, by bisection on the coordinate with
  // one all-reduce per iteration. 60 halvings resolve the cut to ~1e-18 of the box: far below any
  // particle spacing, so the cut does not depend on the rank count's summation order in practice;
  // ownership only changes which rank computes a particle, never its trajectory.
  auto cut = [&](const Box& b, int axis, double fraction) {
    double local[2] = {0, 0};
    for (std::size_t i = 0; i < n; ++i)
      if (b.contains(positions[i]))
        local[0] += weights[i];
    double total[2];
    MPI_Allreduce(local, total, 1, MPI_DOUBLE, MPI_SUM, comm);
    if (total[0] <= 0.0)
      return b.lo[axis] + fraction * (b.hi[axis] - b.lo[axis]);
    const double target = fraction * total[0];
    double lo = b.lo[axis], hi = b.hi[axis];
    for (int it = 0; it < 60; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      double below = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (b.contains(positions[i]) && positions[i][axis] < mid)
          below += weights[i];
      double g = 0;
      MPI_Allreduce(&below, &g, 1, MPI_DOUBLE, MPI_SUM, comm);
      (g < target ? lo : hi) = mid;
      if (hi - lo < 1e-12 * (b.hi[axis] - b.lo[axis]))
        break;
    }
    return 0.5 * (lo + hi);
  };
  bisect(domain.box(), 0, n_ranks(), boxes_, cut);
}

int Decomposition::owner(const Vec3& p) const
{
  for (int r = 0; r < n_ranks(); ++r)
    if (boxes_[r].contains(p))
      return r;
  // On the upper faces of the global box (p == hi) no half-open box contains p: take the
  // nearest box so that every particle inside the closed global box has an owner.
  int best = 0;
  double dmin = boxes_[0].distance(p);
  for (int r = 1; r < n_ranks(); ++r)
    if (const double d = boxes_[r].distance(p); d < dmin)
      dmin = d, best = r;
  return best;
}
} // namespace tuberflow::dem
