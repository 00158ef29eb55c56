#pragma once
// A case as a model of the validation workflow (apps/validate): what the Paper 1 rig
// (machines/paper1_rig/rig_model.h) and the Paper 2 separator (machines/paper2_separator/
// separator_model.h) share. A measured setting becomes one run of the base .prm with the setting's
// variables written into the machine's keys; every model parameter (a declared candidate effect:
// inputs/validation/catalogue.prm, --candidate) is a key of the case, its baseline the base file's
// value. A selection key (rack type, tuber shape) is numbered by its options in declared order,
// both as a candidate and as a setting variable.
#include "case/case_run.h"
#include "validate/validation.h"

#include <mpi.h>

#include <functional>
#include <string>
#include <vector>

namespace tuberflow::apps
{
/// A column of the measurement file and the case key it sets in each run.
struct SettingVariable
{
  const char* variable; ///< column name, e.g. "belt_speed_m_per_min"
  const char* key;      ///< .prm key, e.g. "Paper1 rig/belt speed"
  double to_si;         ///< factor from the column's unit to the key's (SI); 1 for a selection
                        ///< key, whose column holds the option's number
};

struct CaseModelSpec
{
  std::string base_prm;
  /// The machine section the base case must enable (its Machine::section()), and the message.
  std::string machine_section, wrong_case_message;
  std::vector<SettingVariable> variables;
  /// Columns the model reads no key from (the rig's `repetitions`: the measurement's noise).
  std::vector<std::string> ignored_variables;
  /// The model's observables from a finished run (on every rank of the run's communicator).
  std::function<validate::ModelOutput(const RunResult&)> output;
};

/// The validate::Model of the case: base values and checks of candidate keys, selection options,
/// and the callback that runs every setting on `comm` (scratch output under the system's temporary
/// directory, removed after each run). InputError if the base case is not the machine's.
validate::Model case_model(const CaseModelSpec& spec, MPI_Comm comm);

/// The binomial standard error [percentage points] of a simulated percentage of k out of N
/// counted items, with p = (k + 1/2) / (N + 1) so that 0 % and 100 % keep a non-zero error.
double binomial_percent_error(double k, double N);
} // namespace tuberflow::apps
