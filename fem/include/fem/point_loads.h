#pragma once
// Import of point forces (e.g. DEM contact forces on the part's surface) as consistent nodal
// loads: a force F at x contributes f_i = N_i(x) . F, the exact load vector of the Dirac
// distribution F delta(x - x_p) (Hughes 1987, sec. 2.7). Partition of unity makes
// sum_i f_i = F per component, so the import conserves force (and moment for linear N).
#include "fem/point_locator.h"

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <vector>

namespace tuberflow::fem
{
struct PointForce
{
  dealii::Point<3> position; ///< reference configuration [m]
  dealii::Tensor<1, 3> force; ///< [N]
};

/// Collective: every rank passes its own (possibly different, possibly empty) list of forces;
/// the contributions of all ranks are summed into `f` (locally owned vector, added to).
void add_point_forces(const PointLocator& locator, const std::vector<PointForce>& forces,
                      VectorType& f);
} // namespace tuberflow::fem
