#include "util/csv.h"

#include "util/input_error.h"
#include "util/text.h"

#include <fstream>

namespace tuberflow::util
{
namespace
{
/// UTF-8 byte-order mark.
const std::string bom = "\xEF\xBB\xBF";

std::vector<std::string> split_cells(const std::string& line, CsvQuotes quotes)
{
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true)
  {
    const auto comma = line.find(',', start);
    std::string c = trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (quotes == CsvQuotes::strip && c.size() >= 2 && c.front() == '"' && c.back() == '"')
      c = trim(c.substr(1, c.size() - 2));
    cells.push_back(c);
    if (comma == std::string::npos)
      break;
    start = comma + 1;
  }
  return cells;
}
} // namespace

CsvFile read_csv(const std::string& path, CsvQuotes quotes)
{
  std::ifstream in(path);
  if (!in)
    throw InputError(path + ": cannot open the file (missing or unreadable)");
  CsvFile f;
  f.path = path;
  std::string text;
  while (std::getline(in, text))
  {
    ++f.lines;
    if (f.lines == 1 && text.rfind(bom, 0) == 0)
      text.erase(0, bom.size());
    const std::string t = trim(text);
    if (t.empty() || t[0] == '#')
      continue;
    if (quotes == CsvQuotes::reject && t.find('"') != std::string::npos)
      throw InputError(path + ":" + std::to_string(f.lines) +
                       ": quoted fields are not supported; fields are plain comma-separated numbers and names");
    f.rows.push_back({f.lines, split_cells(t, quotes)});
  }
  return f;
}
} // namespace tuberflow::util
