// Probe (not a test by itself) of fem_threads.sh: loads the FEM plugin as the application does
// (coupling::open_fem_plugin) and prints the OpenMP thread limit the plugin's libgomp read when
// it was loaded (omp_get_thread_limit, found in the process after the load: the executable itself
// does not link libgomp, as tuberflow does not).
//   usage: omp_limit_probe PLUGIN.so
#include "coupling/fem_plugin_loader.h"

#include <dlfcn.h>

#include <exception>
#include <iostream>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: omp_limit_probe PLUGIN.so\n";
    return 2;
  }
  try
  {
    tuberflow::coupling::open_fem_plugin(argv[1]);
  }
  catch (const std::exception& e)
  {
    std::cerr << e.what() << "\n";
    return 1;
  }
  using Limit = int (*)();
  const auto limit = reinterpret_cast<Limit>(dlsym(RTLD_DEFAULT, "omp_get_thread_limit"));
  if (limit == nullptr)
  {
    std::cerr << "omp_limit_probe: the plugin brought no OpenMP runtime (omp_get_thread_limit)\n";
    return 1;
  }
  std::cout << limit() << "\n";
  return 0;
}
