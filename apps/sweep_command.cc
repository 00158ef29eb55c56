// `tuberflow sweep FILE.prm... --output DIR [--set section/key=value ...] [--groups N]`
// Runs a list of Paper 1 rig settings, spread over MPI sub-communicators (N groups of ranks, each
// running its share of the files one after another), and writes DIR/<case>/ for every file plus
// one table DIR/sweep.csv with a row per file, in the order given.
#include "case_setup.h"
#include "cli.h"
#include "commands.h"
#include "run_case.h"

#include "dem/output.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

namespace tuberflow::apps
{
namespace
{
const char* sweep_usage =
    "usage: tuberflow sweep FILE.prm... --output DIR [--set section/key=value ...] [--groups N]\n"
    "Runs every case (each must enable the Paper 1 rig) and writes DIR/<case>/summary.json etc.\n"
    "and DIR/sweep.csv: one row per case with the setting, T_rel and the angular velocity after\n"
    "impact. The ranks are split into N groups (default: as many as possible, at most one per\n"
    "case) that run their share of the cases at the same time.\n";

const char* csv_header =
    "case,belt_speed_m_per_min,head_angle_deg,base_height_mm,potato_set,tuber_count,"
    "mean_tuber_mass_g,relative_throughput,relative_throughput_count,omega_mean,omega_std,"
    "omega_samples,belt_empty,wall_time_s";

std::string csv_row(const RunResult& r)
{
  std::ostringstream o;
  o << std::setprecision(8) << r.case_name << "," << 60.0 * r.rig_spec.belt_speed << ","
    << r.rig_spec.head_angle_deg << "," << 1000.0 * r.rig_spec.base_height << "," << r.rig_spec.potato_set
    << "," << r.rig_spec.tuber_count << "," << 1000.0 * r.rig_spec.tuber.mean_mass << ","
    << r.relative_throughput << "," << r.relative_throughput_count << "," << r.omega_mean << ","
    << r.omega_std << "," << r.omega_samples << "," << (r.belt_empty ? "true" : "false") << ","
    << std::setprecision(4) << r.wall_time;
  return o.str();
}
} // namespace

int sweep_command(const Args& args, MPI_Comm comm)
{
  int rank = 0, n_ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n_ranks);
  std::vector<std::string> files, overrides;
  std::string out_dir;
  long long groups = 0;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size())
        throw InputError(a + " needs a value\n" + sweep_usage);
      return args[++i];
    };
    if (a == "--output" || a == "-o")
      out_dir = value();
    else if (a == "--set")
      overrides.push_back(value());
    else if (a == "--groups")
    {
      const std::string v = value();
      char* end = nullptr;
      groups = std::strtoll(v.c_str(), &end, 10);
      if (*end != '\0' || groups < 1)
        throw InputError("--groups = " + v + " must be a whole number >= 1");
    }
    else if (a == "--help" || a == "-h")
      throw HelpRequested(sweep_usage);
    else if (!a.empty() && a[0] == '-')
      throw InputError("unknown option " + a + "\n" + sweep_usage);
    else
      files.push_back(a);
  }
  if (files.empty())
    throw InputError(std::string("no case files given\n") + sweep_usage);
  if (out_dir.empty())
    throw InputError(std::string("--output DIR is required\n") + sweep_usage);

  // Validate every case before any output exists.
  std::vector<std::string> names;
  for (const auto& f : files)
  {
    const CaseSetup c = read_case(f, overrides);
    if (!c.rig.enabled)
      throw InputError(f + ": sweep runs Paper 1 rig cases; set Paper1 rig/enable = true");
    names.push_back(c.name);
  }
  {
    std::set<std::string> seen;
    for (const auto& n : names)
      if (!seen.insert(n).second)
        throw InputError("two case files have the same name '" + n + "' (their outputs would collide)");
  }
  const int n_files = static_cast<int>(files.size());
  const int n_groups = static_cast<int>(std::min<long long>(groups > 0 ? groups : n_ranks, std::min(n_ranks, n_files)));
  if (groups > n_ranks)
    throw InputError("--groups = " + std::to_string(groups) + " exceeds the number of ranks (" +
                     std::to_string(n_ranks) + ")");
  const int group = static_cast<int>(static_cast<long long>(rank) * n_groups / n_ranks);
  MPI_Comm sub;
  MPI_Comm_split(comm, group, rank, &sub);
  int sub_rank = 0;
  MPI_Comm_rank(sub, &sub_rank);
  if (rank == 0)
  {
    std::filesystem::create_directories(out_dir);
    std::cout << "tuberflow sweep: " << n_files << " case(s) on " << n_ranks << " rank(s) in " << n_groups
              << " group(s) -> " << out_dir << "/sweep.csv" << std::endl;
  }
  MPI_Barrier(comm);

  // Each group runs files group, group + n_groups, ...; its root keeps the rows.
  std::vector<std::string> rows(n_files);
  for (int k = group; k < n_files; k += n_groups)
  {
    RunOptions o;
    o.case_file = files[k];
    o.output_dir = out_dir + "/" + names[k];
    o.overrides = overrides;
    o.quiet = true;
    const RunResult r = run_case(o, sub);
    rows[k] = csv_row(r);
    if (sub_rank == 0)
      std::cout << "  [" << k + 1 << "/" << n_files << "] " << names[k] << ": T_rel = " << std::setprecision(4)
                << r.relative_throughput << " %, omega = " << r.omega_mean << " +- " << r.omega_std
                << " rad/s (" << r.omega_samples << " tubers), " << r.wall_time << " s" << std::endl;
  }
  MPI_Comm_free(&sub);

  // Rows to rank 0 (each row is held by its group's root; other ranks send empty strings).
  std::string mine;
  for (int k = 0; k < n_files; ++k)
    if (sub_rank == 0 && !rows[k].empty())
      mine += std::to_string(k) + "\t" + rows[k] + "\n";
  int len = static_cast<int>(mine.size());
  std::vector<int> lens(n_ranks), offs(n_ranks, 0);
  MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, comm);
  for (int r = 1; r < n_ranks; ++r)
    offs[r] = offs[r - 1] + lens[r - 1];
  std::string all(rank == 0 ? static_cast<std::size_t>(offs.back() + lens.back()) : 0, '\0');
  MPI_Gatherv(mine.data(), len, MPI_CHAR, all.data(), lens.data(), offs.data(), MPI_CHAR, 0, comm);
  if (rank == 0)
  {
    std::vector<std::string> ordered(n_files);
    std::istringstream in(all);
    std::string line;
    while (std::getline(in, line))
    {
      const auto tab = line.find('\t');
      ordered[std::stoi(line.substr(0, tab))] = line.substr(tab + 1);
    }
    {
      std::ofstream out(out_dir + "/sweep.csv.part");
      out << csv_header << "\n";
      for (const auto& r : ordered)
        out << r << "\n";
    }
    dem::commit_file(out_dir + "/sweep.csv");
    std::cout << "wrote " << out_dir << "/sweep.csv" << std::endl;
  }
  return 0;
}
} // namespace tuberflow::apps
