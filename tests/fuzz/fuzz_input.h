#pragma once
// The fuzz input as a file: the readers under test take a path (as the commands do).
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <unistd.h>

namespace tuberflow::fuzz
{
/// Writes the input to a file of this process (the same path every call) and returns the path.
inline std::string input_file(const uint8_t* data, size_t size, const char* suffix)
{
  static const std::string path =
      "/tmp/tuberflow_fuzz_" + std::to_string(::getpid()) + std::string(suffix);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}
} // namespace tuberflow::fuzz
