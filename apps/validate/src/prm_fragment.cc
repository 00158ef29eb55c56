#include "validate/prm_fragment.h"
#include "util/prm_reader.h"
#include "util/text.h"

#include "util/input_error.h"
#include "validate/measurement_csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace tuberflow::validate
{
namespace
{
using util::trim;

std::vector<std::string> split_path(const std::string& key)
{
  std::vector<std::string> parts;
  std::string part;
  std::istringstream s(key);
  while (std::getline(s, part, '/'))
    parts.push_back(trim(part));
  if (!key.empty() && key.back() == '/')
    parts.emplace_back();
  for (const auto& p : parts)
    if (p.empty())
      throw InputError("key path '" + key + "' has an empty component (expected Section/Sub/key)");
  if (parts.empty())
    throw InputError("empty key path");
  const std::string& k = parts.back();
  if (k.find_first_of("=#") != std::string::npos)
    throw InputError("key '" + k + "' of '" + key + "' contains '=' or '#'");
  return parts;
}

struct Node
{
  std::vector<std::pair<std::string, std::string>> entries;
  std::vector<std::pair<std::string, Node>> children;
  Node& child(const std::string& name)
  {
    for (auto& [n, c] : children)
      if (n == name)
        return c;
    children.emplace_back(name, Node());
    return children.back().second;
  }
};

void print(std::ostringstream& out, const Node& node, int depth)
{
  const std::string pad(2 * static_cast<std::size_t>(depth), ' ');
  for (const auto& [k, v] : node.entries)
    out << pad << "set " << k << " = " << v << "\n";
  for (const auto& [name, c] : node.children)
  {
    out << pad << "subsection " << name << "\n";
    print(out, c, depth + 1);
    out << pad << "end\n";
  }
}
} // namespace

std::string prm_fragment(const Overrides& overrides, const std::vector<std::string>& comments,
                         const SelectionOptions& selections)
{
  Node root;
  for (const auto& kv : overrides)
  {
    const std::string value = override_text(kv, selections);
    const auto parts = split_path(kv.first);
    Node* n = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i)
      n = &n->child(parts[i]);
    bool replaced = false;
    for (auto& e : n->entries)
      if (e.first == parts.back())
        e.second = value, replaced = true;
    if (!replaced)
      n->entries.emplace_back(parts.back(), value);
  }
  std::ostringstream out;
  for (const auto& c : comments)
    out << "# " << c << "\n";
  print(out, root, 0);
  return out.str();
}

void write_prm_fragment(const std::string& path, const Overrides& overrides,
                        const std::vector<std::string>& comments)
{
  const std::string text = prm_fragment(overrides, comments);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!(out << text) || !out.flush())
      throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

std::map<std::string, std::string> read_prm_values(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw InputError(path + ": cannot open the parameter file (missing or unreadable)");
  std::map<std::string, std::string> values;
  std::vector<std::string> sections;
  int lines = 0;
  for (const prm::LogicalLine& line : prm::read_logical_lines(in, lines))
  {
    const std::string& l = line.text;
    const std::string where = path + ":" + std::to_string(line.line) + ": ";
    if (l.rfind("subsection ", 0) == 0)
      sections.push_back(trim(l.substr(11)));
    else if (l == "end")
    {
      if (sections.empty())
        throw InputError(where + "'end' without a matching 'subsection'");
      sections.pop_back();
    }
    else if (l.rfind("set ", 0) == 0)
    {
      const auto eq = l.find('=');
      if (eq == std::string::npos)
        throw InputError(where + "'set' line without '=': " + l);
      std::string key;
      for (const auto& s : sections)
        key += s + "/";
      key += trim(l.substr(4, eq - 4));
      values[key] = trim(l.substr(eq + 1));
    }
    else
      throw InputError(where + "expected 'subsection NAME', 'set KEY = VALUE' or 'end', got: " + l);
  }
  if (!sections.empty())
    throw InputError(path + ":" + std::to_string(lines) + ": subsection '" + sections.back() +
                     "' is not closed by 'end'");
  return values;
}

std::pair<std::string, std::string> split_override(const std::string& text)
{
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("override '" + text + "': expected Section/key=value");
  const std::string key = trim(text.substr(0, eq)), value = trim(text.substr(eq + 1));
  split_path(key);
  return {key, value};
}

Override parse_override(const std::string& text)
{
  const auto [key, value] = split_override(text);
  double v = 0;
  if (!util::parse_finite(value, v))
    throw InputError("override '" + text + "': '" + value + "' is not a finite number");
  return {key, v};
}
} // namespace tuberflow::validate
