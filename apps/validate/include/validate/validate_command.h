#pragma once
// `tuberflow validate compare|diagnose|calibrate|synth|loop BASE.prm ...` — the users' loop
// (apps/validate/README.md). The model is whatever the factory builds from the base .prm: the
// Paper 1 rig (apps/machines/paper1_rig/rig_model.h), or the tests' analytic stand-in.
#include "util/command.h"
#include "validate/validation.h"

namespace tuberflow::validate
{
/// Runs a validate subcommand on comm (rank 0 prints and writes). Exit codes: 0 the model passes
/// (compare: chi^2 p >= pass p; diagnose/loop: nothing missing or an effect found; calibrate:
/// calibrated p >= fail p; synth: written), 1 it does not, and InputError (-> 2) for bad input.
/// --help throws apps::HelpRequested.
int validate_main(const apps::Args& args, MPI_Comm comm, const ModelFactory& factory);

/// The usage text.
const char* validate_usage();
} // namespace tuberflow::validate
