#pragma once
// Small text helpers shared by the readers of .prm and CSV files and the writers of reports
// (apps/case, apps/machines, apps/rsm, apps/validate).
#include <string>

namespace tuberflow::util
{
/// s without leading and trailing blanks (space, tab, CR, LF).
std::string trim(const std::string& s);

/// v with `digits` significant digits (ostream's default float format), for progress lines.
std::string significant(double v, int digits);

/// v as an ostream writes it by default (6 significant digits), for messages.
inline std::string num(double v)
{
  return significant(v, 6);
}

/// Shortest text that reads back as exactly v ("0.1", "1e-05", "83.125"; "nan", "inf", "-inf").
std::string shortest(double v);

/// Parses a whole string as a finite decimal number (a leading '+' allowed); false for anything
/// else (empty, trailing characters, out of range, inf, nan).
bool parse_finite(const std::string& s, double& v);
} // namespace tuberflow::util
