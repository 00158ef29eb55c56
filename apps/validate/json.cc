#include "json.h"

#include "measurement_csv.h"

#include <cmath>
#include <cstdio>

namespace tuberflow::validate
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
        std::snprintf(buf, sizeof buf, "\\u%04x",
                      static_cast<unsigned>(static_cast<unsigned char>(c)));
        q += buf;
      }
      else
        q += c;
    }
  }
  return q + "\"";
}
} // namespace

std::string Json::dump(int indent) const
{
  switch (type_)
  {
  case Type::null:
    return "null";
  case Type::boolean:
    return bool_ ? "true" : "false";
  case Type::number:
    return std::isfinite(number_) ? format_number(number_) : "null";
  case Type::string:
    return quote(string_);
  case Type::array:
  case Type::object:
    break;
  }
  const bool is_object = type_ == Type::object;
  if (items_.empty())
    return is_object ? "{}" : "[]";
  bool flat = !is_object;
  for (const auto& [k, v] : items_)
    flat = flat && (v.type_ == Type::number || v.type_ == Type::null || v.type_ == Type::boolean ||
                    v.type_ == Type::string);
  std::string s(is_object ? "{" : "[");
  if (flat)
  {
    for (std::size_t i = 0; i < items_.size(); ++i)
      s += (i ? ", " : "") + items_[i].second.dump();
    return s + "]";
  }
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  s += "\n";
  for (std::size_t i = 0; i < items_.size(); ++i)
  {
    s += pad;
    if (is_object)
      s += quote(items_[i].first) + ": ";
    s += items_[i].second.dump(indent + 2);
    s += i + 1 < items_.size() ? ",\n" : "\n";
  }
  return s + std::string(static_cast<std::size_t>(indent), ' ') + (is_object ? "}" : "]");
}
} // namespace tuberflow::validate
