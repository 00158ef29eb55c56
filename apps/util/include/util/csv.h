#pragma once
// The one CSV reader (measurement files of apps/validate, study tables of apps/rsm, the time
// series that tests and scripts read): one header line and data lines of comma-separated cells.
// Lines starting with '#' and blank lines are skipped; a UTF-8 byte-order mark on the first line
// (spreadsheet exports) is dropped; every cell is trimmed; a trailing comma gives a last, empty
// cell. Quoting is not part of the format: by policy a pair of double quotes around a cell is
// removed, or any '"' is an input error. Errors are tuberflow::InputError "FILE:LINE: problem",
// LINE counting from 1 in the file as written.
#include <string>
#include <vector>

namespace tuberflow::util
{
struct CsvRow
{
  int line = 0; ///< line in the file (from 1)
  std::vector<std::string> cells;
};

struct CsvFile
{
  std::string path;
  std::vector<CsvRow> rows; ///< every non-comment, non-blank line, the header first
  int lines = 0;            ///< lines in the file
};

enum class CsvQuotes
{
  strip, ///< "a" -> a (one pair around a whole cell)
  reject ///< InputError "FILE:LINE: quoted fields are not supported; ..."
};

/// Reads the file; InputError "FILE: cannot open the file (missing or unreadable)" if it cannot.
CsvFile read_csv(const std::string& path, CsvQuotes quotes);
} // namespace tuberflow::util
