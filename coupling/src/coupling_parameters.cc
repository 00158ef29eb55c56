#include "coupling/coupling_parameters.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tuberflow::coupling
{
namespace
{
std::string key_name(const std::string& key)
{
  return coupling_section + "/" + key;
}

[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why)
{
  throw std::invalid_argument(key_name(key) + " = " + value + " " + why);
}

std::string num(double v)
{
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string trim(const std::string& s)
{
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos)
    return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// `text` as a whole integer; errors are headed by `name` (the key's full path).
long long parse_integer_named(const std::string& name, const std::string& text)
{
  const std::string t = trim(text);
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || *end != '\0' || errno == ERANGE)
    throw std::invalid_argument(name + " = '" + t + "' is not an integer");
  return v;
}

long long parse_integer(const std::string& key, const std::string& text)
{
  return parse_integer_named(key_name(key), text);
}

double parse_double(const std::string& key, const std::string& text)
{
  const std::string t = trim(text);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    fail(key, "'" + t + "'", "is not a finite number");
  return v;
}
} // namespace

std::string to_string(Scheme s)
{
  return s == Scheme::iterated ? "iterated" : "explicit";
}
std::string to_string(Predictor p)
{
  return p == Predictor::linear ? "linear" : "constant";
}

void validate(const CouplingParameters& p)
{
  if (p.mesh_wall.empty())
    fail("mesh wall", "''", "must name the DEM mesh wall the FEM surface drives");
  if (p.part_file.empty())
    fail("part file", "''", "must name the FEM part file (inputs/fem/*.prm)");
  if (!std::ifstream(p.part_file))
    fail("part file", "'" + p.part_file + "'", ": file not found");
  if (p.boundary_ids.empty())
    fail("boundary ids", "''", "must list at least one FEM boundary id (integers >= 0)");
  for (int id : p.boundary_ids)
    if (id < 0)
      fail("boundary ids", std::to_string(id), "is outside the allowed range [0, inf)");
  if (const auto& E = p.part_youngs_modulus;
      E && !(*E > 0 && *E <= CouplingParameters::max_part_youngs_modulus))
    fail("part Young's modulus", num(*E),
         "is outside the allowed range (0, 1e12] Pa (leave it empty for the part file's)");
  if (p.ratio < 1 || p.ratio > CouplingParameters::max_ratio)
    fail("ratio", std::to_string(p.ratio),
         "is outside the allowed range [1, " + std::to_string(CouplingParameters::max_ratio) +
             "] (n = dt_FEM / dt_DEM, a positive integer)");
  if (!(p.aitken_initial_factor > 0 && p.aitken_initial_factor <= 1))
    fail("Aitken initial factor", num(p.aitken_initial_factor),
         "is outside the allowed range (0, 1]");
  if (!(p.relative_tolerance > 0 && p.relative_tolerance < 1))
    fail("relative tolerance", num(p.relative_tolerance), "is outside the allowed range (0, 1)");
  if (!(p.absolute_tolerance >= 0) || !std::isfinite(p.absolute_tolerance))
    fail("absolute tolerance", num(p.absolute_tolerance),
         "is outside the allowed range [0, inf) N");
  if (p.max_iterations < 1 || p.max_iterations > CouplingParameters::max_max_iterations)
    fail("max iterations", std::to_string(p.max_iterations),
         "is outside the allowed range [1, " +
             std::to_string(CouplingParameters::max_max_iterations) + "]");
  if (!(p.output_interval >= 0) || !std::isfinite(p.output_interval))
    fail("output interval", num(p.output_interval), "is outside the allowed range [0, inf) s");
}

void validate_against_walls(const CouplingParameters& p, const std::vector<dem::Wall>& walls)
{
  std::string names;
  for (const auto& w : walls)
  {
    if (w.name() == p.mesh_wall)
    {
      if (!w.is_mesh())
        fail("mesh wall", "'" + p.mesh_wall + "'",
             "is not a mesh wall (the coupled wall must have type = mesh)");
      return;
    }
    names += (names.empty() ? "" : ", ") + w.name();
  }
  fail("mesh wall", "'" + p.mesh_wall + "'", "names no wall of the case (walls: " + names + ")");
}

std::size_t coupled_wall_index(const CouplingParameters& p, const std::vector<dem::Wall>& walls)
{
  validate_against_walls(p, walls);
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (walls[k].name() == p.mesh_wall)
      return k;
  return walls.size(); // not reached
}

std::set<int> parse_boundary_ids(const std::string& text, const std::string& name)
{
  std::set<int> ids;
  std::istringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
  {
    const long long id = parse_integer_named(name, item);
    if (id < 0 || id > max_boundary_id) // deal.II's types::boundary_id is 8 bits in the FEM part
      throw std::invalid_argument(name + " = " + std::to_string(id) +
                                  " is outside the allowed range [0, " +
                                  std::to_string(max_boundary_id) + "]");
    ids.insert(static_cast<int>(id));
  }
  return ids;
}

CouplingParameters from_entries(const std::map<std::string, std::string>& e,
                                const std::string& base)
{
  static const std::set<std::string> known = {"mesh wall",
                                              "part file",
                                              "part Young's modulus",
                                              "boundary ids",
                                              "ratio",
                                              "scheme",
                                              "load predictor",
                                              "Aitken initial factor",
                                              "relative tolerance",
                                              "absolute tolerance",
                                              "max iterations",
                                              "output interval",
                                              "overlap at start"};
  for (const auto& [k, v] : e)
    if (!known.count(k))
      throw std::invalid_argument(key_name(k) + ": no such key in section " + coupling_section);
  for (const char* required : {"mesh wall", "part file", "boundary ids", "ratio"})
    if (!e.count(required))
      throw std::invalid_argument(key_name(required) + " is required (no default)");
  CouplingParameters p;
  p.mesh_wall = trim(e.at("mesh wall"));
  p.part_file = trim(e.at("part file"));
  if (!p.part_file.empty() && p.part_file[0] != '/' && !base.empty())
    p.part_file = base + "/" + p.part_file;
  p.boundary_ids = parse_boundary_ids(e.at("boundary ids"), key_name("boundary ids"));
  if (auto it = e.find("part Young's modulus"); it != e.end())
    p.part_youngs_modulus = parse_double("part Young's modulus", it->second);
  p.ratio = parse_integer("ratio", e.at("ratio"));
  if (auto it = e.find("scheme"); it != e.end())
  {
    const std::string s = trim(it->second);
    if (s == "explicit")
      p.scheme = Scheme::explicit_staggered;
    else if (s == "iterated")
      p.scheme = Scheme::iterated;
    else
      fail("scheme", "'" + s + "'", "is not one of the allowed values explicit|iterated");
  }
  if (auto it = e.find("load predictor"); it != e.end())
  {
    const std::string s = trim(it->second);
    if (s == "constant")
      p.predictor = Predictor::constant;
    else if (s == "linear")
      p.predictor = Predictor::linear;
    else
      fail("load predictor", "'" + s + "'", "is not one of the allowed values constant|linear");
  }
  if (auto it = e.find("Aitken initial factor"); it != e.end())
    p.aitken_initial_factor = parse_double(it->first, it->second);
  if (auto it = e.find("relative tolerance"); it != e.end())
    p.relative_tolerance = parse_double(it->first, it->second);
  if (auto it = e.find("absolute tolerance"); it != e.end())
    p.absolute_tolerance = parse_double(it->first, it->second);
  if (auto it = e.find("max iterations"); it != e.end())
  {
    const long long m = parse_integer(it->first, it->second);
    if (m < 1 || m > CouplingParameters::max_max_iterations)
      fail(it->first, std::to_string(m),
           "is outside the allowed range [1, " +
               std::to_string(CouplingParameters::max_max_iterations) + "]");
    p.max_iterations = static_cast<int>(m);
  }
  if (auto it = e.find("output interval"); it != e.end())
    p.output_interval = parse_double(it->first, it->second);
  if (auto it = e.find("overlap at start"); it != e.end())
  {
    const std::string s = trim(it->second);
    if (s != "error" && s != "allow")
      fail("overlap at start", "'" + s + "'", "is not one of the allowed values error|allow");
    p.allow_start_overlap = s == "allow";
  }
  validate(p);
  return p;
}
} // namespace tuberflow::coupling
