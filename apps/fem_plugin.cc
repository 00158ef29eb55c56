// The FEM subcommand as a plugin (a shared module loaded by `tuberflow fem` only): deal.II and
// its ~200 libraries are mapped only when a finite-element part is actually computed, so DEM runs
// keep their memory footprint small.
#include "commands.h"

#include <deal.II/base/config.h>

#include <petscsys.h>
#ifdef DEAL_II_WITH_P4EST
#  include <p4est_bits.h>
#endif

extern "C" int tuberflow_fem_plugin_main(const std::vector<std::string>* args, MPI_Comm comm)
{
  // MPI is initialised by main(); PETSc (used by the FEM solvers) is initialised here.
  PetscBool petsc_was_up = PETSC_FALSE;
  PetscInitialized(&petsc_was_up);
  if (!petsc_was_up)
    PetscInitializeNoArguments();
#ifdef DEAL_II_WITH_P4EST
  // As deal.II's MPI_InitFinalize does: p4est (distributed meshes) initialised, and silent.
  static bool p4est_up = false;
  if (!p4est_up)
  {
    sc_init(comm, 0, 0, nullptr, SC_LP_SILENT);
    p4est_init(nullptr, SC_LP_SILENT);
    p4est_up = true;
  }
#endif
  int code = 0;
  try
  {
    code = tuberflow::apps::fem_command(*args, comm);
  }
  catch (...)
  {
    if (!petsc_was_up)
      PetscFinalize();
    throw;
  }
  if (!petsc_was_up)
    PetscFinalize();
  return code;
}
