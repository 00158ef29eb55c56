// The FEM subcommand as a plugin (a shared module loaded by `tuberflow fem` only): deal.II and
// its ~200 libraries are mapped only when a finite-element part is actually computed, so DEM runs
// keep their memory footprint small.
#include "commands.h"
#include "coupling/fem_part_factory.h"

#include <deal.II/base/config.h>
#include <deal.II/base/multithread_info.h>

#include <petscsys.h>
#include <slepcsys.h>
#ifdef DEAL_II_WITH_P4EST
#  include <p4est_bits.h>
#endif

namespace
{
/// p4est (distributed meshes) initialised once, silent, as deal.II's MPI_InitFinalize does.
void initialise_p4est(MPI_Comm comm)
{
#ifdef DEAL_II_WITH_P4EST
  static bool p4est_up = false;
  if (!p4est_up)
  {
    sc_init(comm, 0, 0, nullptr, SC_LP_SILENT);
    p4est_init(nullptr, SC_LP_SILENT);
    p4est_up = true;
  }
#else
  (void)comm;
#endif
}

/// Finalises SLEPc and PETSc at the start of MPI_Finalize (MPI runs the delete callbacks of
/// MPI_COMM_SELF's attributes first, while MPI still works).
int finalise_slepc(MPI_Comm, int, void*, void*)
{
  SlepcFinalize();
  return MPI_SUCCESS;
}
} // namespace

/// Entry point of the step-wise FEM part for the coupling (coupling/fem_part.h). SLEPc (which
/// initialises PETSc; the modal model uses it) is initialised on the first call and finalised
/// by MPI_Finalize: the caller must delete every part before it finalises MPI.
extern "C" tuberflow::coupling::FemPart*
tuberflow_create_fem_part(const tuberflow::coupling::FemPartOptions* options, MPI_Comm comm)
{
  PetscBool slepc_up = PETSC_FALSE;
  SlepcInitialized(&slepc_up);
  if (!slepc_up)
  {
    // PETSc's initialisation is collective over PETSC_COMM_WORLD (by default MPI_COMM_WORLD),
    // but only the ranks that compute this part arrive here: a `validate` model run on one
    // group of ranks, while the other groups run other settings or none, would wait forever.
    // PETSc runs on the part's communicator instead (set before initialising, as PETSc allows).
    PETSC_COMM_WORLD = comm;
    SlepcInitializeNoArguments();
    int keyval = MPI_KEYVAL_INVALID;
    MPI_Comm_create_keyval(MPI_COMM_NULL_COPY_FN, finalise_slepc, &keyval, nullptr);
    MPI_Comm_set_attr(MPI_COMM_SELF, keyval, nullptr);
  }
  initialise_p4est(comm);
  // One thread per rank: the ranks are busy with the DEM, the part's parallelism is MPI.
  dealii::MultithreadInfo::set_thread_limit(1);
  return tuberflow::coupling::create_fem_part(*options, comm).release();
}

extern "C" int tuberflow_fem_plugin_main(const std::vector<std::string>* args, MPI_Comm comm)
{
  // MPI is initialised by main(); PETSc (used by the FEM solvers) is initialised here.
  PetscBool petsc_was_up = PETSC_FALSE;
  PetscInitialized(&petsc_was_up);
  if (!petsc_was_up)
    PetscInitializeNoArguments();
  initialise_p4est(comm);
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
