// `tuberflow sweep FILE.prm... --output DIR [--set section/key=value ...] [--groups N]`
// Runs a list of Paper 1 rig settings, spread over MPI sub-communicators (N groups of ranks, each
// running its share of the files one after another), and writes DIR/<case>/ for every file plus
// one table DIR/sweep.csv with a row per file, in the order given.
#include "case/case_run.h"
#include "commands/commands.h"
#include "machines/paper1_rig/rig_machine.h"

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

struct SweepOptions
{
  std::vector<std::string> files, overrides;
  std::string out_dir;
  long long groups = 0; ///< 0: as many as possible
};

SweepOptions parse_args(const Args& args)
{
  SweepOptions o;
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&]() -> std::string
    {
      if (i + 1 >= args.size())
        throw InputError(a + " needs a value\n" + sweep_usage);
      return args[++i];
    };
    if (a == "--output" || a == "-o")
      o.out_dir = value();
    else if (a == "--set")
      o.overrides.push_back(value());
    else if (a == "--groups")
    {
      const std::string v = value();
      char* end = nullptr;
      o.groups = std::strtoll(v.c_str(), &end, 10);
      if (*end != '\0' || o.groups < 1)
        throw InputError("--groups = " + v + " must be a whole number >= 1");
    }
    else if (a == "--help" || a == "-h")
      throw HelpRequested(sweep_usage);
    else if (!a.empty() && a[0] == '-')
      throw InputError("unknown option " + a + "\n" + sweep_usage);
    else
      o.files.push_back(a);
  }
  if (o.files.empty())
    throw InputError(std::string("no case files given\n") + sweep_usage);
  if (o.out_dir.empty())
    throw InputError(std::string("--output DIR is required\n") + sweep_usage);
  return o;
}

/// Every case is read and checked before any output exists; returns their names.
std::vector<std::string> check_cases(const SweepOptions& o)
{
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const auto& f : o.files)
  {
    const CaseSetup c = read_case(f, o.overrides);
    if (!dynamic_cast<const Paper1Rig*>(c.machine.get()))
      throw InputError(f + ": sweep runs Paper 1 rig cases; set Paper1 rig/enable = true");
    names.push_back(c.name);
  }
  for (const auto& n : names)
    if (!seen.insert(n).second)
      throw InputError("two case files have the same name '" + n +
                       "' (their outputs would collide)");
  return names;
}

std::string csv_row(const RunResult& run)
{
  const Paper1Rig& rig = rig_of(run, run.case_name);
  const RigResult& r = rig.result();
  const Paper1RigSpec& s = rig.spec();
  std::ostringstream o;
  o << std::setprecision(8) << run.case_name << "," << 60.0 * s.belt_speed << ","
    << s.head_angle_deg << "," << 1000.0 * s.base_height << "," << s.potato_set << ","
    << s.tuber_count << "," << 1000.0 * s.tuber.mean_mass << "," << r.relative_throughput << ","
    << r.relative_throughput_count << "," << r.omega_mean << "," << r.omega_std << ","
    << r.omega_samples << "," << (r.belt_empty ? "true" : "false") << "," << std::setprecision(4)
    << run.wall_time;
  return o.str();
}

/// Rank 0 gets the rows held by the groups' roots (other ranks send empty strings), in file order.
std::vector<std::string> gather_rows(const std::vector<std::string>& rows, bool group_root,
                                     MPI_Comm comm)
{
  int rank = 0, n_ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n_ranks);
  std::string mine;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (group_root && !rows[k].empty())
      mine += std::to_string(k) + "\t" + rows[k] + "\n";
  int len = static_cast<int>(mine.size());
  std::vector<int> lens(n_ranks), offs(n_ranks, 0);
  MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, comm);
  for (int r = 1; r < n_ranks; ++r)
    offs[r] = offs[r - 1] + lens[r - 1];
  std::string all(rank == 0 ? static_cast<std::size_t>(offs.back() + lens.back()) : 0, '\0');
  MPI_Gatherv(mine.data(), len, MPI_CHAR, all.data(), lens.data(), offs.data(), MPI_CHAR, 0, comm);
  std::vector<std::string> ordered(rows.size());
  std::istringstream in(all);
  for (std::string line; std::getline(in, line);)
  {
    const auto tab = line.find('\t');
    ordered[std::stoi(line.substr(0, tab))] = line.substr(tab + 1);
  }
  return ordered;
}

