// libFuzzer harness: the checkpoint reader of `tuberflow compare` (dem::read_state, the HDF5
// reader of dem/src/output.cc that --restart uses too). A bad file must be a
// std::invalid_argument, never a crash, a leak or undefined behaviour in tuberflow's code (HDF5
// itself is not instrumented).
#include "dem/output.h"
#include "fuzz_input.h"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string file = tuberflow::fuzz::input_file(data, size, ".h5");
  try
  {
    (void)tuberflow::dem::read_state(file);
  }
  catch (const std::invalid_argument&)
  {
  }
  return 0;
}
