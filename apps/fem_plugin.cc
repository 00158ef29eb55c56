// The FEM subcommand as a plugin (a shared module loaded by `tuberflow fem` only): deal.II and
// its ~200 libraries are mapped only when a finite-element part is actually computed, so DEM runs
// keep their memory footprint small.
#include "commands.h"

#include <petscsys.h>

extern "C" int tuberflow_fem_plugin_main(const std::vector<std::string>* args, MPI_Comm comm)
{
  // MPI is initialised by main(); PETSc (used by the FEM solvers) is initialised here.
  PetscBool petsc_was_up = PETSC_FALSE;
  PetscInitialized(&petsc_was_up);
  if (!petsc_was_up)
    PetscInitializeNoArguments();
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
