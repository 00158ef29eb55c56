#include "case/standard_outputs.h"

#include "util/text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <regex>
#include <sstream>

namespace tuberflow::apps
{
namespace
{
/// A rod belt whose rods ride on carriers (a compliant belt): its sag goes into the series.
const dem::RodBeltGeometry* carried_rods(const dem::Wall& w)
{
  const auto* belt = std::get_if<dem::RodBeltGeometry>(&w.geometry());
  return belt && !belt->carriers.empty() ? belt : nullptr;
}
} // namespace

namespace
{
/// Rows of timeseries.csv without Output/time series interval.
constexpr long long default_time_series_steps = 100;

std::string fmt(double v, int digits = 3)
{
  return util::significant(v, digits);
}
} // namespace

TimeSeriesCsv::TimeSeriesCsv(CaseRun& run, std::function<std::string()> progress_fields)
    : run_(run), progress_fields_(std::move(progress_fields)),
      every_(run.setup().output.time_series_interval > 0
                 ? steps_per(run.setup().output.time_series_interval, run.time_step())
                 : default_time_series_steps),
      file_(run.output_dir() + "/timeseries.csv", run.rank() == 0)
{
}

void TimeSeriesCsv::start(CaseRun& run)
{
  std::ostringstream h;
  h << "step,time_s,particles,contacts,wall_contacts,kinetic_translational_J,"
       "kinetic_rotational_J,max_overlap_ratio";
  for (const auto& w : run.solver().walls())
    h << "," << w.name() << "_Fx_N," << w.name() << "_Fy_N," << w.name() << "_Fz_N";
  for (const auto& b : run.solver().parameters().bonds.classes)
    h << ",bonds_" << b.name << "_intact,bonds_" << b.name << "_broken";
  for (const auto& w : run.solver().walls())
    if (carried_rods(w))
      h << "," << w.name() << "_sag_m";
  const std::string header = h.str();
  // A restart into the directory of the run it continues continues its series: the rows before
  // the checkpoint's step S and the one at S if it is on the interval grid (the rows an
  // uninterrupted run has); a stopped run's extra last row at S (off the grid) and anything the
  // stopped run wrote after S go.
  const long long S = run.first_step();
  bool have_S = false;
  const long long kept = run.options().restart.empty()
                             ? -1
                             : file_.resume(header,
                                            [&](const std::string& line)
                                            {
                                              const long long step = std::atoll(line.c_str());
                                              have_S = have_S || (step == S && S % every_ == 0);
                                              return step < S || (step == S && S % every_ == 0);
                                            });
  if (kept < 0)
  {
    file_.open();
    file_.out() << header << "\n";
    file_.end_row();
  }
  // The start row (stats() is collective: rank 0, which holds the file, decides for all).
  int start_row = kept < 0 || (!have_S && S % every_ == 0);
  MPI_Bcast(&start_row, 1, MPI_INT, 0, run.comm());
  if (start_row)
    row(run.solver().stats());
}

void TimeSeriesCsv::row(const dem::SolverStats& st)
{
  if (!file_.active())
    return;
  const dem::DemSolver& s = run_.solver();
  std::ostream& out = file_.out();
  out << s.step_count() << "," << std::setprecision(10) << s.time() << "," << st.particles << ","
      << st.contacts << "," << st.wall_contacts << "," << std::setprecision(8)
      << st.kinetic_translational << "," << st.kinetic_rotational << "," << st.max_overlap_ratio;
  for (const auto& w : s.walls())
    out << "," << w.total_force.x << "," << w.total_force.y << "," << w.total_force.z;
  for (std::size_t k = 0; k < st.bonds.intact.size(); ++k)
    out << "," << st.bonds.intact[k] << "," << st.bonds.broken[k];
  for (const auto& w : s.walls())
    if (const dem::RodBeltGeometry* belt = carried_rods(w))
    {
      // Sag: the largest displacement of a rod below its rigid place (along the strand's "up";
      // rod offsets are replicated, the same on every rank).
      double sag = 0;
      const dem::Vec3 up = belt->path.frame().m;
      for (const dem::Vec3& o : belt->rod_offset)
        sag = std::max(sag, -dot(o, up));
      out << "," << sag;
    }
  out << "\n";
  file_.end_row();
}

void TimeSeriesCsv::end_of_step(dem::DemSolver& solver)
{
  const long long s = solver.step_count();
  if (s % every_ != 0 && !run_.at_end())
    return;
  const dem::SolverStats st = solver.stats();
  row(st);
  if (!run_.talk() || !run_.progress().due())
    return;
  const long long first = run_.first_step(), last = run_.last_step();
  const double frac = double(s - first) / double(std::max(1LL, last - first));
  std::cout << "  step " << s << "/" << last << " (" << fmt(100 * frac)
            << " %)  t = " << fmt(solver.time(), 4) << " s  particles " << st.particles
            << "  contacts " << st.contacts << "  KE "
            << fmt(st.kinetic_translational + st.kinetic_rotational) << " J"
            << (progress_fields_ ? progress_fields_() : std::string()) << "  "
            << run_.progress().elapsed_and_eta(frac) << std::endl;
}

Snapshots::Snapshots(CaseRun& run)
    : run_(run), every_(steps_per(run.setup().output.snapshot_interval, run.time_step())),
      xdmf_(run.output_dir() + "/particles.xdmf")
{
}

void Snapshots::start(CaseRun& run)
{
  std::array<int, 2> resumed = {-1, 0};
  if (!run.options().restart.empty() && run.rank() == 0)
    resumed = resume();
  MPI_Bcast(resumed.data(), 2, MPI_INT, 0, run.comm());
  const long long S = run.first_step();
  if (resumed[0] >= 0)
    index_ = resumed[0];
  if (resumed[0] < 0 || (every_ > 0 && S % every_ == 0 && !resumed[1]))
    write();
}

std::array<int, 2> Snapshots::resume()
{
  std::ifstream in(run_.output_dir() + "/particles.xdmf");
  if (!in)
    return {-1, 0};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The entries as dem::XdmfIndex::write() lays them out: time, count, file of the positions.
  static const std::regex entry(
      "<Time Value=\"([^\"]+)\"/>\\s*<Topology TopologyType=\"Polyvertex\" NumberOfElements="
      "\"([0-9]+)\"/>\\s*<Geometry[^>]*><DataItem[^>]*>([^:<]+):/position");
  const double dt = run_.time_step(), t_S = run_.solver().time();
  const long long S = run_.first_step();
  const bool S_on_grid = every_ > 0 && S % every_ == 0;
  // The index holds exact times (step x time step): a quarter step tells them apart.
  const double tol = 0.25 * dt;
  std::array<int, 2> kept = {0, 0};
  for (std::sregex_iterator m(text.begin(), text.end(), entry), end; m != end; ++m)
  {
    const double t = std::stod((*m)[1]);
    const bool at_S = std::abs(t - t_S) <= tol;
    if (!(t < t_S - tol || (at_S && S_on_grid)))
      continue;
    xdmf_.add(t, (*m)[3], std::stol((*m)[2]));
    ++kept[0];
    kept[1] = kept[1] || at_S;
  }
  xdmf_.write();
  return kept;
}

void Snapshots::end_of_step(dem::DemSolver& solver)
{
  if (every_ > 0 && solver.step_count() % every_ == 0)
    write();
}

void Snapshots::write()
{
  char name[64];
  std::snprintf(name, sizeof name, "snapshots/particles_%06d.h5", index_++);
  const dem::DemSolver& s = run_.solver();
  dem::write_snapshot(s, run_.output_dir() + "/" + name);
  // The spheres in the file: every owned sphere, clump members included.
  long long local = static_cast<long long>(s.particles().n_owned), n = 0;
  MPI_Allreduce(&local, &n, 1, MPI_LONG_LONG, MPI_SUM, run_.comm());
  if (run_.rank() == 0)
  {
    xdmf_.add(s.time(), name, static_cast<long>(n));
    xdmf_.write();
  }
}

BondFormation::BondFormation(CaseRun& run)
    : run_(run), step_(std::llround(run.setup().bonds.formation_time / run.time_step()))
{
}

void BondFormation::start(CaseRun& run)
{
  if (run.options().restart.empty())
    form_if_due();
}

void BondFormation::end_of_step(dem::DemSolver& solver)
{
  (void)solver;
  form_if_due();
}

void BondFormation::form_if_due()
{
  dem::DemSolver& s = run_.solver();
  if (s.step_count() != step_)
    return;
  const std::vector<std::int64_t> formed = s.form_bonds();
  if (!run_.talk())
    return;
  std::cout << "  bonds formed at t = " << s.time() << " s:";
  for (std::size_t k = 0; k < formed.size(); ++k)
    std::cout << " " << s.parameters().bonds.classes[k].name << " " << formed[k];
  std::cout << std::endl;
}

Checkpoints::Checkpoints(CaseRun& run)
    : run_(run), every_(steps_per(run.setup().output.checkpoint_interval, run.time_step()))
{
}

void Checkpoints::end_of_step(dem::DemSolver& solver)
{
  const long long s = solver.step_count();
  if (every_ > 0 && s % every_ == 0 && s != run_.last_step())
  {
    run_.write_checkpoint(run_.output_dir() + "/checkpoint_" + std::to_string(s) + ".h5");
    if (!solver.parameters().sinks.empty())
      solver.rebuild_now(); // as a continuation from it does (DemSolver::rebuild_now)
  }
}
} // namespace tuberflow::apps
