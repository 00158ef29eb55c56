#pragma once
// Shared fixtures of the validation tests: MPI for the tests that build a DistributedModel or run
// the driver, the Paper 1 settings, synthetic data from the analytic model.
#include "analytic_model.h"
#include "validate/measurement_csv.h"
#include "validate/synthesize.h"

#include <gtest/gtest.h>
#include <mpi.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace tuberflow::validate::test
{
/// MPI for the tests that need it (the driver, the distributed model): ensure_mpi() initialises
/// it on first use (singleton start-up costs most of a second, so the other tests skip it); the
/// global environment (test_main_mpi.cc) finalises it after all tests.
inline void ensure_mpi()
{
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised)
    MPI_Init(nullptr, nullptr);
}

class MpiEnvironment : public ::testing::Environment
{
public:
  void TearDown() override
  {
    int initialised = 0, finalised = 0;
    MPI_Initialized(&initialised);
    MPI_Finalized(&finalised);
    if (initialised && !finalised)
      MPI_Finalize();
  }
};

inline const std::string data_dir = TUBERFLOW_VALIDATION_TEST_DATA;
inline const std::string work_dir = TUBERFLOW_VALIDATION_WORK;

/// Writes text to WORK/name and returns the path. Atomic (a per-process temporary, renamed), as
/// tests running in parallel processes may write the same file.
inline std::string write_file(const std::string& name, const std::string& text)
{
  const std::string path = work_dir + "/" + name;
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  std::ofstream(tmp) << text;
  std::rename(tmp.c_str(), path.c_str());
  return path;
}

/// The 23 potato sets of Paper 1, Table 2 (with a repetitions column).
inline std::vector<Setting> paper1_settings(std::vector<std::string>* variables = nullptr)
{
  return read_settings(data_dir + "/paper1_settings.csv", variables);
}

/// Relative error of one filmed sample in the synthetic data (and known to the comparison).
constexpr double video_error = 0.05;
/// The analytic model's seed for the synthetic truth: an independent realisation of its noise.
constexpr double truth_seed = 1001;

/// Synthetic Paper 1 data from the analytic model with a hidden effect.
inline MeasurementSet synthetic_data(const Overrides& hidden, std::uint64_t seed)
{
  std::vector<std::string> variables;
  const auto settings = paper1_settings(&variables);
  const auto base = analytic::default_parameters();
  NoiseSpec noise;
  noise.seed = seed;
  noise.sample_relative_error = video_error;
  noise.realisation_overrides = {{analytic::seed_key, truth_seed}};
  return synthesize([&](const std::vector<Setting>& s, const Overrides& o)
                    { return analytic::evaluate(base, s, o); },
                    hidden, settings, variables, noise);
}
} // namespace tuberflow::validate::test
