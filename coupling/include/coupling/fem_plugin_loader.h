#pragma once
// Creates the FEM part of a coupled case from the FEM plugin (a shared module built over deal.II,
// libtuberflow_fem_plugin.so next to the tuberflow executable, as `tuberflow fem` loads it). The
// coupling core and the executable never link deal.II: DEM-only runs never map its libraries.
#include "coupling/fem_part.h"

#include <memory>
#include <string>

namespace tuberflow::coupling
{
/// `libtuberflow_fem_plugin.so` in the directory of the running executable (/proc/self/exe).
std::string default_fem_plugin_path();

/// dlopen()s the FEM plugin at `path` (RTLD_NOW | RTLD_GLOBAL; loaded until exit) and returns
/// its handle; a std::runtime_error if it cannot be loaded. One OpenMP thread per MPI rank:
/// unless the user set OMP_THREAD_LIMIT, it is set to OMP_NUM_THREADS (1 if unset) before the
/// plugin's libraries load (libgomp, with SuiteSparse, reads it once then). CHOLMOD (SuiteSparse
/// 5, Debian 12) runs a supernodal factorisation on a compiled-in CHOLMOD_OMP_NUM_THREADS = 4
/// threads whatever OMP_NUM_THREADS says; only the thread limit caps it. Four threads per rank
/// on a machine the ranks already fill cost a coupled rig run 20 % of its CPU time in futex
/// wake-ups. (fem::SparseCholesky now factorises simplicially, on one thread; the cap stays for
/// any OpenMP code the plugin's libraries run. Test: coupling_one_thread_per_rank.)
void* open_fem_plugin(const std::string& path);

/// open_fem_plugin(plugin) (RTLD_NOW | RTLD_GLOBAL; it stays loaded until exit, deal.II cannot be
/// unloaded) and calls its tuberflow_create_fem_part(options, comm). Collective over comm.
/// A missing plugin or entry point is a std::runtime_error; input errors of the part file
/// propagate as std::invalid_argument (exit code 2).
std::unique_ptr<FemPart> load_fem_part(const FemPartOptions& options, MPI_Comm comm,
                                         const std::string& plugin = default_fem_plugin_path());
} // namespace tuberflow::coupling
