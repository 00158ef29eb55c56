#pragma once
// Command-line conventions shared by every `tuberflow` subcommand: apps/util/include/util/command.h.
#include "util/command.h"
