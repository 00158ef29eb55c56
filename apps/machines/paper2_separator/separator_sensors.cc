#include "machines/paper2_separator/separator_sensors.h"

#include "util/text.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace tuberflow::apps
{
namespace
{
long long every(double interval, double dt)
{
  return std::max(1LL, static_cast<long long>(std::llround(interval / dt)));
}
} // namespace

SeparatorSensors::SeparatorSensors(CaseRun& run, const SeparatorLayout& g, int soil_material,
                                   SeparatorStart& start, double check_interval,
                                   double settle_time)
    : run_(run), tracker_(g, soil_material), start_(start),
      check_every_(every(check_interval, run.time_step())), settle_time_(settle_time),
      deletes_(!run.setup().solver.sinks.empty())
{
}

void SeparatorSensors::update(const dem::DemSolver& s)
{
  if (!deletes_) // with sinks the solver counts the removed soil (SoilTracker::census)
    tracker_.check(s);
  census_ = tracker_.census(s, start_.soil, start_.potatoes);
}

void SeparatorSensors::end_of_step(dem::DemSolver& solver)
{
  const long long s = solver.step_count();
  if (s % check_every_ != 0 && s != run_.last_step())
    return;
  update(solver);
  if (all_collected_time_ < 0 && census_.potatoes_on_device == 0)
    all_collected_time_ = solver.time();
  const double half_step = 0.5 * run_.time_step();
  if (all_collected_time_ >= 0 && solver.time() >= all_collected_time_ + settle_time_ - half_step)
    run_.request_stop();
}

void SeparatorSensors::save_state(std::vector<dem::CheckpointTable>& tables) const
{
  // Global values, identical on every rank: rank 0 writes them.
  const bool writer = run_.rank() == 0;
  const dem::BondCounts& b = start_.bonds;
  std::vector<double> start{double(start_.soil), double(start_.potatoes)};
  for (std::size_t q = 0; q < b.names.size(); ++q)
    start.insert(start.end(), {double(b.formed[q]), double(b.intact[q]), double(b.broken[q])});
  const int cols = static_cast<int>(start.size());
  tables.push_back({"separator_start", cols, writer ? start : std::vector<double>{}});
  tables.push_back({"separator_cleared", 2,
                    writer ? std::vector<double>{double(start_.soil_cleared),
                                                 double(start_.members_in_blades)}
                           : std::vector<double>{}});
  const std::vector<long long>& ids = tracker_.removed();
  tables.push_back({"separator_removed", 1,
                    writer ? std::vector<double>(ids.begin(), ids.end()) : std::vector<double>{}});
  tables.push_back({"separator_collected", 1,
                    writer ? std::vector<double>{all_collected_time_} : std::vector<double>{}});
}

void SeparatorSensors::restore_state(const std::string& checkpoint)
{
  dem::BondCounts& b = start_.bonds; // names and class count: the case's, from check_state()
  const int classes = static_cast<int>(b.names.size());
  const auto start = dem::read_checkpoint_table(checkpoint, "separator_start", 2 + 3 * classes);
  if (start.rows.size() != static_cast<std::size_t>(2 + 3 * classes))
    throw std::invalid_argument("checkpoint '" + checkpoint + "': separator_start has no row");
  start_.soil = std::llround(start.rows[0]), start_.potatoes = std::llround(start.rows[1]);
  const auto cleared = dem::read_checkpoint_table(checkpoint, "separator_cleared", 2);
  if (cleared.rows.size() != 2)
    throw std::invalid_argument("checkpoint '" + checkpoint + "': separator_cleared has no row");
  start_.soil_cleared = std::llround(cleared.rows[0]);
  start_.members_in_blades = std::llround(cleared.rows[1]);
  for (int q = 0; q < classes; ++q)
  {
    b.formed[q] = std::llround(start.rows[2 + 3 * q]);
    b.intact[q] = std::llround(start.rows[3 + 3 * q]);
    b.broken[q] = std::llround(start.rows[4 + 3 * q]);
  }
  const auto removed = dem::read_checkpoint_table(checkpoint, "separator_removed", 1).rows;
  std::vector<long long> ids;
  for (const double id : removed)
    ids.push_back(std::llround(id));
  tracker_.restore_removed(std::move(ids));
  const auto collected = dem::read_checkpoint_table(checkpoint, "separator_collected", 1).rows;
  all_collected_time_ = collected.empty() ? -1 : collected[0];
}

SeparatorTimeSeries::SeparatorTimeSeries(CaseRun& run, const SeparatorSensors& sensors,
                                         const SeparatorStart& start, double interval)
    : run_(run), sensors_(sensors), start_(start), every_(every(interval, run.time_step())),
      csv_(run.output_dir() + "/separator_timeseries.csv", run.rank() == 0)
{
}

void SeparatorTimeSeries::start(CaseRun& run)
{
  std::ostringstream h;
  h << "time_s,soil_on_device,soil_removed,soil_collected,soil_lost,potatoes_on_device,"
       "potatoes_collected";
  for (const auto& n : start_.bonds.names)
    h << ",bonds_" << n << "_intact,bonds_" << n << "_broken";
  h << ",kinetic_energy_J";
  // A restart into the stopped run's directory keeps the rows an uninterrupted run has before
  // the checkpoint's step S (and the one at S if it is on the interval grid), as timeseries.csv.
  const long long S = run.first_step();
  const double dt = run.time_step();
  bool have_S = false;
  const long long kept =
      run.options().restart.empty()
          ? -1
          : csv_.resume(h.str(), [&](const std::string& line) {
              const long long step = std::llround(std::atof(line.c_str()) / dt);
              have_S = have_S || (step == S && S % every_ == 0);
              return step < S || (step == S && S % every_ == 0);
            });
  if (kept < 0)
  {
    csv_.open();
    csv_.out() << h.str() << "\n";
    csv_.end_row();
  }
  int start_row = kept < 0 || (!have_S && S % every_ == 0); // rank 0 holds the file: it decides
  MPI_Bcast(&start_row, 1, MPI_INT, 0, run.comm());
  if (start_row)
    row();
}

void SeparatorTimeSeries::row()
{
  const dem::SolverStats st = run_.solver().stats(); // collective
  if (!csv_.active())
    return;
  const Census& k = sensors_.census();
  std::ostream& out = csv_.out();
  out << std::setprecision(8) << run_.solver().time() << "," << k.soil_on_device << ","
      << k.soil_removed << "," << k.soil_collected << "," << k.soil_lost << ","
      << k.potatoes_on_device << "," << k.potatoes_collected;
  for (std::size_t q = 0; q < st.bonds.intact.size(); ++q)
    out << "," << st.bonds.intact[q] << "," << st.bonds.broken[q] - start_.bonds.broken[q];
  out << "," << st.kinetic_translational + st.kinetic_rotational << "\n";
  csv_.end_row();
}

void SeparatorTimeSeries::end_of_step(dem::DemSolver& solver)
{
  const long long s = solver.step_count();
  if (s % every_ != 0 && !run_.at_end())
    return;
  row();
  if (!run_.talk() || !run_.progress().due())
    return;
  const Census& k = sensors_.census();
  constexpr int digits = 4;
  std::cout << "  t = " << util::significant(solver.time(), digits) << " s (step " << s << "/"
            << run_.last_step() << ")  soil on device " << k.soil_on_device << ", removed "
            << k.soil_removed << ", collected " << k.soil_collected << ", lost " << k.soil_lost
            << "; potatoes collected " << k.potatoes_collected << "/" << start_.potatoes
            << "  rebuilds " << solver.rebuilds() << "  elapsed " << util::significant(run_.elapsed(), 3) << " s" << std::endl;
}
} // namespace tuberflow::apps
