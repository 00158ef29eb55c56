#pragma once
// The coupled surface of a finite-element part (coupling::FemSurface, coupling/fem_part.h) from a
// deal.II DoFHandler of FESystem(FE_Q(p), 3): the boundary faces with the requested ids, their
// (p+1)^2 nodes in lexicographic order, oriented outwards, and the three displacement dofs of
// every node. Part of the FEM plugin (deal.II); not seen by the deal.II-free coupling core.
#include "coupling/fem_part.h"

#include <deal.II/base/types.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>

#include <mpi.h>

#include <set>
#include <vector>

namespace tuberflow::coupling::fem_side
{
struct SurfaceDofs
{
  FemSurface surface;
  /// dofs[3 k + c]: the dof of displacement component c at surface node k.
  std::vector<dealii::types::global_dof_index> dofs;
};

/// Faces of the locally owned cells with a boundary id in `ids`, gathered over `comm` so that
/// every rank has all of them (for a mesh replicated on every rank pass MPI_COMM_SELF).
///   node ids  = the dof index of the node's x displacement (unique, stable while the mesh is);
///   node order = ascending id; faces sorted by their node ids (the same on every rank);
///   face nodes = the quadrature point (xi_i, eta_j) of FEFaceValues on the face has node
///                j (p+1) + i (found by the nodal property N_k(x_l) = delta_kl), and if
///                dX/dxi x dX/deta points into the cell, xi and eta are swapped.
/// support_points are the Gauss-Lobatto points of FE_Q(p) (equidistant for p <= 2).
SurfaceDofs build_surface(const dealii::DoFHandler<3>& dof_handler,
                          const dealii::Mapping<3>& mapping, const std::set<int>& ids,
                          MPI_Comm comm);
} // namespace tuberflow::coupling::fem_side
