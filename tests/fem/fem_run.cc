// Stand-alone driver of the `fem` subcommand (for tests/benchmarks/fem_belt.sh when the
// `tuberflow` executable is not built): tuberflow_fem_run CASE.prm [--output DIR]. Exit 2 on bad input.
#include <deal.II/base/mpi.h>

#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tuberflow::apps
{
int fem_command(const std::vector<std::string>& args, MPI_Comm comm);
}

int main(int argc, char** argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  constexpr int exit_bad_input = 2;
  constexpr int exit_failure = 1;
  try
  {
    return tuberflow::apps::fem_command(std::vector<std::string>(argv + 1, argv + argc),
                                        MPI_COMM_WORLD);
  }
  catch (const std::invalid_argument& e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return exit_bad_input;
  }
  catch (const std::exception& e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return exit_failure;
  }
}
