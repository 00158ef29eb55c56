// Benchmark driver (not a test) of tests/benchmarks/fem_belt.sh: builds a FemPart from a part
// file through the coupling's factory, advances it STEPS times and prints one JSON line with the
// set-up time, the first step (which factorises the step operator), the mean of the other steps
// and the peak memory. The loads are the part file's own (Boundary conditions).
//   usage: tuberflow_fem_part_bench PART.prm STEPS [COUPLED_IDS, default 2]
#include "coupling/fem_part_factory.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <sys/resource.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

int main(int argc, char** argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (argc < 3)
  {
    std::cerr << "usage: tuberflow_fem_part_bench PART.prm STEPS [COUPLED_IDS]\n";
    return 2;
  }
  const MPI_Comm comm = MPI_COMM_WORLD;
  tuberflow::coupling::FemPartOptions options;
  options.part_file = argv[1];
  const unsigned int steps = std::stoul(argv[2]);
  std::istringstream ids(argc > 3 ? argv[3] : "2");
  for (std::string id; std::getline(ids, id, ',');)
    options.coupled_boundary_ids.insert(std::stoi(id));

  dealii::Timer timer(comm, true);
  const auto part = tuberflow::coupling::create_fem_part(options, comm);
  const double setup = timer.wall_time();
  double first = 0.0, rest = 0.0;
  unsigned long long iterations = 0;
  for (unsigned int k = 0; k < steps; ++k)
  {
    timer.restart();
    part->advance();
    (k == 0 ? first : rest) += timer.wall_time();
    iterations += part->statistics().iterations;
  }
  std::vector<double> u, v;
  part->surface_state(u, v);
  double u_max = 0.0;
  for (std::size_t i = 2; i < u.size(); i += 3)
    u_max = std::max(u_max, std::abs(u[i]));
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double rss_mb = dealii::Utilities::MPI::max(usage.ru_maxrss / 1024.0, comm);
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    std::cout << "{\"dofs\": " << part->statistics().dofs << ", \"steps\": " << steps
              << ", \"setup_s\": " << setup << ", \"first_step_s\": " << first
              << ", \"step_s\": " << (steps > 1 ? rest / (steps - 1) : first)
              << ", \"iterations_per_step\": " << double(iterations) / steps
              << ", \"max_rss_mb\": " << rss_mb << ", \"surface_max_abs_uz_m\": " << u_max
              << "}" << std::endl;
  return 0;
}
