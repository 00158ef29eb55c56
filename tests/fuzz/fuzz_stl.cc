// libFuzzer harness: the STL reader (dem::read_stl, ASCII and binary). A bad file must be a
// std::invalid_argument or std::runtime_error, never a crash, a leak or undefined behaviour.
#include "dem/walls.h"
#include "fuzz_input.h"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string file = tuberflow::fuzz::input_file(data, size, ".stl");
  try
  {
    (void)tuberflow::dem::read_stl(file, 1e-3);
  }
  catch (const std::invalid_argument&)
  {
  }
  catch (const std::runtime_error&)
  {
  }
  return 0;
}
