// libFuzzer harness: the .prm reader (apps/util/prm_reader.h) on a declaration like a case's
// (numbers with ranges, a selection, a list, a bool, a subsection). Bad input must be an
// InputError, never a crash, a leak or undefined behaviour.
#include "fuzz_input.h"
#include "util/input_error.h"
#include "util/prm_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  using namespace tuberflow::prm;
  using namespace tuberflow::prm::Patterns;
  ParameterHandler prm;
  prm.enter_subsection("Simulation");
  prm.declare_entry("end time", "1", Double(0), "[s]");
  prm.declare_entry("time step", "0", Double(0), "[s]");
  prm.declare_entry("gravity", "0, 0, -9.81", List(Double(), 3, 3), "[m/s^2]");
  prm.leave_subsection();
  prm.enter_subsection("Materials");
  prm.enter_subsection("grain");
  prm.declare_entry("Young's modulus", "1e7", Double(0), "[Pa]");
  prm.declare_entry("Poisson ratio", "0.3", Double(-1, 0.5), "[-]");
  prm.declare_entry("model", "hertz", Selection("hertz|linear"), "");
  prm.declare_entry("enable", "false", Bool(), "");
  prm.declare_entry("count", "1", Integer(0, 1000), "");
  prm.declare_entry("name", "", Anything(), "");
  prm.leave_subsection();
  prm.leave_subsection();
  const std::string file = tuberflow::fuzz::input_file(data, size, ".prm");
  for (const bool skip : {false, true})
    try
    {
      prm.parse_input(file, "", skip);
      prm.enter_subsection("Simulation");
      (void)prm.get_double("end time");
      (void)prm.get("gravity");
      prm.leave_subsection();
    }
    catch (const tuberflow::InputError&)
    {
    }
  return 0;
}
