#include "util/json.h"

#include "util/text.h"

#include <cstdio>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace tuberflow::util
{
namespace
{
std::string quote(const std::string& s)
{
  std::string q = "\"";
  for (char c : s)
  {
    switch (c)
    {
    case '"':
      q += "\\\"";
      break;
    case '\\':
      q += "\\\\";
      break;
    case '\n':
      q += "\\n";
      break;
    case '\t':
      q += "\\t";
      break;
    case '\r':
      q += "\\r";
      break;
    default:
      if (static_cast<unsigned char>(c) < 0x20)
      {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
        q += buf;
      }
      else
        q += c;
    }
  }
  return q + "\"";
}

std::string scalar_text(const Json& j)
{
  switch (j.type())
  {
  case Json::value_t::boolean:
    return j.get<bool>() ? "true" : "false";
  case Json::value_t::number_integer:
    return std::to_string(j.get<std::int64_t>());
  case Json::value_t::number_unsigned:
    return std::to_string(j.get<std::uint64_t>());
  case Json::value_t::number_float:
  {
    const double v = j.get<double>();
    return std::isfinite(v) ? shortest(v) : "null";
  }
  case Json::value_t::string:
    return quote(j.get_ref<const std::string&>());
  default:
    return "null";
  }
}
} // namespace

std::string json_text(const Json& j, int indent)
{
  if (!j.is_structured())
    return scalar_text(j);
  const bool object = j.is_object();
  if (j.empty())
    return object ? "{}" : "[]";
  bool flat = !object;
  for (const auto& v : j)
    flat = flat && !v.is_structured();
  std::string s(object ? "{" : "[");
  if (flat)
  {
    bool first = true;
    for (const auto& v : j)
      s += (first ? "" : ", ") + scalar_text(v), first = false;
    return s + "]";
  }
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  s += "\n";
  std::size_t i = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++i)
  {
    s += pad;
    if (object)
      s += quote(it.key()) + ": ";
    s += json_text(it.value(), indent + 2);
    s += i + 1 < j.size() ? ",\n" : "\n";
  }
  return s + std::string(static_cast<std::size_t>(indent), ' ') + (object ? "}" : "]");
}

void write_json(const std::string& path, const Json& j)
{
  const std::string part = path + ".part";
  {
    std::ofstream out(part);
    out << json_text(j) << "\n";
    out.close(); // what the stream still buffers is written here (a full disk fails here)
    if (!out)
      throw std::runtime_error("cannot write " + part + ": " + std::strerror(errno));
  }
  if (std::rename(part.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + part + " to " + path);
}
} // namespace tuberflow::util
