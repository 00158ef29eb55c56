#include "machines/paper2_agglomerate/bed_height.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tuberflow::apps
{
double height_quantile(const dem::DemSolver& s, int mat, double R, double top, double q)
{
  const double h = height_bin * R;
  const std::size_t n_bins = static_cast<std::size_t>(std::ceil(std::max(top, h) / h)) + 1;
  std::vector<std::int64_t> local(n_bins, 0), global(n_bins, 0);
  const dem::ParticleStore& p = s.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (p.material[i] == mat)
      ++local[std::min(n_bins - 1,
                       static_cast<std::size_t>(std::max(0.0, (p.x[i].z + p.radius[i]) / h)))];
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(n_bins), MPI_INT64_T, MPI_SUM,
                s.comm());
  std::int64_t total = 0;
  for (auto c : global)
    total += c;
  std::int64_t below = 0;
  for (std::size_t b = 0; b < n_bins; ++b)
  {
    below += global[b];
    if (double(below) >= q * double(total))
      return double(b + 1) * h;
  }
  return double(n_bins) * h;
}

double highest_top(const dem::DemSolver& s)
{
  double local = -1e300, global = 0;
  const dem::ParticleStore& p = s.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i)
    local = std::max(local, p.x[i].z + p.radius[i]);
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, s.comm());
  return global;
}
} // namespace tuberflow::apps
