#pragma once
// Running a helper program (the plotting scripts) and waiting for it.
#include <string>
#include <vector>

namespace tuberflow::util
{
/// Runs argv[0] (searched on PATH when it has no '/') with arguments, waits; returns its exit
/// status (-1 when it could not start or was killed).
int run_process(const std::vector<std::string>& argv);
} // namespace tuberflow::util
