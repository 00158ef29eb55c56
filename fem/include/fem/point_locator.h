#pragma once
// Finds, for arbitrary points of the body, the one rank and cell that own each point, and
// evaluates the FE displacement field there. Collective over the mesh communicator.
#include "fem/elastic_solver.h"

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_handler.h>

#include <vector>

namespace tuberflow::fem
{
/// A point located in the mesh. `owned` is true on exactly one rank: the lowest rank that owns a
/// cell containing the point (deterministic for points on cell or partition boundaries).
struct PointLocation
{
  bool owned = false;
  dealii::DoFHandler<3>::active_cell_iterator cell;
  dealii::Point<3> reference_point; ///< coordinates in the unit cell
};

class PointLocator
{
public:
  explicit PointLocator(const ElasticSolver& solver);

  /// Collective. Throws std::runtime_error naming the point if no rank's cell contains it.
  std::vector<PointLocation> locate(const std::vector<dealii::Point<3>>& points) const;

  /// Collective. Field value sum_i U_i N_i(x) at each point (same result on all ranks);
  /// `field` must have ghost entries.
  std::vector<dealii::Tensor<1, 3>> values(const VectorType& field,
                                           const std::vector<dealii::Point<3>>& points) const;
  /// Same for points located before (cheaper when evaluated every step).
  std::vector<dealii::Tensor<1, 3>> values(const VectorType& field,
                                           const std::vector<PointLocation>& locations) const;

private:
  const ElasticSolver& solver_;
};
} // namespace tuberflow::fem
