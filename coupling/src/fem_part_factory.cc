#include "coupling/fem_part_factory.h"

#include "fem_part_backends.h"

namespace tuberflow::coupling
{
std::unique_ptr<FemPart> create_fem_part(const FemPartOptions& options, const MPI_Comm comm)
{
  fem_side::PartSetup setup = fem_side::read_part_setup(options);
  switch (setup.parameters.coupled.solver)
  {
  case fem::PartSolver::direct:
    return fem_side::make_direct_part(std::move(setup), comm);
  case fem::PartSolver::iterative:
    return fem_side::make_iterative_part(std::move(setup), comm);
  case fem::PartSolver::modal:
    return fem_side::make_modal_part(std::move(setup), comm);
  }
  return nullptr;
}
} // namespace tuberflow::coupling
