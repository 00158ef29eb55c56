// `validate_analytic SUBCOMMAND ...`: the `tuberflow validate` driver with the analytic stand-in
// model, with main()'s exit-code conventions (apps/main.cc), for the command-line tests.
#include "analytic_model.h"
#include "commands.h"
#include "validate_command.h"

#include <mpi.h>

#include <iostream>

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  int rank = 0, code = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  try
  {
    code = tuberflow::validate::validate_main(tuberflow::apps::Args(argv + 1, argv + argc),
                                              MPI_COMM_WORLD,
                                              tuberflow::validate::analytic::factory());
  }
  catch (const tuberflow::apps::HelpRequested& h)
  {
    if (rank == 0)
      std::cout << h.what();
  }
  catch (const std::invalid_argument& e)
  {
    if (rank == 0)
      std::cerr << "input error: " << e.what() << std::endl;
    code = 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "error (rank " << rank << "): " << e.what() << std::endl;
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}
