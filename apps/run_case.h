#pragma once
// One DEM case run from a .prm file: the engine of `tuberflow run` and of `tuberflow sweep`.
#include "case_setup.h"

#include <mpi.h>

#include <string>
#include <vector>

namespace tuberflow::apps
{
struct RunOptions
{
  std::string case_file, output_dir, restart;
  std::vector<std::string> overrides;
  bool print_parameters = false;
  bool quiet = false; ///< no start-up and progress lines (sweeps)
  bool keep_output = true; ///< false: remove DIR after the run (model evaluations)
};

/// Headline results (on every rank of the communicator).
struct RunResult
{
  std::string case_name, output_dir;
  double wall_time = 0; ///< [s]
  long long steps = 0;
  bool rig = false;     ///< the Paper 1 rig was enabled; then:
  Paper1RigSpec rig_spec;
  bool belt_empty = false;          ///< every tuber retained or gone before the end time
  double relative_throughput = 0;   ///< T_rel by mass (Eq. 2) [%]
  double relative_throughput_count = 0; ///< ... by count [%]
  long long omega_samples = 0;
  std::vector<double> omega_values;     ///< every sample, in tuber id order [rad/s]
  long long retained_tubers = 0;
  double omega_mean = 0, omega_std = 0; ///< [rad/s] (0 without samples)
};

/// Reads, runs and writes DIR/summary.json etc. Throws InputError before writing anything.
RunResult run_case(const RunOptions& opt, MPI_Comm comm);
} // namespace tuberflow::apps
