#pragma once
// A text output file written whole (at the end) under a temporary name (NAME.part) and renamed
// when complete, so a crash never leaves a half-written file under its final name. Time series,
// written while the run goes, are SeriesFile (series_file.h). Only the writing rank opens it,
// in the observer's start() (the output directory exists from then on).
#include "dem/output.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace tuberflow::apps
{
class OutputFile
{
public:
  /// `active`: the writing rank; on the others every call is a no-op.
  OutputFile(std::string path, bool active) : path_(std::move(path)), active_(active) {}
  /// Opens `path`.part.
  void open()
  {
    if (active_)
      out_.open(path_ + ".part");
  }
  bool active() const { return active_; }
  /// The stream (writes go nowhere on inactive ranks).
  std::ostream& out() { return out_; }
  /// Closes and renames to the final name (once).
  void commit()
  {
    if (!active_ || committed_)
      return;
    out_.close(); // a full disk fails here: no rename of an incomplete file
    if (!out_)
      throw std::runtime_error("cannot write " + path_ + ".part: " + std::strerror(errno));
    dem::commit_file(path_);
    committed_ = true;
  }

private:
  std::string path_;
  bool active_;
  bool committed_ = false;
  std::ofstream out_;
};
} // namespace tuberflow::apps
