#include "util/text.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace tuberflow::util
{
std::string trim(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos)
    return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string significant(double v, int digits)
{
  std::ostringstream o;
  o.precision(digits);
  o << v;
  return o.str();
}

std::string shortest(double v)
{
  if (!std::isfinite(v))
    return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ec == std::errc() ? ptr : buf);
}

bool parse_finite(const std::string& s, double& v)
{
  if (s.empty())
    return false;
  const char* b = s.data();
  if (*b == '+')
    ++b;
  const char* e = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(b, e, v);
  return ec == std::errc() && ptr == e && std::isfinite(v);
}
} // namespace tuberflow::util
