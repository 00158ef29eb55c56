#include "coupling/fem_plugin_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <stdexcept>

namespace tuberflow::coupling
{
std::string default_fem_plugin_path()
{
  char exe[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string dir =
      n > 0 ? std::string(exe, static_cast<std::size_t>(n)) : std::string("./tuberflow");
  dir.resize(dir.find_last_of('/') + 1);
  return dir + "libtuberflow_fem_plugin.so";
}

std::unique_ptr<FemPart> load_fem_part(const FemPartOptions& options, MPI_Comm comm,
                                         const std::string& plugin)
{
  void* handle = dlopen(plugin.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!handle)
    throw std::runtime_error("cannot load the FEM plugin " + plugin + ": " + dlerror());
  using Create = FemPart* (*)(const FemPartOptions*, MPI_Comm);
  auto create = reinterpret_cast<Create>(dlsym(handle, "tuberflow_create_fem_part"));
  if (!create)
    throw std::runtime_error("the FEM plugin " + plugin + " lacks tuberflow_create_fem_part");
  std::unique_ptr<FemPart> part(create(&options, comm));
  if (!part)
    throw std::runtime_error("the FEM plugin " + plugin + " returned no part");
  return part;
}
} // namespace tuberflow::coupling
