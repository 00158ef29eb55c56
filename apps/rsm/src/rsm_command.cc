#include "rsm/rsm_command.h"

#include "fem/input_error.h"
#include "util/command.h"
#include "rsm/rsm_analysis.h"
#include "rsm/rsm_report.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#ifndef TUBERFLOW_RSM_PLOT_SCRIPT
#define TUBERFLOW_RSM_PLOT_SCRIPT "rsm_plots.py"
#endif

namespace tuberflow::apps
{
namespace
{
namespace fs = std::filesystem;
using namespace rsm;

const char* usage =
    "usage: tuberflow rsm --data FILE.csv --output DIR [options]\n"
    "Fits the full quadratic response surface (coded units) to every response of a designed "
    "study,\n"
    "prints its ANOVA and finds the factor settings that maximise the Derringer-Suich "
    "desirability\n"
    "of all responses. Writes DIR/rsm.json, DIR/rsm.txt and (with matplotlib) DIR/plots/*.png.\n"
    "The CSV has one header line of column names and one line per run ('#' lines are comments);\n"
    "coded units come from the min/max of each factor in the data.\n"
    "options:\n"
    "  --factors A,B,...       factor columns (default "
    "tilt_angle_deg,blade_speed_m_s,chain_speed_m_s)\n"
    "  --responses X,Y,...     response columns (default "
    "debris_removal_rate,bond_breakage_potato_soil,\n"
    "                          bond_breakage_soil_soil; with --factors given: all other columns)\n"
    "  --importance X=r,...    importance r > 0 of a response in D (default: 5 for the first\n"
    "                          response, 3 for the others)\n"
    "  --shape X=s,...         desirability exponent s > 0 (default 1, a linear ramp)\n"
    "  --limits X=L:U,...      desirability 0 at or below L, 1 at or above U (default: the "
    "observed\n"
    "                          min and max of the response)\n"
    "  --grid N                grid points per factor for the global search (odd >= 3; default "
    "auto)\n"
    "  --starts N              Nelder-Mead starts from the best grid points (default 10)\n"
    "  --python PATH           python with matplotlib for the plots (default /usr/bin/python3)\n"
    "  --no-plots              skip the plots\n"
    "Exit codes: 0 success, 1 failure (plot script failed), 2 bad input (message names file and "
    "line).\n";

std::vector<std::string> split_list(const std::string& s)
{
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
  {
    const auto b = item.find_first_not_of(' '), e = item.find_last_not_of(' ');
    if (b != std::string::npos)
      out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

double parse_number(const std::string& option, const std::string& text)
{
  double v = 0;
  if (!fem::parse_double(text, v))
    throw InputError(option + ": '" + text + "' is not a number");
  return v;
}

int parse_int(const std::string& option, const std::string& text)
{
  const double v = parse_number(option, text);
  if (v != static_cast<int>(v))
    throw InputError(option + ": '" + text + "' is not an integer");
  return static_cast<int>(v);
}

/// "name=value,name=value" -> map
std::map<std::string, double> parse_assignments(const std::string& option, const std::string& text)
{
  std::map<std::string, double> m;
  for (const auto& item : split_list(text))
  {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(option + ": '" + item + "' is not of the form response=value");
    m[item.substr(0, eq)] = parse_number(option + " " + item.substr(0, eq), item.substr(eq + 1));
  }
  return m;
}

/// "name=L:U,name=L:U" -> map
std::map<std::string, std::pair<double, double>> parse_limits(const std::string& option,
                                                              const std::string& text)
{
  std::map<std::string, std::pair<double, double>> m;
  for (const auto& item : split_list(text))
  {
    const auto eq = item.find('='), colon = item.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || eq == 0 || colon == std::string::npos)
      throw InputError(option + ": '" + item + "' is not of the form response=lower:upper");
    const std::string name = item.substr(0, eq);
    m[name] = {parse_number(option + " " + name, item.substr(eq + 1, colon - eq - 1)),
               parse_number(option + " " + name, item.substr(colon + 1))};
  }
  return m;
}

struct CommandOptions
{
  std::string data, output, python = "/usr/bin/python3";
  bool plots = true;
  RsmOptions rsm;
};

CommandOptions parse(const Args& args)
{
  CommandOptions o;
  bool factors_given = false, responses_given = false;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string&
    {
      if (i + 1 >= args.size())
        throw InputError("rsm: " + a + " needs a value\n" + usage);
      return args[++i];
    };
    if (a == "--help" || a == "-h")
      throw HelpRequested(usage);
    else if (a == "--data")
      o.data = value();
    else if (a == "--output" || a == "-o")
      o.output = value();
    else if (a == "--factors")
      o.rsm.factors = split_list(value()), factors_given = true;
    else if (a == "--responses")
      o.rsm.responses = split_list(value()), responses_given = true;
    else if (a == "--importance")
      o.rsm.importance = parse_assignments(a, value());
    else if (a == "--shape")
      o.rsm.shape = parse_assignments(a, value());
    else if (a == "--limits")
      o.rsm.limits = parse_limits(a, value());
    else if (a == "--grid")
      o.rsm.optimiser.grid_points_per_factor = parse_int(a, value());
    else if (a == "--starts")
      o.rsm.optimiser.starts = parse_int(a, value());
    else if (a == "--python")
      o.python = value();
    else if (a == "--no-plots")
      o.plots = false;
    else
      throw InputError("rsm: unknown argument '" + a + "'\n" + usage);
  }
  if (o.data.empty())
    throw InputError(std::string("rsm: --data FILE.csv is required\n") + usage);
  if (o.output.empty())
    throw InputError(std::string("rsm: --output DIR is required\n") + usage);
  if (factors_given && !responses_given)
    o.rsm.responses.clear(); // every other column
  const int g = o.rsm.optimiser.grid_points_per_factor;
  if (g != 0 && (g < 3 || g % 2 == 0))
    throw InputError("--grid " + std::to_string(g) +
                     " is not allowed: an odd number >= 3 is needed");
  if (o.rsm.optimiser.starts < 1)
    throw InputError("--starts " + std::to_string(o.rsm.optimiser.starts) +
                     " is outside the allowed range [1, inf)");
  return o;
}

/// Writes `text` to `path` via a temporary file and a rename (no half-written file).
void write_atomically(const fs::path& path, const std::string& text)
{
  const fs::path tmp = path.string() + ".part";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush())
      throw std::runtime_error("rsm: cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::string shell_quote(const std::string& s)
{
  std::string q = "'";
  for (char c : s)
    q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs rsm_plots.py. Returns 0 when the plots were written or skipped (no python, no matplotlib),
/// 1 when the script failed.
int make_plots(const std::string& python, const fs::path& json, const fs::path& dir)
{
  const std::string script = TUBERFLOW_RSM_PLOT_SCRIPT;
  if (access(python.c_str(), X_OK) != 0)
  {
    std::cout << "plots skipped: " << python << " not found (plots need python3 with matplotlib, "
              << "e.g. Debian's python3-matplotlib); rsm.json and rsm.txt are complete\n";
    return 0;
  }
  if (std::system((shell_quote(python) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) != 0)
  {
    std::cout << "plots skipped: " << python << " has no matplotlib (Debian: apt install "
              << "python3-matplotlib); rsm.json and rsm.txt are complete\n";
    return 0;
  }
  if (!fs::exists(script))
  {
    std::cout << "plots skipped: the plot script " << script << " is missing\n";
    return 0;
  }
  const std::string cmd = shell_quote(python) + " " + shell_quote(script) + " " +
                          shell_quote(json.string()) + " " + shell_quote(dir.string());
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
  {
    std::cerr << "rsm: the plot script failed (" << cmd << ", status " << rc
              << "); rsm.json and rsm.txt are complete\n";
    return 1;
  }
  return 0;
}
} // namespace

int rsm_command(const Args& args, MPI_Comm comm)
{
  const CommandOptions o = parse(args);
  // Everything that can fail on bad input happens before any output exists.
  const CsvTable table = read_csv_table(o.data);
  const RsmAnalysis analysis = analyse(table, o.rsm);

  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  int code = 0;
  if (rank == 0)
  {
    const fs::path dir(o.output);
    fs::create_directories(dir);
    const std::string text = rsm_text(analysis);
    write_atomically(dir / "rsm.json", rsm_json(analysis));
    write_atomically(dir / "rsm.txt", text);
    std::cout << text << "\nwritten: " << (dir / "rsm.json").string() << ", "
              << (dir / "rsm.txt").string() << std::endl; // before the plot script's output
    if (o.plots)
      code = make_plots(o.python, dir / "rsm.json", dir / "plots");
    else
      std::cout << "plots skipped (--no-plots)\n";
    std::cout.flush();
  }
  MPI_Bcast(&code, 1, MPI_INT, 0, comm);
  return code;
}
} // namespace tuberflow::apps
