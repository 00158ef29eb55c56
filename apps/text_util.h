#pragma once
// Small text helpers shared by the readers of .prm and CSV files (apps/, apps/rsm, apps/validate).
#include <string>

namespace tuberflow::text
{
/// s without leading and trailing blanks (space, tab, CR, LF).
inline std::string trim(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos)
    return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}
} // namespace tuberflow::text
