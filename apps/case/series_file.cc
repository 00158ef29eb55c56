#include "case/series_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace tuberflow::apps
{
namespace
{
constexpr mode_t file_mode = 0644; // rw-r--r--, as std::ofstream would create it

std::runtime_error io_error(const std::string& what, const std::string& path)
{
  return std::runtime_error(what + " " + path + ": " + std::strerror(errno));
}
} // namespace

void SeriesFile::open()
{
  if (!active_)
    return;
  close();
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, file_mode);
  if (fd_ < 0)
    throw io_error("cannot create", path_);
}

void SeriesFile::open_for_append()
{
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND);
  if (fd_ < 0)
    throw io_error("cannot open", path_);
}

long long SeriesFile::resume(const std::string& header,
                             const std::function<bool(const std::string&)>& keep)
{
  if (!active_)
    return -1;
  std::ifstream in(path_, std::ios::binary);
  std::string first;
  if (!in || !std::getline(in, first) || first != header || in.eof())
    return -1;
  const std::string part = path_ + ".part";
  long long kept = 0;
  {
    std::ofstream out(part, std::ios::binary);
    out << header << '\n';
    std::string line;
    // getline() sets eof on a last line without its newline: that line is incomplete.
    while (std::getline(in, line) && !in.eof())
      if (keep(line))
        out << line << '\n', ++kept;
    if (!out.flush())
      throw io_error("cannot write", part);
  }
  if (std::rename(part.c_str(), path_.c_str()) != 0)
    throw io_error("cannot rename to", path_);
  close();
  open_for_append();
  return kept;
}

void SeriesFile::end_row()
{
  const std::string s = row_.str();
  row_.str("");
  if (fd_ < 0)
    return;
  std::size_t done = 0;
  while (done < s.size())
  {
    const ssize_t n = ::write(fd_, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0)
      throw io_error("cannot write", path_);
    done += static_cast<std::size_t>(n);
  }
}

void SeriesFile::close()
{
  if (fd_ >= 0)
    ::close(fd_);
  fd_ = -1;
}
} // namespace tuberflow::apps
