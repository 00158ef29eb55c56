#pragma once
// User-input errors of the FEM library.
//
// The project's one input-error type (apps/ uses it as tuberflow::InputError, apps/util/include/
// util/input_error.h, so this header must stay free of deal.II): the message names the key, the
// value given and what is allowed; main() maps any std::invalid_argument to exit code 2.
#include <sstream>
#include <stdexcept>
#include <string>

namespace tuberflow::fem
{
struct InputError : std::invalid_argument
{
  using std::invalid_argument::invalid_argument;
};

/// Throws InputError "<key> = <value> is invalid: allowed <allowed>" unless `ok`.
template <typename T>
void require(const bool ok, const std::string& key, const T& value, const std::string& allowed)
{
  if (!ok)
  {
    std::ostringstream msg;
    msg << key << " = " << value << " is invalid: allowed " << allowed;
    throw InputError(msg.str());
  }
}
} // namespace tuberflow::fem
