#include "coupling/fem_plugin_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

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

void* open_fem_plugin(const std::string& path)
{
  // libgomp reads its environment when it is loaded, i.e. with the plugin (the executable does
  // not link it), so the limit must be in place before dlopen.
  if (std::getenv("OMP_THREAD_LIMIT") == nullptr)
  {
    // OMP_NUM_THREADS may be a list (nested levels: "4,2"); its first level is the limit.
    const char* threads = std::getenv("OMP_NUM_THREADS");
    std::string first = threads != nullptr ? std::string(threads) : std::string();
    first = first.substr(0, first.find(','));
    const bool positive = !first.empty() &&
                          first.find_first_not_of("0123456789 ") == std::string::npos &&
                          std::atoi(first.c_str()) > 0;
    setenv("OMP_THREAD_LIMIT", positive ? first.c_str() : "1", 0);
  }
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!handle)
    throw std::runtime_error("cannot load the FEM plugin " + path + ": " + dlerror());
  return handle;
}

std::unique_ptr<FemPart> load_fem_part(const FemPartOptions& options, MPI_Comm comm,
                                         const std::string& plugin)
{
  void* handle = open_fem_plugin(plugin);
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
