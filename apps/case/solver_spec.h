#pragma once
// Sections `Neighbour search`, `Parallel` and `Contact model`: the numerics of the DEM solver
// (dem::SolverParameters: Verlet skin, load balancing, contact law and its options).
#include "case/section.h"

#include "dem/material.h"
#include "dem/solver.h"

namespace tuberflow::apps
{
struct SolverSpec
{
  static void declare_parameters(prm::ParameterHandler& prm);
  /// Fills the skin, the balancing and the contact-law fields of `sp` and the restitution mapping.
  static void parse_parameters(Section& s, dem::SolverParameters& sp,
                               dem::RestitutionMapping& mapping);
};
} // namespace tuberflow::apps
