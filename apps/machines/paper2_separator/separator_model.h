#pragma once
// The Paper 2 separator as a model for the validation workflow (apps/validate; issue 15): a
// measured setting (tilt_angle_deg, blade_speed_m_s, chain_speed_m_s, and optionally rack_type as
// the option's number: 0 triangular, 1 rectangular, 2 oblique) becomes a run of the base .prm with
// those Paper2 separator keys set. The run gives Table 7's three responses as scalars [%]:
// debris_removal_rate, bond_breakage_potato_soil, bond_breakage_soil_soil, each with the binomial
// standard error of its count (removed of all soil spheres; bonds intact at the end of those at
// the start). The model is deterministic; its chaotic scatter (a different phase of the blades
// against the agglomerate gives another result) is measured with realisations that move the
// agglomerate (`--realisations 3,Paper2 separator/agglomerate start,0.002`), as the replicates
// of the study do (inputs/paper2/validation/README.md compares the two budgets). Candidate effects
// are declared as data (inputs/paper2/validation/catalogue.prm).
#include "validate/validation.h"

#include <mpi.h>

#include <string>

namespace tuberflow::apps
{
/// Reads and checks the base case (InputError if it does not enable the separator) and returns a
/// model whose callback runs on `comm`.
validate::Model separator_model(const std::string& base_prm, MPI_Comm comm);
} // namespace tuberflow::apps
