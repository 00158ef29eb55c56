// `tuberflow fem CASE.prm [--output DIR]`: the FEM part runs in a plugin (a shared module loaded
// only by this command: deal.II and its ~200 libraries are mapped only when a finite-element part
// is computed, so DEM runs keep their memory footprint small).
#include "commands/commands.h"

#include <dlfcn.h>
#include <unistd.h>

#include <string>

namespace tuberflow::apps
{
int fem_via_plugin(const Args& args, MPI_Comm comm)
{
  char exe[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string dir =
      n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : std::string("./tuberflow");
  dir.resize(dir.find_last_of('/') + 1);
  const std::string path = dir + "libtuberflow_fem_plugin.so";
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!handle)
    throw std::runtime_error("cannot load the FEM plugin " + path + ": " + dlerror());
  using Main = int (*)(const std::vector<std::string>*, MPI_Comm);
  auto entry = reinterpret_cast<Main>(dlsym(handle, "tuberflow_fem_plugin_main"));
  if (!entry)
    throw std::runtime_error("the FEM plugin " + path + " lacks tuberflow_fem_plugin_main");
  return entry(&args, comm); // the plugin stays loaded until exit (deal.II cannot be unloaded)
}
} // namespace tuberflow::apps