void write_table(const std::string& out_dir, const std::vector<std::string>& rows)
{
  {
    std::ofstream out(out_dir + "/sweep.csv.part");
    out << csv_header << "\n";
    for (const auto& r : rows)
      if (!r.empty()) // a case a signal stopped has no row
        out << r << "\n";
  }
  dem::commit_file(out_dir + "/sweep.csv");
  std::cout << "wrote " << out_dir << "/sweep.csv" << std::endl;
}
} // namespace

int sweep_command(const Args& args, MPI_Comm comm)
{
  int rank = 0, n_ranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &n_ranks);
  const SweepOptions opt = parse_args(args);
  const std::vector<std::string> names = check_cases(opt);
  const int n_files = static_cast<int>(opt.files.size());
  const int n_groups = static_cast<int>(
      std::min<long long>(opt.groups > 0 ? opt.groups : n_ranks, std::min(n_ranks, n_files)));
  if (opt.groups > n_ranks)
    throw InputError("--groups = " + std::to_string(opt.groups) + " exceeds the number of ranks (" +
                     std::to_string(n_ranks) + ")");
  const int group = static_cast<int>(static_cast<long long>(rank) * n_groups / n_ranks);
  MPI_Comm sub;
  MPI_Comm_split(comm, group, rank, &sub);
  int sub_rank = 0;
  MPI_Comm_rank(sub, &sub_rank);
  if (rank == 0)
  {
    std::filesystem::create_directories(opt.out_dir);
    std::cout << "tuberflow sweep: " << n_files << " case(s) on " << n_ranks << " rank(s) in "
              << n_groups << " group(s) -> " << opt.out_dir << "/sweep.csv" << std::endl;
  }
  MPI_Barrier(comm);
  // Each group runs files group, group + n_groups, ...; its root keeps the rows.
  std::vector<std::string> rows(n_files);
  int stopped = 0; // this group was stopped by a signal
  for (int k = group; k < n_files; k += n_groups)
  {
    RunOptions o;
    o.case_file = opt.files[k];
    o.output_dir = opt.out_dir + "/" + names[k];
    o.overrides = opt.overrides;
    o.quiet = true;
    const RunResult r = run_case(o, sub);
    if (r.interrupted) // no row of an unfinished case; the files after it are not started
    {
      stopped = 1;
      break;
    }
    rows[k] = csv_row(r);
    const RigResult& rig = rig_of(r, r.case_name).result();
    if (sub_rank == 0)
      std::cout << "  [" << k + 1 << "/" << n_files << "] " << names[k]
                << ": T_rel = " << std::setprecision(4) << rig.relative_throughput
                << " %, omega = " << rig.omega_mean << " +- " << rig.omega_std << " rad/s ("
                << rig.omega_samples << " tubers), " << r.wall_time << " s" << std::endl;
  }
  MPI_Comm_free(&sub);
  const std::vector<std::string> ordered = gather_rows(rows, sub_rank == 0, comm);
  if (rank == 0)
    write_table(opt.out_dir, ordered);
  int any_stopped = 0;
  MPI_Allreduce(&stopped, &any_stopped, 1, MPI_INT, MPI_MAX, comm);
  if (any_stopped && rank == 0)
    std::cerr << "sweep stopped by a signal: sweep.csv holds the finished cases only" << std::endl;
  return any_stopped ? exit_interrupted : 0;
}
} // namespace tuberflow::apps
