#pragma once
// A time series written while the run goes (timeseries.csv and the machines' series): the file
// has its final name from the start and every row reaches the operating system as it is written
// (one write(2) per row, no user-space buffer), so a run that is killed (kill -9, a node lost)
// keeps every row up to its last one, and a row is never half in the file: a signal cannot end
// the process inside a write to a regular file. (The kernel's page cache survives the process;
// a power cut can still lose what it has not written to disk: no fsync per row.) Files written
// whole at the end (summary.json, the rig's samples) keep the rename rule of output_file.h.
// Only the writing rank opens it, in the observer's start(); on the others every call is a no-op.
#include <functional>
#include <sstream>
#include <string>

namespace tuberflow::apps
{
class SeriesFile
{
public:
  /// `active`: the writing rank.
  SeriesFile(std::string path, bool active) : path_(std::move(path)), active_(active) {}
  ~SeriesFile() { close(); }
  SeriesFile(const SeriesFile&) = delete;
  SeriesFile& operator=(const SeriesFile&) = delete;

  bool active() const { return active_; }
  const std::string& path() const { return path_; }
  /// Creates (truncates) the file. Throws std::runtime_error if it cannot.
  void open();
  /// A restarted run continuing into the directory of the run it continues: keeps the file's
  /// complete lines if its first line equals `header` (without the newline), dropping every row
  /// for which `keep(row)` is false and an incomplete last line (a kill during a write); the
  /// rewrite is atomic (temporary file, rename). Returns the rows kept, or -1 if there was no
  /// such file (then nothing is changed and open() is the caller's next call).
  long long resume(const std::string& header, const std::function<bool(const std::string&)>& keep);
  /// The row being built (a whole row or the header, ending in '\n').
  std::ostream& out() { return row_; }
  /// Writes the row built in out() with one write(2).
  void end_row();
  void close();

private:
  void open_for_append();
  std::string path_;
  bool active_;
  int fd_ = -1;
  std::ostringstream row_;
};
} // namespace tuberflow::apps
