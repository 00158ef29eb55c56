#include "coupling/load_accumulator.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tuberflow::coupling
{
LoadAccumulator::LoadAccumulator(const FemSurface& s, const SurfaceTriangles& t)
    : shape_(s.support_points), nodes_per_face_(static_cast<int>(s.nodes_per_face())),
      face_nodes_(s.faces.data()), tri_face_(t.face.data()), face_coords_(t.face_coords.data()),
      nodal_(3 * s.n_nodes(), 0)
{
}

void LoadAccumulator::clear()
{
  std::fill(nodal_.begin(), nodal_.end(), fixed128(0));
  total_ = {};
  contacts_ = 0;
}

template <int Weight>
void LoadAccumulator::add_weighted(const std::vector<dem::MeshHit>& hits)
{
  std::int64_t N[FaceShape::max_nodes];
  for (const dem::MeshHit& h : hits)
  {
    double xi, eta;
    face_coordinates(h.triangle, h.bary, xi, eta);
    shape_.fixed_values(xi, eta, N);
    std::int64_t F[3];
    for (int d = 0; d < 3; ++d)
    {
      F[d] = round_fixed(h.force[d], force_scale);
      total_[d] += fixed128(Weight) * F[d];
    }
    const std::int32_t* nodes =
        face_nodes_ + static_cast<std::size_t>(tri_face_[h.triangle]) * nodes_per_face_;
    for (int a = 0; a < nodes_per_face_; ++a)
    {
      fixed128* out = nodal_.data() + 3 * static_cast<std::size_t>(nodes[a]);
      for (int d = 0; d < 3; ++d)
        out[d] += fixed128(Weight) * (fixed128(N[a]) * F[d]); // one 64 x 64 -> 128 bit product
    }
  }
  contacts_ += static_cast<long long>(hits.size()) * Weight;
}

void LoadAccumulator::add(const std::vector<dem::MeshHit>& hits, int weight)
{
  if (weight == 1)
    add_weighted<1>(hits);
  else if (weight == 2)
    add_weighted<2>(hits);
  else
    throw std::invalid_argument("LoadAccumulator::add: weight " + std::to_string(weight) +
                                " is not 1 or 2");
}

void LoadAccumulator::map_point(double xi, double eta, const dem::Vec3& F, double* f) const
{
  double N[FaceShape::max_nodes];
  shape_.values(xi, eta, N);
  for (int a = 0; a < nodes_per_face_; ++a)
    for (int d = 0; d < 3; ++d)
      f[3 * a + d] += N[a] * F[d];
}
} // namespace tuberflow::coupling
