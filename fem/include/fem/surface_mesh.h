#pragma once
// Export of the part's boundary surface as a triangle mesh for the DEM (a deforming mesh wall).
//
// Each boundary quad face is split into two triangles through its four vertices (for Q2 the
// mid-side nodes are not used: the DEM sees the piecewise-flat surface through the vertices).
// Triangles are oriented counter-clockwise seen from outside (normal points out of the body).
// Vertex ids are the global dof index of the vertex's x displacement: unique, identical on all
// ranks and stable over time as long as the mesh is not changed.
#include "fem/elastic_solver.h"

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <cstdint>
#include <set>
#include <vector>

namespace tuberflow::fem
{
struct SurfaceMesh
{
  std::vector<std::uint64_t> vertex_ids;
  std::vector<dealii::Point<3>> reference_positions; ///< X [m]
  std::vector<dealii::Point<3>> positions;           ///< x = X + u [m]
  std::vector<dealii::Tensor<1, 3>> velocities;      ///< v [m/s]
  std::vector<std::array<unsigned int, 3>> triangles; ///< indices into the vertex arrays
  std::vector<dealii::types::boundary_id> triangle_boundary_ids;

  /// Reference point of barycentric coordinates (l0, l1, l2), l0 + l1 + l2 = 1, on triangle t:
  /// where a contact force found on the deformed triangle is applied to the FE model.
  dealii::Point<3> reference_point(unsigned int triangle, const std::array<double, 3>& l) const;
};

/// This rank's part: the boundary faces of locally owned cells with a boundary id in `ids`
/// (all boundary faces if `ids` is empty). `u`, `v` must have ghost entries.
SurfaceMesh extract_surface(const ElasticSolver& solver, const VectorType& u, const VectorType& v,
                            const std::set<dealii::types::boundary_id>& ids = {});

/// Collective: the union of all ranks' parts on every rank, vertices merged by id and sorted by
/// id, triangles in rank order. Identical on all ranks.
SurfaceMesh gather_surface(const SurfaceMesh& local, MPI_Comm comm);
} // namespace tuberflow::fem
