#pragma once
// The one input-error type of the project. A user error in the input: the message names the key
// (or file and line), the value given and what is allowed; it is thrown before any output is
// written, and every command maps it (any std::invalid_argument) to exit code 2.
//
// It is defined once, in fem/include/fem/input_error.h, because that header is free of deal.II
// and fem/ is the lowest library that throws it (dem/ reports std::invalid_argument, which the
// case layer turns into InputError with the key); apps/ includes only that header of fem/.
#include "fem/input_error.h"

namespace tuberflow
{
using InputError = fem::InputError;
} // namespace tuberflow
