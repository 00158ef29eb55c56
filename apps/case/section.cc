#include "case/section.h"

#include "fem/input_error.h"

#include <cmath>
#include <functional>
#include <sstream>

namespace tuberflow::apps
{
namespace
{
std::string one_line(std::string s)
{
  std::string out;
  bool space = false;
  for (char c : s)
  {
    if (std::isspace(static_cast<unsigned char>(c)))
      space = true;
    else
    {
      if (space && !out.empty())
        out += ' ';
      out += c;
      space = false;
    }
  }
  return out;
}

std::string format_range(double lo, double hi, bool lo_open, bool hi_open)
{
  auto num = [](double v)
  {
    if (std::isinf(v))
      return std::string(v > 0 ? "inf" : "-inf");
    std::ostringstream o;
    o << v;
    return o.str();
  };
  return (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
}
} // namespace

void declare_vec(prm::ParameterHandler& prm, const std::string& key, const std::string& def,
                 const std::string& doc)
{
  prm.declare_entry(key, def, prm::Patterns::List(prm::Patterns::Double(), 3, 3),
                    doc + " (three comma-separated numbers)");
}

void declare_required_vec(prm::ParameterHandler& prm, const std::string& key,
                          const std::string& doc)
{
  prm.declare_entry(key, "", Required(prm::Patterns::List(prm::Patterns::Double(), 3, 3)),
                    doc + " (three comma-separated numbers; required)");
}

std::string selection(const std::vector<std::string>& names)
{
  std::string s;
  for (const auto& n : names)
    s += (s.empty() ? "" : "|") + n;
  return s.empty() ? std::string("(none defined)") : s;
}

void apply_overrides(prm::ParameterHandler& prm, const std::vector<std::string>& overrides,
                     bool skip_undefined)
{
  for (const auto& o : overrides)
  {
    const auto eq = o.find('=');
    if (eq == std::string::npos)
      throw InputError("--set " + o + ": expected section/key=value");
    const std::string path = o.substr(0, eq), value = o.substr(eq + 1);
    std::vector<std::string> parts;
    std::stringstream ss(path);
    for (std::string p; std::getline(ss, p, '/');)
      parts.push_back(p);
    if (parts.empty())
      throw InputError("--set " + o + ": empty key");
    try
    {
      for (std::size_t k = 0; k + 1 < parts.size(); ++k)
        prm.enter_subsection(parts[k]);
    }
    catch (const std::exception&)
    {
      if (skip_undefined)
        continue;
      throw InputError("--set " + o + ": no such subsection");
    }
    try
    {
      prm.set(parts.back(), value);
    }
    catch (const InputError& e)
    {
      for (std::size_t k = 0; k + 1 < parts.size(); ++k)
        prm.leave_subsection();
      if (skip_undefined)
        continue;
      throw InputError("--set " + o + ": " + e.what());
    }
    for (std::size_t k = 0; k + 1 < parts.size(); ++k)
      prm.leave_subsection();
  }
}

std::string Section::path(const std::string& key) const
{
  std::string p;
  for (const auto& s : path_)
    p += s + "/";
  return p + key;
}

void Section::require(const std::string& key, const std::string& allowed)
{
  if (one_line(prm_.get(key)).empty())
    throw InputError(path(key) + " is not set; it is required, " + allowed);
}

double Section::real(const std::string& key)
{
  require(key, prm_.pattern_description(key));
  return prm_.get_double(key);
}

long long Section::integer(const std::string& key)
{
  require(key, prm_.pattern_description(key));
  return prm_.get_integer(key);
}

bool Section::boolean(const std::string& key)
{
  require(key, prm_.pattern_description(key));
  return prm_.get_bool(key);
}

dem::Vec3 Section::vec(const std::string& key)
{
  require(key, prm_.pattern_description(key));
  const auto v = prm::split_string_list(prm_.get(key));
  return {std::stod(v.at(0)), std::stod(v.at(1)), std::stod(v.at(2))};
}

dem::Vec3 Section::unit_vec(const std::string& key)
{
  const dem::Vec3 v = vec(key);
  const double n = dem::norm(v);
  if (!(n > 0))
    throw InputError(path(key) + " = " + prm_.get(key) + " must be a non-zero vector");
  return (1.0 / n) * v;
}

double Section::check(const std::string& key, const std::string& text, double v, double lo,
                      double hi, bool lo_open, bool hi_open)
{
  const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok || std::isnan(v))
    throw InputError(path(key) + " = " + text + " is outside the allowed range " +
                     format_range(lo, hi, lo_open, hi_open));
  return v;
}

double Section::in_range(const std::string& key, double lo, double hi, bool lo_open, bool hi_open)
{
  require(key, "range " + format_range(lo, hi, lo_open, hi_open));
  return check(key, prm_.get(key), prm_.get_double(key), lo, hi, lo_open, hi_open);
}

bool Required::match(const std::string& v) const
{
  return one_line(v).empty() || inner_->match(v);
}

std::string Section::required_text(const std::string& key, const std::string& allowed)
{
  require(key, "one of " + allowed);
  return one_line(prm_.get(key));
}

double Section::required_in_range(const std::string& key, double lo, double hi, bool lo_open,
                                  bool hi_open)
{
  // The parse of a number without a default is the FEM's (one wording for both parts).
  const std::string t = one_line(prm_.get(key));
  const double v =
      fem::required_number(t, path(key), "range " + format_range(lo, hi, lo_open, hi_open));
  return check(key, t, v, lo, hi, lo_open, hi_open);
}
} // namespace tuberflow::apps
