// `validate_analytic SUBCOMMAND ...`: the `tuberflow validate` driver with the analytic stand-in
// model, with main()'s exit-code conventions (apps/main.cc), for the command-line tests.
#include "analytic_model.h"
#include "util/command.h"
#include "validate/validate_command.h"

#include <mpi.h>


int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  const int code = tuberflow::apps::run_with_exit_codes(
      [&] {
        return tuberflow::validate::validate_main(tuberflow::apps::Args(argv + 1, argv + argc),
                                                  MPI_COMM_WORLD,
                                                  tuberflow::validate::analytic::factory());
      },
      MPI_COMM_WORLD);
  MPI_Finalize();
  return code;
}
