#include "fem/point_loads.h"

#include <deal.II/base/mpi.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/vector.h>

namespace tuberflow::fem
{
using namespace dealii;

void add_point_forces(const PointLocator& locator, const std::vector<PointForce>& forces,
                      VectorType& f)
{
  const MPI_Comm comm = f.get_mpi_communicator();
  // Every rank's forces are made known to all ranks, so that the owner of each point adds it.
  // Packed as 6 doubles per force (position, force), gathered in rank order.
  constexpr unsigned int n_packed = 6;
  std::vector<double> packed;
  packed.reserve(n_packed * forces.size());
  for (const auto& pf : forces)
  {
    for (unsigned int d = 0; d < 3; ++d)
      packed.push_back(pf.position[d]);
    for (unsigned int d = 0; d < 3; ++d)
      packed.push_back(pf.force[d]);
  }
  const auto all = Utilities::MPI::all_gather(comm, packed);
  std::vector<Point<3>> points;
  std::vector<Tensor<1, 3>> values;
  for (const auto& list : all)
    for (std::size_t k = 0; k + n_packed <= list.size(); k += n_packed)
    {
      points.emplace_back(list[k], list[k + 1], list[k + 2]);
      values.emplace_back(Tensor<1, 3>({list[k + 3], list[k + 4], list[k + 5]}));
    }

  const auto locations = locator.locate(points);
  const AffineConstraints<double> no_constraints;
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    if (!locations[k].owned)
      continue;
    const auto& cell = locations[k].cell;
    const auto& fe = cell->get_fe();
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    cell->get_dof_indices(dofs);
    Vector<double> cell_f(fe.n_dofs_per_cell());
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
    {
      const unsigned int c = fe.system_to_component_index(i).first;
      cell_f(i) = values[k][c] * fe.shape_value_component(i, locations[k].reference_point, c);
    }
    no_constraints.distribute_local_to_global(cell_f, dofs, f);
  }
  f.compress(VectorOperation::add);
}
} // namespace tuberflow::fem
