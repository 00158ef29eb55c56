#include "util/prm_reader.h"

#include "util/input_error.h"
#include "util/text.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace tuberflow::prm
{
namespace
{
using util::trim;

/// Trims and collapses runs of white space (deal.II compares names this way).
std::string normalise(const std::string& s)
{
  std::string out;
  bool space = false;
  for (char c : trim(s))
  {
    if (c == ' ' || c == '\t')
      space = true;
    else
    {
      if (space)
        out += ' ';
      out += c;
      space = false;
    }
  }
  return out;
}

bool parse_double(const std::string& s, double& v)
{
  const std::string t = trim(s);
  if (t.empty())
    return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && errno != ERANGE;
}

std::string number(double v)
{
  if (v >= Patterns::max_double)
    return "MAX_DOUBLE";
  if (v <= -Patterns::max_double)
    return "-MAX_DOUBLE";
  std::ostringstream o;
  o << v;
  return o.str();
}
} // namespace

namespace Patterns
{
bool Double::match(const std::string& s) const
{
  double v;
  return parse_double(s, v) && v >= lo_ && v <= hi_;
}
std::string Double::description() const
{
  return "[Double " + number(lo_) + "..." + number(hi_) + " (inclusive)]";
}

bool Integer::match(const std::string& s) const
{
  const std::string t = trim(s);
  if (t.empty())
    return false;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  return end == t.c_str() + t.size() && v >= lo_ && v <= hi_;
}
std::string Integer::description() const
{
  auto n = [](long long v) {
    return v >= max_int ? std::string("MAX_INT") : v <= -max_int ? std::string("-MAX_INT") : std::to_string(v);
  };
  return "[Integer range " + n(lo_) + "..." + n(hi_) + " (inclusive)]";
}

Selection::Selection(const std::string& options) : text_(options), options_(split_string_list(options, '|')) {}
bool Selection::match(const std::string& v) const
{
  return std::find(options_.begin(), options_.end(), trim(v)) != options_.end();
}
std::string Selection::description() const { return "[Selection " + text_ + " ]"; }

bool List::match(const std::string& v) const
{
  const auto parts = split_string_list(v);
  if (parts.size() < min_ || parts.size() > max_)
    return false;
  return std::all_of(parts.begin(), parts.end(), [&](const std::string& p) { return inner_->match(p); });
}
std::string List::description() const
{
  return "[List of <" + inner_->description() + "> of length " + std::to_string(min_) + "..." +
         (max_ == 4294967295u ? std::string("4294967295") : std::to_string(max_)) + " (inclusive)]";
}
} // namespace Patterns

std::vector<std::string> split_string_list(const std::string& s, char delimiter)
{
  std::vector<std::string> out;
  if (trim(s).empty())
    return out;
  std::stringstream ss(s);
  for (std::string piece; std::getline(ss, piece, delimiter);)
    out.push_back(trim(piece));
  if (!s.empty() && s.back() == delimiter)
    out.push_back("");
  return out;
}

ParameterHandler::Section& ParameterHandler::current()
{
  Section* s = &root_;
  for (const auto& p : path_)
    s = &s->subsections.at(p);
  return *s;
}
const ParameterHandler::Section& ParameterHandler::current() const
{
  const Section* s = &root_;
  for (const auto& p : path_)
    s = &s->subsections.at(p);
  return *s;
}

void ParameterHandler::enter_subsection(const std::string& name)
{
  const std::string n = normalise(name);
  Section& s = current();
  if (!s.subsections.count(n))
    s.section_order.push_back(n);
  s.subsections[n];
  path_.push_back(n);
}

void ParameterHandler::leave_subsection() { path_.pop_back(); }

void ParameterHandler::declare_entry(const std::string& name, const std::string& def, const Pattern& pattern,
                                     const std::string& doc)
{
  if (!pattern.match(def))
    throw std::logic_error("prm: default '" + def + "' of '" + name + "' does not match " + pattern.description());
  Section& s = current();
  const std::string n = normalise(name);
  if (!s.entries.count(n))
    s.entry_order.push_back(n);
  s.entries[n] = Entry{def, doc, std::shared_ptr<Pattern>(pattern.clone())};
}

std::vector<LogicalLine> read_logical_lines(std::istream& in, int& lines)
{
  std::vector<LogicalLine> out;
  std::string raw, pending;
  int first = 0;
  lines = 0;
  while (std::getline(in, raw))
  {
    ++lines;
    if (const auto hash = raw.find('#'); hash != std::string::npos)
      raw.resize(hash);
    if (pending.empty())
      first = lines;
    std::string t = trim(raw);
    if (!t.empty() && t.back() == '\\')
    {
      t.pop_back();
      pending += t + " ";
      continue;
    }
    const std::string l = trim(pending + t);
    pending.clear();
    if (!l.empty())
      out.push_back({first, l});
  }
  return out;
}

void ParameterHandler::set_from_file(const std::string& l, const std::string& where, bool skip_undefined)
{
  const auto eq = l.find('=');
  if (eq == std::string::npos)
    throw InputError(where + "Invalid line: " + l);
  const std::string key = normalise(l.substr(3, eq - 3)), value = trim(l.substr(eq + 1));
  auto& entries = current().entries;
  const auto it = entries.find(key);
  if (it == entries.end())
  {
    if (skip_undefined)
      return;
    throw InputError(where + "No entry with name <" + key + "> was declared in the current subsection.");
  }
  if (!it->second.pattern->match(value))
    throw InputError(where + "The entry value <" + value + "> for the entry named <" + key +
                     "> does not match the given pattern <" + it->second.pattern->description() + ">.");
  it->second.value = value;
}

void ParameterHandler::include(const std::string& l, const std::string& filename, const std::string& where,
                               bool skip_undefined)
{
  // As deal.II's ParameterHandler: the named file is read here, in the current subsection.
  // A relative name is taken relative to the including file (deal.II: the working directory).
  std::string name = trim(l.substr(7));
  if (name.empty())
    throw InputError(where + "include needs a file name");
  if (name[0] != '/')
  {
    const auto slash = filename.find_last_of('/');
    if (slash != std::string::npos)
      name = filename.substr(0, slash + 1) + name;
  }
  if (!std::ifstream(name).good())
    throw InputError(where + "cannot open included file '" + name + "'");
  parse_input(name, "", skip_undefined);
}

void ParameterHandler::parse_input(const std::string& filename, const std::string&, bool skip_undefined)
{
  std::ifstream in(filename);
  if (!in)
    throw InputError("cannot open parameter file '" + filename + "'");
  const std::vector<std::string> saved = path_;
  struct Restore // leave the handler where it was, also when a line is rejected
  {
    std::vector<std::string>& path;
    const std::vector<std::string>& saved;
    ~Restore() { path = saved; }
  } restore{path_, saved};
  int skipping = 0; // depth inside undeclared subsections (skip_undefined)
  int lines = 0;
  for (const LogicalLine& line : read_logical_lines(in, lines))
  {
    const std::string& l = line.text;
    const std::string where = "Line <" + std::to_string(line.line) + "> of file <" + filename + ">: ";
    std::istringstream ws(l);
    std::string word;
    ws >> word;
    if (word == "subsection")
    {
      const std::string name = normalise(l.substr(10));
      if (skipping > 0 || !current().subsections.count(name))
      {
        if (!skip_undefined)
          throw InputError(where + "There is no subsection <" + name + "> in the current subsection.");
        ++skipping;
        continue;
      }
      path_.push_back(name);
    }
    else if (word == "end")
    {
      if (skipping > 0)
        --skipping;
      else if (path_.size() > saved.size())
        path_.pop_back();
      else
        throw InputError(where + "There is no subsection to leave here.");
    }
    else if (word == "set")
    {
      const auto eq = l.find('=');
      if (skipping > 0 && eq != std::string::npos)
        continue;
      set_from_file(l, where, skip_undefined);
    }
    else if (word == "include" || word == "INCLUDE")
    {
      if (skipping == 0)
        include(l, filename, where, skip_undefined);
    }
    else
      throw InputError(where + "Invalid line (expected subsection, set, end or include): " + l);
  }
  if (path_.size() != saved.size() || skipping != 0)
    throw InputError("file <" + filename + ">: a subsection is not closed with 'end'");
}

void ParameterHandler::set(const std::string& name, const std::string& value)
{
  auto& entries = current().entries;
  const auto it = entries.find(normalise(name));
  if (it == entries.end())
    throw InputError("no such key");
  if (!it->second.pattern->match(value))
    throw InputError("The string <" + value + "> does not match the given pattern <" +
                     it->second.pattern->description() + ">.");
  it->second.value = trim(value);
}

const ParameterHandler::Entry& ParameterHandler::entry(const std::string& name) const
{
  const auto& entries = current().entries;
  const auto it = entries.find(normalise(name));
  if (it == entries.end())
    throw std::logic_error("prm: undeclared key '" + name + "'");
  return it->second;
}

std::string ParameterHandler::get(const std::string& name) const { return entry(name).value; }

std::string ParameterHandler::pattern_description(const std::string& name) const
{
  return entry(name).pattern->description();
}

const std::string* ParameterHandler::find(const std::string& path) const
{
  const Entry* e = find_entry(path);
  return e ? &e->value : nullptr;
}

std::vector<std::string> ParameterHandler::selection_options(const std::string& path) const
{
  const Entry* e = find_entry(path);
  return e ? e->pattern->options() : std::vector<std::string>{};
}

const ParameterHandler::Entry* ParameterHandler::find_entry(const std::string& path) const
{
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  for (std::string::size_type slash; (slash = path.find('/', start)) != std::string::npos;
       start = slash + 1)
    parts.push_back(normalise(path.substr(start, slash - start)));
  const std::string key = normalise(path.substr(start));
  const Section* s = &root_;
  for (const auto& p : parts)
  {
    const auto it = s->subsections.find(p);
    if (it == s->subsections.end())
      return nullptr;
    s = &it->second;
  }
  const auto it = s->entries.find(key);
  return it == s->entries.end() ? nullptr : &it->second;
}
double ParameterHandler::get_double(const std::string& name) const
{
  double v = 0;
  parse_double(get(name), v);
  return v;
}
long long ParameterHandler::get_integer(const std::string& name) const { return std::stoll(get(name)); }
bool ParameterHandler::get_bool(const std::string& name) const { return get(name) == "true"; }

void ParameterHandler::clear()
{
  root_ = Section{};
  path_.clear();
}

void ParameterHandler::print(std::ostream& out, const Section& s, int indent) const
{
  const std::string pad(indent, ' ');
  for (const auto& n : s.entry_order)
  {
    const Entry& e = s.entries.at(n);
    out << pad << "# " << e.documentation << "\n" << pad << "# " << e.pattern->description() << "\n"
        << pad << "set " << n << " = " << e.value << "\n\n";
  }
  for (const auto& n : s.section_order)
  {
    out << pad << "subsection " << n << "\n";
    print(out, s.subsections.at(n), indent + 2);
    out << pad << "end\n\n";
  }
}

void ParameterHandler::print_parameters(std::ostream& out, OutputStyle) const { print(out, root_, 0); }
} // namespace tuberflow::prm
