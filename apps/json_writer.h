#pragma once
// A tiny JSON object writer for summary files (flat keys, numbers, strings, arrays of numbers,
// nested objects). Keeps the output stable and readable without a dependency.
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace tuberflow::apps
{
class JsonObject
{
public:
  JsonObject& add(const std::string& key, double v)
  {
    std::ostringstream o;
    if (std::isfinite(v))
      o << std::setprecision(17) << v;
    else
      o << "null";
    return raw(key, o.str());
  }
  JsonObject& add(const std::string& key, long long v) { return raw(key, std::to_string(v)); }
  JsonObject& add(const std::string& key, int v) { return raw(key, std::to_string(v)); }
  JsonObject& add(const std::string& key, long v) { return raw(key, std::to_string(v)); }
  JsonObject& add(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
  JsonObject& add(const std::string& key, const std::string& v) { return raw(key, quote(v)); }
  JsonObject& add(const std::string& key, const char* v) { return raw(key, quote(v)); }
  JsonObject& add(const std::string& key, const std::vector<double>& v)
  {
    std::ostringstream o;
    o << std::setprecision(17) << "[";
    for (std::size_t i = 0; i < v.size(); ++i)
      o << (i ? ", " : "") << v[i];
    o << "]";
    return raw(key, o.str());
  }
  JsonObject& add(const std::string& key, const JsonObject& obj)
  {
    items_.emplace_back(key, std::string());
    children_.emplace_back(items_.size() - 1, obj);
    return *this;
  }

  std::string str(int indent = 0) const
  {
    std::string pad(indent + 2, ' ');
    std::string s = "{\n";
    for (std::size_t i = 0; i < items_.size(); ++i)
    {
      std::string value = items_[i].second;
      for (const auto& [index, child] : children_)
        if (index == i)
          value = child.str(indent + 2);
      s += pad + quote(items_[i].first) + ": " + value + (i + 1 < items_.size() ? ",\n" : "\n");
    }
    return s + std::string(indent, ' ') + "}";
  }

private:
  JsonObject& raw(const std::string& k, const std::string& v)
  {
    items_.emplace_back(k, v);
    return *this;
  }
  static std::string quote(const std::string& s)
  {
    std::string q = "\"";
    for (char c : s)
    {
      if (c == '"' || c == '\\')
        q += '\\';
      if (c == '\n')
      {
        q += "\\n";
        continue;
      }
      q += c;
    }
    return q + "\"";
  }
  std::vector<std::pair<std::string, std::string>> items_;
  std::vector<std::pair<std::size_t, JsonObject>> children_;
};
} // namespace tuberflow::apps
