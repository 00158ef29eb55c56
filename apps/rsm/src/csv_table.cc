#include "rsm/csv_table.h"
#include "util/csv.h"
#include "util/text.h"

#include "util/input_error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

namespace tuberflow::apps::rsm
{
namespace
{
/// Levenshtein distance, for "did you mean" hints.
std::size_t edit_distance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
  {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] =
          std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
/// The '_'-separated words of a name.
std::set<std::string> words(const std::string& s)
{
  std::set<std::string> w;
  std::size_t start = 0;
  while (start <= s.size())
  {
    const auto end = std::min(s.find('_', start), s.size());
    if (end > start)
      w.insert(s.substr(start, end - start));
    start = end + 1;
  }
  return w;
}

/// Every word of a is a word of b (and a has at least two words).
bool words_subset(const std::string& a, const std::string& b)
{
  const auto wa = words(a), wb = words(b);
  return wa.size() >= 2 && std::includes(wb.begin(), wb.end(), wa.begin(), wa.end());
}
} // namespace

std::string CsvTable::where(int line) const
{
  return file + ":" + std::to_string(line) + ": ";
}

int CsvTable::column(const std::string& name) const
{
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

int CsvTable::require_column(const std::string& name, const std::string& role) const
{
  const int c = column(name);
  if (c >= 0)
    return c;
  std::string list, hint;
  std::size_t best = std::string::npos;
  for (const auto& h : header)
  {
    list += (list.empty() ? "" : ", ") + h;
    const std::size_t d = edit_distance(name, h);
    // a near miss: a typo (a few edits), one name contained in the other (a dropped unit suffix),
    // or the words of one a subset of the other's (a dropped word: debris_rate)
    const bool near = d <= std::max<std::size_t>(2, std::max(name.size(), h.size()) / 5) ||
                      (h.size() >= 3 &&
                       (name.find(h) != std::string::npos || h.find(name) != std::string::npos)) ||
                      words_subset(name, h) || words_subset(h, name);
    if (near && d < best)
      best = d, hint = h;
  }
  throw InputError(where(header_line) + "no " + role + " column '" + name +
                   "' in the header (it has: " + list + ")" +
                   (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
}

std::vector<double> CsvTable::numbers(int c) const
{
  std::vector<double> v;
  v.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    const std::string& cell = rows[r][c];
    if (cell.empty())
      throw InputError(where(row_lines[r]) + "column '" + header[c] +
                       "': empty cell (a number is needed)");
    double x = 0;
    if (!util::parse_finite(cell, x))
      throw InputError(where(row_lines[r]) + "column '" + header[c] + "': '" + cell +
                       "' is not a finite number");
    v.push_back(x);
  }
  return v;
}

CsvTable read_csv_table(const std::string& path)
{
  const util::CsvFile f = util::read_csv(path, util::CsvQuotes::strip);
  CsvTable t;
  t.file = path;
  if (f.rows.empty())
    throw InputError(path + ":" + std::to_string(std::max(f.lines, 1)) +
                     ": no header line (the file is empty or holds only comments)");
  const util::CsvRow& header = f.rows.front();
  t.header_line = header.line;
  for (std::size_t i = 0; i < header.cells.size(); ++i)
  {
    if (header.cells[i].empty())
      throw InputError(t.where(header.line) + "header column " + std::to_string(i + 1) + " has no name");
    for (std::size_t j = 0; j < i; ++j)
      if (header.cells[j] == header.cells[i])
        throw InputError(t.where(header.line) + "duplicate column name '" + header.cells[i] + "' (columns " +
                         std::to_string(j + 1) + " and " + std::to_string(i + 1) + ")");
  }
  t.header = header.cells;
  for (std::size_t r = 1; r < f.rows.size(); ++r)
  {
    const util::CsvRow& row = f.rows[r];
    if (row.cells.size() != t.header.size())
      throw InputError(t.where(row.line) + std::to_string(row.cells.size()) + " cells, but the header (line " +
                       std::to_string(t.header_line) + ") has " + std::to_string(t.header.size()) + " columns");
    t.rows.push_back(row.cells);
    t.row_lines.push_back(row.line);
  }
  return t;
}
} // namespace tuberflow::apps::rsm
