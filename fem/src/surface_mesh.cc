#include "fem/surface_mesh.h"

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <unordered_map>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
/// Quad face vertices in deal.II's lexicographic order 0:(0,0) 1:(1,0) 2:(0,1) 3:(1,1) are split
/// along the diagonal 0-3 into the triangles (0, 1, 3) and (0, 3, 2).
constexpr std::array<std::array<unsigned int, 3>, 2> quad_split = {{{{0, 1, 3}}, {{0, 3, 2}}}};
} // namespace

Point<3> SurfaceMesh::reference_point(const unsigned int t, const std::array<double, 3>& l) const
{
  Point<3> p;
  for (unsigned int k = 0; k < 3; ++k)
    p += l[k] * reference_positions[triangles[t][k]];
  return p;
}

SurfaceMesh extract_surface(const ElasticSolver& solver, const VectorType& u, const VectorType& v,
                            const std::set<types::boundary_id>& ids)
{
  SurfaceMesh mesh;
  std::unordered_map<std::uint64_t, unsigned int> index_of;
  for (const auto& cell : solver.dof_handler().active_cell_iterators())
  {
    if (!cell->is_locally_owned())
      continue;
    for (const auto f : cell->face_indices())
    {
      const auto face = cell->face(f);
      if (!face->at_boundary() || (!ids.empty() && ids.count(face->boundary_id()) == 0))
        continue;
      std::array<unsigned int, 4> local{};
      for (unsigned int fv = 0; fv < face->n_vertices(); ++fv)
      {
        const std::uint64_t id = face->vertex_dof_index(fv, 0);
        const auto [it, inserted] = index_of.try_emplace(id, mesh.vertex_ids.size());
        if (inserted)
        {
          Point<3> x = face->vertex(fv);
          Tensor<1, 3> w;
          for (unsigned int c = 0; c < 3; ++c)
          {
            const auto dof = face->vertex_dof_index(fv, c);
            x[c] += u[dof];
            w[c] = v[dof];
          }
          mesh.vertex_ids.push_back(id);
          mesh.reference_positions.push_back(face->vertex(fv));
          mesh.positions.push_back(x);
          mesh.velocities.push_back(w);
        }
        local[fv] = it->second;
      }
      // Orientation: the normal of triangle (0, 1, 3) must point away from the cell centre.
      const Point<3>& X0 = face->vertex(0);
      const Tensor<1, 3> normal = cross_product_3d(face->vertex(1) - X0, face->vertex(3) - X0);
      const bool flip = normal * (face->center() - cell->center()) < 0.0;
      for (const auto& tri : quad_split)
      {
        std::array<unsigned int, 3> t = {{local[tri[0]], local[tri[1]], local[tri[2]]}};
        if (flip)
          std::swap(t[1], t[2]);
        mesh.triangles.push_back(t);
        mesh.triangle_boundary_ids.push_back(face->boundary_id());
      }
    }
  }
  return mesh;
}

SurfaceMesh gather_surface(const SurfaceMesh& local, const MPI_Comm comm)
{
  // Pack: per vertex (id as double-exact integer < 2^53) + 9 doubles; per triangle 3 ids + bid.
  std::vector<double> vertices;
  for (std::size_t k = 0; k < local.vertex_ids.size(); ++k)
  {
    vertices.push_back(static_cast<double>(local.vertex_ids[k]));
    for (unsigned int d = 0; d < 3; ++d)
      vertices.push_back(local.reference_positions[k][d]);
    for (unsigned int d = 0; d < 3; ++d)
      vertices.push_back(local.positions[k][d]);
    for (unsigned int d = 0; d < 3; ++d)
      vertices.push_back(local.velocities[k][d]);
  }
  std::vector<std::uint64_t> triangles;
  for (std::size_t t = 0; t < local.triangles.size(); ++t)
  {
    for (unsigned int k = 0; k < 3; ++k)
      triangles.push_back(local.vertex_ids[local.triangles[t][k]]);
    triangles.push_back(local.triangle_boundary_ids[t]);
  }
  const auto all_vertices = Utilities::MPI::all_gather(comm, vertices);
  const auto all_triangles = Utilities::MPI::all_gather(comm, triangles);

  constexpr unsigned int vertex_stride = 10;
  std::vector<std::pair<std::uint64_t, const double*>> unique;
  for (const auto& list : all_vertices)
    for (std::size_t k = 0; k + vertex_stride <= list.size(); k += vertex_stride)
      unique.emplace_back(static_cast<std::uint64_t>(list[k]), &list[k + 1]);
  std::sort(unique.begin(), unique.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  unique.erase(std::unique(unique.begin(), unique.end(),
                           [](const auto& a, const auto& b) { return a.first == b.first; }),
               unique.end());

  SurfaceMesh mesh;
  std::unordered_map<std::uint64_t, unsigned int> index_of;
  for (const auto& [id, data] : unique)
  {
    index_of[id] = mesh.vertex_ids.size();
    mesh.vertex_ids.push_back(id);
    mesh.reference_positions.emplace_back(data[0], data[1], data[2]);
    mesh.positions.emplace_back(data[3], data[4], data[5]);
    mesh.velocities.emplace_back(Tensor<1, 3>({data[6], data[7], data[8]}));
  }
  constexpr unsigned int triangle_stride = 4;
  for (const auto& list : all_triangles)
    for (std::size_t k = 0; k + triangle_stride <= list.size(); k += triangle_stride)
    {
      mesh.triangles.push_back({{index_of.at(list[k]), index_of.at(list[k + 1]),
                                 index_of.at(list[k + 2])}});
      mesh.triangle_boundary_ids.push_back(static_cast<types::boundary_id>(list[k + 3]));
    }
  return mesh;
}
} // namespace tuberflow::fem
