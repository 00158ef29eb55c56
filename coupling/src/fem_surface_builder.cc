#include "fem_surface_builder.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace tuberflow::coupling::fem_side
{
using namespace dealii;

namespace
{
/// A nodal shape function is 1 at its own node; others are 0 there (to round-off).
constexpr double nodal_tolerance = 1.0e-10;

/// The (p+1)^2 lexicographic node points (xi_i, eta_j) of the reference face, index j (p+1) + i.
Quadrature<2> lexicographic_face_nodes(const std::vector<double>& points)
{
  const std::size_t n1 = points.size();
  std::vector<Point<2>> nodes(n1 * n1);
  for (std::size_t j = 0; j < n1; ++j)
    for (std::size_t i = 0; i < n1; ++i)
      nodes[j * n1 + i] = Point<2>(points[i], points[j]);
  return Quadrature<2>(nodes, std::vector<double>(n1 * n1, 1.0 / (n1 * n1)));
}

/// One face as found on its owning rank: boundary id, then per node (id, 3 dofs) and X.
struct LocalFaces
{
  std::vector<std::uint64_t> integers; ///< per face: boundary id, then per node id + 3 dofs
  std::vector<double> coordinates;     ///< per face, per node: X (3)
};

/// The cell's base-element node whose x shape function is 1 at face quadrature point q.
unsigned int node_at(const FEFaceValues<3>& fv, const unsigned int q)
{
  const FiniteElement<3>& fe = fv.get_fe();
  unsigned int found = numbers::invalid_unsigned_int;
  for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
    if (fe.system_to_component_index(i).first == 0 &&
        std::abs(fv.shape_value(i, q) - 1.0) < nodal_tolerance)
    {
      if (found != numbers::invalid_unsigned_int)
        throw std::logic_error("coupling: two FE nodes at one face node");
      found = fe.system_to_component_index(i).second;
    }
  if (found == numbers::invalid_unsigned_int)
    throw std::logic_error("coupling: no FE node at a face node (not an FE_Q element?)");
  return found;
}

void add_face(const FEFaceValues<3>& fv, const std::vector<types::global_dof_index>& cell_dofs,
              const unsigned int n1, const types::boundary_id id, LocalFaces& out)
{
  const FiniteElement<3>& fe = fv.get_fe();
  const unsigned int n_nodes = n1 * n1;
  // Orientation: dX/dxi x dX/deta from the corner nodes, against deal.II's outward normal.
  const auto X = [&](const unsigned int q) { return fv.quadrature_point(q); };
  const unsigned int q00 = 0, q10 = n1 - 1, q01 = (n1 - 1) * n1, q11 = n_nodes - 1;
  const Tensor<1, 3> t_xi = (X(q10) - X(q00)) + (X(q11) - X(q01));
  const Tensor<1, 3> t_eta = (X(q01) - X(q00)) + (X(q11) - X(q10));
  const Tensor<1, 3> outward = fv.normal_vector(q00) + fv.normal_vector(q10) +
                               fv.normal_vector(q01) + fv.normal_vector(q11);
  const bool swap = cross_product_3d(t_xi, t_eta) * outward < 0.0;

  out.integers.push_back(id);
  for (unsigned int j = 0; j < n1; ++j)
    for (unsigned int i = 0; i < n1; ++i)
    {
      const unsigned int q = swap ? i * n1 + j : j * n1 + i;
      const unsigned int node = node_at(fv, q);
      const types::global_dof_index x_dof = cell_dofs[fe.component_to_system_index(0, node)];
      out.integers.push_back(x_dof);
      for (unsigned int c = 0; c < 3; ++c)
        out.integers.push_back(cell_dofs[fe.component_to_system_index(c, node)]);
      for (unsigned int d = 0; d < 3; ++d)
        out.coordinates.push_back(X(q)[d]);
    }
}
} // namespace

SurfaceDofs build_surface(const DoFHandler<3>& dof_handler, const Mapping<3>& mapping,
                          const std::set<int>& ids, const MPI_Comm comm)
{
  const FiniteElement<3>& fe = dof_handler.get_fe();
  const unsigned int p = fe.degree, n1 = p + 1, n_nodes = n1 * n1;
  const QGaussLobatto<1> gauss_lobatto(n1);
  std::vector<double> points(n1);
  for (unsigned int i = 0; i < n1; ++i)
    points[i] = gauss_lobatto.point(i)[0];
  FEFaceValues<3> fv(mapping, fe, lexicographic_face_nodes(points),
                     update_values | update_quadrature_points | update_normal_vectors);

  LocalFaces local;
  std::vector<types::global_dof_index> cell_dofs(fe.n_dofs_per_cell());
  for (const auto& cell : dof_handler.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && ids.count(cell->face(f)->boundary_id()) > 0)
        {
          fv.reinit(cell, f);
          cell->get_dof_indices(cell_dofs);
          add_face(fv, cell_dofs, n1, cell->face(f)->boundary_id(), local);
        }
  const auto all_integers = Utilities::MPI::all_gather(comm, local.integers);
  const auto all_coordinates = Utilities::MPI::all_gather(comm, local.coordinates);

  // Nodes by id (the first rank's coordinates of a shared node win: the same on every rank).
  struct Node
  {
    std::array<double, 3> X;
    std::array<types::global_dof_index, 3> dofs;
  };
  std::map<std::uint64_t, Node> nodes;
  std::vector<std::pair<int, std::vector<std::uint64_t>>> faces; // boundary id, node ids
  const std::size_t face_integers = 1 + 4 * n_nodes;
  for (std::size_t r = 0; r < all_integers.size(); ++r)
    for (std::size_t f = 0; f * face_integers < all_integers[r].size(); ++f)
    {
      const std::uint64_t* in = &all_integers[r][f * face_integers];
      const double* X = &all_coordinates[r][f * 3 * n_nodes];
      std::vector<std::uint64_t> face_ids(n_nodes);
      for (unsigned int k = 0; k < n_nodes; ++k)
      {
        const std::uint64_t* node = in + 1 + 4 * k;
        face_ids[k] = node[0];
        // the dof indices travelled as uint64; they are deal.II's global_dof_index again
        const auto dof = [&](int d) { return static_cast<types::global_dof_index>(node[1 + d]); };
        nodes.try_emplace(node[0], Node{{{X[3 * k], X[3 * k + 1], X[3 * k + 2]}},
                                        {{dof(0), dof(1), dof(2)}}});
      }
      faces.emplace_back(static_cast<int>(in[0]), face_ids);
    }

  SurfaceDofs result;
  FemSurface& s = result.surface;
  s.degree = static_cast<int>(p);
  s.support_points = points;
  std::map<std::uint64_t, std::int32_t> index_of;
  for (const auto& [id, node] : nodes)
  {
    index_of[id] = static_cast<std::int32_t>(s.node_ids.size());
    s.node_ids.push_back(id);
    s.reference.push_back(node.X);
    for (unsigned int c = 0; c < 3; ++c)
      result.dofs.push_back(node.dofs[c]);
  }
  std::sort(faces.begin(), faces.end(),
            [](const auto& a, const auto& b) { return a.second < b.second; });
  for (const auto& [id, face_ids] : faces)
  {
    s.face_boundary_ids.push_back(id);
    for (const auto node : face_ids)
      s.faces.push_back(index_of.at(node));
  }
  return result;
}
} // namespace tuberflow::coupling::fem_side
