#pragma once
// The implementations of coupling::FemPart, one per Coupled part/Solver (fem/part_solver.h).
#include "coupling/fem_part.h"

#include "fem_part_setup.h"

#include <memory>

namespace tuberflow::coupling::fem_side
{
/// Replicated serial model, sparse Cholesky (fem/replicated_solver.h): rank-independent.
std::unique_ptr<FemPart> make_direct_part(PartSetup setup, MPI_Comm comm);
/// Distributed model, CG + AMG (fem/elastic_solver.h): for large parts.
std::unique_ptr<FemPart> make_iterative_part(PartSetup setup, MPI_Comm comm);
/// Reduced modal model of the linear part (fem/modal_model.h): rank-independent.
std::unique_ptr<FemPart> make_modal_part(PartSetup setup, MPI_Comm comm);
} // namespace tuberflow::coupling::fem_side
