// MPI for the tests: gtest_main provides main(); tests that need MPI call ensure_mpi(), and this
// global environment finalises it after all tests (test_helpers.h).
#include "test_helpers.h"

static ::testing::Environment* const mpi_environment =
    ::testing::AddGlobalTestEnvironment(new tuberflow::validate::test::MpiEnvironment);
