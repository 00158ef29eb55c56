#pragma once
// The C++ factory of the coupling's FEM part (implemented in coupling/src/fem_part_*.cc over
// fem/, built into the FEM plugin module). The DEM executable never calls it directly - it
// reaches it through the C entry point tuberflow_create_fem_part (fem_part.h) found with dlsym(),
// so that deal.II is mapped only for coupled cases; the FEM part's tests link it directly.
#include "coupling/fem_part.h"

#include <memory>

namespace tuberflow::coupling
{
/// Reads and validates the part file and builds the part on `comm` (collective). The model and
/// solver follow the part file: Material model/Model (linear | neo-Hookean) and Coupled
/// part/Solver (direct | modal | iterative; fem/part_solver.h). Input errors throw
/// std::invalid_argument naming the key, the value and the allowed range. PETSc (and SLEPc) must
/// be initialised by the caller (the plugin entry does it).
std::unique_ptr<FemPart> create_fem_part(const FemPartOptions& options, MPI_Comm comm);
} // namespace tuberflow::coupling
