// The FEM part through the plugin, as the DEM executable reaches it: a program that does not
// link deal.II dlopen()s libtuberflow_fem_plugin.so, finds tuberflow_create_fem_part with dlsym(),
// builds a static cantilever part, loads its tip and checks the support reaction balances the
// load; deletes the part and finalises MPI (the plugin finalises SLEPc/PETSc at MPI_Finalize).
// Also: a bad part file comes back as std::invalid_argument. Exit code 0 = pass.
//   usage: coupling_fem_plugin_entry PLUGIN.so WORK_DIR
#include "coupling/fem_part.h"

#include <dlfcn.h>
#include <mpi.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace
{
using Create = tuberflow::coupling::FemPart* (*)(const tuberflow::coupling::FemPartOptions*, MPI_Comm);

constexpr double tolerance = 1e-9; // reaction vs load, relative

int check(Create create, const std::string& work)
{
  const std::string file = work + "/plugin_entry.prm";
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0)
  {
    std::ofstream out(file);
    out << "subsection Geometry\n set Part = cantilever\n subsection Cantilever\n"
           "  set Length = 0.4\n  set Width = 0.1\n  set Height = 0.1\n  set Cells along length = 4\n"
           " end\nend\n"
           "subsection Time\n set Scheme = static\n set Time step = 1e-3\nend\n"
           "subsection Material 0\n set Young's modulus = 5e6\n set Poisson's ratio = 0.47\n set Density = 1100\nend\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  tuberflow::coupling::FemPartOptions options;
  options.part_file = file;
  options.coupled_boundary_ids = {1};
  std::unique_ptr<tuberflow::coupling::FemPart> part(create(&options, MPI_COMM_WORLD));
  const std::size_t n = part->surface().n_nodes();
  std::vector<double> f(3 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    f[3 * k + 2] = -1.0 / n; // 1 N down on the tip face
  part->set_surface_forces(f);
  part->advance();
  const auto R = part->support_reaction();
  std::cout << "plugin part: " << part->statistics().dofs << " dofs, " << n
            << " tip nodes, reaction (" << R[0] << ", " << R[1] << ", " << R[2] << ") N\n";
  if (std::abs(R[2] - 1.0) > tolerance || std::abs(R[0]) > tolerance || std::abs(R[1]) > tolerance)
    return 1;
  options.part_file = work + "/does_not_exist.prm";
  try
  {
    delete create(&options, MPI_COMM_WORLD);
    return 1;
  }
  catch (const std::invalid_argument& e)
  {
    std::cout << "bad part file: " << e.what() << "\n";
  }
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  int code = 1;
  if (argc == 3)
  {
    void* plugin = dlopen(argv[1], RTLD_NOW | RTLD_GLOBAL);
    const auto create = plugin ? reinterpret_cast<Create>(dlsym(plugin, "tuberflow_create_fem_part"))
                               : nullptr;
    if (create == nullptr)
      std::cerr << "cannot load tuberflow_create_fem_part from " << argv[1] << ": " << dlerror() << "\n";
    else
      code = check(create, argv[2]);
  }
  MPI_Finalize();
  return code;
}
