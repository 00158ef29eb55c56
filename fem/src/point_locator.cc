#include "fem/point_locator.h"

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_tools.h>

#include <limits>
#include <sstream>
#include <stdexcept>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
/// Reference-cell tolerance of the point search [-].
constexpr double search_tolerance = 1.0e-10;
} // namespace

PointLocator::PointLocator(const ElasticSolver& solver) : solver_(solver) {}

std::vector<PointLocation> PointLocator::locate(const std::vector<Point<3>>& points) const
{
  const MPI_Comm comm = solver_.communicator();
  const int rank = static_cast<int>(Utilities::MPI::this_mpi_process(comm));
  constexpr int nobody = std::numeric_limits<int>::max();

  std::vector<PointLocation> locations(points.size());
  std::vector<int> owner(points.size(), nobody);
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    try
    {
      const auto cells = GridTools::find_all_active_cells_around_point(
        solver_.mapping(), solver_.dof_handler(), points[k], search_tolerance);
      for (const auto& [cell, xi] : cells)
        if (cell->is_locally_owned())
        {
          locations[k].cell = cell;
          locations[k].reference_point = xi;
          owner[k] = rank;
          break;
        }
    }
    catch (const std::exception&)
    {
      // The point is outside this rank's part of the mesh: another rank may own it.
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, owner.data(), static_cast<int>(owner.size()), MPI_INT, MPI_MIN, comm);
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    if (owner[k] == nobody)
    {
      std::ostringstream msg;
      msg << "fem::PointLocator: point (" << points[k] << ") is not inside the mesh";
      throw std::runtime_error(msg.str());
    }
    locations[k].owned = owner[k] == rank;
  }
  return locations;
}

std::vector<Tensor<1, 3>> PointLocator::values(const VectorType& field,
                                               const std::vector<Point<3>>& points) const
{
  return values(field, locate(points));
}

std::vector<Tensor<1, 3>> PointLocator::values(const VectorType& field,
                                               const std::vector<PointLocation>& locations) const
{
  const auto& fe = solver_.dof_handler().get_fe();
  std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
  std::vector<double> flat(3 * locations.size(), 0.0);
  for (std::size_t k = 0; k < locations.size(); ++k)
  {
    if (!locations[k].owned)
      continue;
    locations[k].cell->get_dof_indices(dofs);
    // Shape functions of FE_Q are evaluated in reference coordinates; for the affine-free
    // MappingQ1 the value N_i(x) equals N^_i(xi).
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
    {
      const unsigned int c = fe.system_to_component_index(i).first;
      flat[3 * k + c] += field[dofs[i]] * fe.shape_value_component(i, locations[k].reference_point, c);
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, flat.data(), static_cast<int>(flat.size()), MPI_DOUBLE, MPI_SUM,
                solver_.communicator());
  std::vector<Tensor<1, 3>> result(locations.size());
  for (std::size_t k = 0; k < locations.size(); ++k)
    for (unsigned int d = 0; d < 3; ++d)
      result[k][d] = flat[3 * k + d];
  return result;
}
} // namespace tuberflow::fem
