#pragma once
// The DEM-FEM coupling as a case component (case/case_component.h): a `Coupling` section of a
// DEM case names a mesh wall of the case, an FEM part file (inputs/fem/*.prm style), the FEM
// boundary ids the particles touch, the scheme and the ratio n = dt_FEM / dt_DEM. `tuberflow run`
// of such a case loads the FEM part from the FEM plugin (the executable never links deal.II),
// replaces the declared mesh wall by the FEM surface (after checking that they are the same
// surface) and runs the coupling (coupling/coupling_observer.h) as a DEM step observer inside the
// one time loop. The scheme, the exchange and their tests: coupling/README.md. Several parts:
// `Coupling/parts = a, b`, each a subsection with its own mesh wall, part file and boundary ids
// (explicit scheme; outputs coupling_NAME.csv, fem_NAME.pvd, summary.json coupling/NAME/...).
// Checkpoints carry each part's window and, beside them, its FEM state (CHECKPOINT[.NAME].fem).
//
// Outputs (besides those of the case):
//   DIR/coupling.csv   one row per window or per `Coupling/output interval` (coupling_output.h)
//   DIR/fem.pvd + DIR/fem_*.vtu   the FEM part at the first window's end, at the first window
//                      end at or after every multiple of `Coupling/fem output interval`, and at
//                      the end; the
//                      records carry the physical time, as particles.xdmf does, so one ParaView
//                      state shows both on one time axis
//   summary.json       the coupling_* keys of coupling::CouplingSummary and fem_* energies
#include "case/case_component.h"

#include <memory>

namespace tuberflow::apps
{
std::shared_ptr<CaseComponent> make_coupling();
} // namespace tuberflow::apps
