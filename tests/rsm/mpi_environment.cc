// MPI for GoogleTest executables linked with GTest::gtest_main: initialised before the first test,
// finalised after the last (rsm_command asks its communicator for the rank).
#include <gtest/gtest.h>
#include <mpi.h>

namespace
{
class MpiEnvironment : public ::testing::Environment
{
public:
  void SetUp() override
  {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised)
      MPI_Init(nullptr, nullptr);
  }
  void TearDown() override
  {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised)
      MPI_Finalize();
  }
};

[[maybe_unused]] ::testing::Environment* const mpi_environment =
    ::testing::AddGlobalTestEnvironment(new MpiEnvironment);
} // namespace
