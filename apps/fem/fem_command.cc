// `tuberflow fem CASE.prm [--output DIR]`: runs a static or dynamic FEM case of a deformable
// machine part and writes DIR/summary.json (plus the VTU series if Output/Write VTU is set).
#include "fem/fem_case.h"
#include "fem/input_error.h"

#include <deal.II/base/mpi.h>

#include <mpi.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace tuberflow::apps
{
namespace
{
struct FemArguments
{
  std::string case_file;
  std::string output_directory = "fem_output";
};

FemArguments parse_arguments(const std::vector<std::string>& args)
{
  FemArguments a;
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    if (args[k] == "--output")
    {
      if (k + 1 >= args.size())
        throw fem::InputError("fem: --output needs a directory: usage tuberflow fem CASE.prm "
                              "[--output DIR]");
      a.output_directory = args[++k];
    }
    else if (!args[k].empty() && args[k][0] == '-')
      throw fem::InputError("fem: unknown option '" + args[k] +
                            "': usage tuberflow fem CASE.prm [--output DIR]");
    else if (a.case_file.empty())
      a.case_file = args[k];
    else
      throw fem::InputError("fem: unexpected argument '" + args[k] +
                            "': usage tuberflow fem CASE.prm [--output DIR]");
  }
  if (a.case_file.empty())
    throw fem::InputError("fem: missing CASE.prm: usage tuberflow fem CASE.prm [--output DIR]");
  return a;
}

std::string json_string(const std::string& s)
{
  std::string out = "\"";
  for (const char c : s)
  {
    if (c == '"' || c == '\\')
      out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string summary_json(const fem::CaseSummary& s, const std::string& case_file)
{
  std::ostringstream j;
  j << std::setprecision(std::numeric_limits<double>::max_digits10);
  j << "{\n"
    << "  \"case\": " << json_string(case_file) << ",\n"
    << "  \"ranks\": " << s.n_ranks << ",\n"
    << "  \"cells\": " << s.n_cells << ",\n"
    << "  \"dofs\": " << s.n_dofs << ",\n"
    << "  \"scheme\": " << json_string(s.scheme) << ",\n"
    << "  \"material_model\": " << json_string(s.material_model) << ",\n"
    << "  \"steps\": " << s.n_steps << ",\n"
    << "  \"monitor_displacement_m\": [" << s.monitor_displacement[0] << ", "
    << s.monitor_displacement[1] << ", " << s.monitor_displacement[2] << "],\n"
    << "  \"monitor_max_abs_m\": " << s.monitor_max_abs << ",\n"
    << "  \"first_frequency_hz\": ";
  if (s.first_frequency > 0.0)
    j << s.first_frequency;
  else
    j << "null";
  j << ",\n"
    << "  \"solver_iterations_total\": " << s.iterations_total << ",\n"
    << "  \"solver_iterations_max\": " << s.iterations_max << ",\n"
    << "  \"solver_iterations_per_step\": " << s.iterations_per_step << ",\n"
    << "  \"newton_iterations_total\": " << s.newton_iterations_total << ",\n"
    << "  \"newton_iterations_max\": " << s.newton_iterations_max << ",\n"
    << "  \"time_per_step_s\": " << s.time_per_step << ",\n"
    << "  \"wall_time_s\": " << s.wall_time << ",\n"
    << "  \"energy_initial_J\": " << s.energy_initial << ",\n"
    << "  \"energy_final_J\": " << s.energy_final << ",\n"
    << "  \"output_files\": [";
  for (std::size_t k = 0; k < s.output_files.size(); ++k)
    j << (k ? ", " : "") << json_string(s.output_files[k]);
  j << "]\n}\n";
  return j.str();
}

/// Writes `text` to `path` via a temporary file and a rename (no half-written summary).
void write_atomically(const std::string& path, const std::string& text)
{
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out)
      throw std::runtime_error("fem: cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("fem: cannot rename " + tmp + " to " + path);
}
} // namespace

int fem_command(const std::vector<std::string>& args, MPI_Comm comm)
{
  const FemArguments a = parse_arguments(args);
  // All input is checked (and InputError thrown) before anything is written.
  const fem::CaseParameters parameters = fem::CaseParameters::read(a.case_file);
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  if (root)
    std::filesystem::create_directories(a.output_directory);
  MPI_Barrier(comm);
  const fem::CaseSummary summary = fem::run_case(parameters, comm, a.output_directory);
  if (root)
    write_atomically(a.output_directory + "/summary.json", summary_json(summary, a.case_file));
  return 0;
}
} // namespace tuberflow::apps
