#pragma once
// `tuberflow rsm --data FILE.csv --output DIR`: response-surface analysis of a designed study
// (Box–Behnken in Paper 2): full quadratic fits with ANOVA per response, and the settings that
// maximise the Derringer–Suich desirability of all responses. See apps/rsm/README.md.
#include "util/command.h"

namespace tuberflow::apps
{
int rsm_command(const Args& args, MPI_Comm comm);
} // namespace tuberflow::apps
