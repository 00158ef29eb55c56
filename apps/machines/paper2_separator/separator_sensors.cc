#include "machines/paper2_separator/separator_sensors.h"

#include "util/text.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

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
                                   const SeparatorStart& start, double check_interval,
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

SeparatorTimeSeries::SeparatorTimeSeries(CaseRun& run, const SeparatorSensors& sensors,
                                         const SeparatorStart& start, double interval)
    : run_(run), sensors_(sensors), start_(start), every_(every(interval, run.time_step())),
      csv_(run.output_dir() + "/separator_timeseries.csv", run.rank() == 0)
{
}

void SeparatorTimeSeries::start(CaseRun& run)
{
  (void)run;
  csv_.open();
  if (csv_.active())
  {
    csv_.out() << "time_s,soil_on_device,soil_removed,soil_collected,soil_lost,potatoes_on_device,"
                  "potatoes_collected";
    for (const auto& n : start_.bonds.names)
      csv_.out() << ",bonds_" << n << "_intact,bonds_" << n << "_broken";
    csv_.out() << ",kinetic_energy_J\n";
    csv_.end_row();
  }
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
