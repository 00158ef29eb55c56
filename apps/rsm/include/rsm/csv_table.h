#pragma once
// The data table of a response-surface study: a CSV file (util/csv.h: one header line of column
// names, one line per run, '#' comments and blank lines ignored, one pair of double quotes around
// a cell removed) with distinct, non-empty column names and as many cells per line as columns.
// Every problem is reported as tuberflow::InputError "FILE:LINE: problem", LINE counting from 1
// in the file as written.
#include <string>
#include <vector>

namespace tuberflow::apps::rsm
{
struct CsvTable
{
  std::string file;
  std::vector<std::string> header;
  int header_line = 0;
  std::vector<std::vector<std::string>> rows; ///< the cells of each data line
  std::vector<int> row_lines;                 ///< the file line of each data row

  /// Index of a column, or -1.
  int column(const std::string& name) const;
  /// Index of a column; otherwise InputError "FILE:HEADER_LINE: no column 'name' (the header has
  /// ...; did you mean ...?)". `role` says what the column is for ("factor", "response").
  int require_column(const std::string& name, const std::string& role) const;
  /// The values of a column as numbers; InputError naming the line of an empty or non-numeric cell.
  std::vector<double> numbers(int column) const;
  /// "FILE:LINE: " for messages.
  std::string where(int line) const;
};

/// Reads and checks the table: the file exists, there is a header, the header names are non-empty
/// and distinct, every data line has as many cells as the header.
CsvTable read_csv_table(const std::string& path);
} // namespace tuberflow::apps::rsm
