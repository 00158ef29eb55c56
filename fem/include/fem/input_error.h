#pragma once
// User-input errors of the FEM library.
//
// The project's one input-error type (apps/ uses it as tuberflow::InputError, apps/util/include/
// util/input_error.h, so this header must stay free of deal.II): the message names the key, the
// value given and what is allowed; main() maps any std::invalid_argument to exit code 2.
#include <cctype>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tuberflow::fem
{
struct InputError : std::invalid_argument
{
  using std::invalid_argument::invalid_argument;
};

/// Throws Error (InputError unless the caller needs a type of its own) "<key> = <value> is
/// invalid: allowed <allowed>" unless `ok`.
template <typename Error = InputError, typename T>
void require(const bool ok, const std::string& key, const T& value, const std::string& allowed)
{
  if (!ok)
  {
    std::ostringstream msg;
    msg << key << " = " << value << " is invalid: allowed " << allowed;
    throw Error(msg.str());
  }
}

/// True if `text` is exactly one number (std::stod consumes all of it); its value in `value`.
inline bool parse_double(const std::string& text, double& value)
{
  std::size_t used = 0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception&)
  {
    return false;
  }
  return used != 0 && used == text.size();
}

/// The value of a key without a default (declared "" with Patterns::Anything; `key` is its full
/// path, for messages): InputError "<key> is not set; it is required, <allowed>" when `text` is
/// blank, "<key> = <text> is invalid: allowed a number" when it is not one number. The range is
/// the caller's check (validate()).
inline double required_number(const std::string& text, const std::string& key,
                              const std::string& allowed)
{
  const auto b = text.find_first_not_of(" \t");
  if (b == std::string::npos)
    throw InputError(key + " is not set; it is required, " + allowed);
  const std::string t = text.substr(b, text.find_last_not_of(" \t") - b + 1);
  double v = 0.0;
  if (!parse_double(t, v))
    throw InputError(key + " = " + t + " is invalid: allowed a number");
  return v;
}

/// The value of an optional key without a default: NaN when `text` is blank (the caller decides
/// where it is required), else as required_number.
inline double optional_number(const std::string& text, const std::string& key,
                              const std::string& allowed)
{
  if (text.find_first_not_of(" \t") == std::string::npos)
    return std::numeric_limits<double>::quiet_NaN();
  return required_number(text, key, allowed);
}
} // namespace tuberflow::fem
