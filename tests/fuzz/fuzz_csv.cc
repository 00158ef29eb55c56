// libFuzzer harness: the CSV reader (apps/util/csv.h), the measurement file of `validate`
// (apps/validate/measurement_csv.h) and the RSM study table (apps/rsm/csv_table.h) on the same
// bytes. Bad input must be an InputError, never a crash, a leak or undefined behaviour.
#include "fuzz_input.h"
#include "rsm/csv_table.h"
#include "util/csv.h"
#include "util/input_error.h"
#include "validate/measurement_csv.h"

#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string file = tuberflow::fuzz::input_file(data, size, ".csv");
  auto quietly = [](auto&& read) {
    try
    {
      read();
    }
    catch (const tuberflow::InputError&)
    {
    }
  };
  quietly([&] { tuberflow::util::read_csv(file, tuberflow::util::CsvQuotes::strip); });
  quietly([&] { tuberflow::util::read_csv(file, tuberflow::util::CsvQuotes::reject); });
  quietly([&] { tuberflow::validate::read_measurements(file); });
  quietly([&] { tuberflow::apps::rsm::read_csv_table(file); });
  return 0;
}
