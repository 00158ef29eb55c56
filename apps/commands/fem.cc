// `tuberflow fem CASE.prm [--output DIR]`: the FEM part runs in a plugin (a shared module loaded
// only by this command: deal.II and its ~200 libraries are mapped only when a finite-element part
// is computed, so DEM runs keep their memory footprint small).
#include "commands/commands.h"
#include "coupling/fem_plugin_loader.h"

#include <dlfcn.h>

#include <string>

namespace tuberflow::apps
{
int fem_via_plugin(const Args& args, MPI_Comm comm)
{
  const std::string path = coupling::default_fem_plugin_path();
  void* handle = coupling::open_fem_plugin(path);
  using Main = int (*)(const std::vector<std::string>*, MPI_Comm);
  auto entry = reinterpret_cast<Main>(dlsym(handle, "tuberflow_fem_plugin_main"));
  if (!entry)
    throw std::runtime_error("the FEM plugin " + path + " lacks tuberflow_fem_plugin_main");
  return entry(&args, comm); // the plugin stays loaded until exit (deal.II cannot be unloaded)
}
} // namespace tuberflow::apps
