#include "machines/paper2_agglomerate/agglomerate_stages.h"

#include "machines/paper2_agglomerate/agglomerate_geometry.h"
#include "machines/paper2_agglomerate/bed_height.h"
#include "util/text.h"

#include "dem/output.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <type_traits>

namespace tuberflow::apps
{
namespace
{
std::string fmt(double v, int digits = 4)
{
  return util::significant(v, digits);
}
double kinetic(const dem::SolverStats& st)
{
  return st.kinetic_translational + st.kinetic_rotational;
}

// A scalar of the stages' state as a checkpoint-table number and back (counts < 2^53 are exact).
template <class T>
double to_number(T x)
{
  if constexpr (std::is_enum_v<T>)
    return static_cast<double>(static_cast<long long>(x));
  else
    return static_cast<double>(x);
}
template <class T>
void from_number(T& x, double v)
{
  if constexpr (std::is_floating_point_v<T>)
    x = v;
  else
    x = static_cast<T>(std::llround(v));
}

const char* stages_table = "agglomerate_stages";
const char* bonded_table = "agglomerate_bonds_after_bonding"; ///< formed, intact, broken per class
const char* pressed_table = "agglomerate_compacted_pairs";    ///< gid pairs (a, b)
} // namespace

AgglomerateStages::AgglomerateStages(CaseRun& run, const Paper2AgglomerateSpec& spec,
                                     const TroughWalls& walls, int soil_material)
    : run_(run), a_(spec), walls_(walls), soil_(soil_material), dt_(run.time_step()),
      servo_({spec.load_force, spec.servo_gain, spec.servo_max_speed}),
      filter_weight_(dt_ / std::max(spec.force_filter_time, dt_)),
      csv_(run.output_dir() + "/timeseries.csv", run.rank() == 0), plane_z_(walls.park_z)
{
  auto steps_of = [&](double t)
  { return std::max(0LL, static_cast<long long>(std::llround(t / dt_))); };
  n_settle_ = steps_of(a_.settle_time);
  n_hold_ = std::max(1LL, steps_of(a_.hold_time));
  n_compress_max_ = std::max(1LL, steps_of(a_.max_compression_time));
  n_relax_ = steps_of(a_.relax_time);
  n_bonded_relax_ = steps_of(a_.bonded_relax_time);
  ts_every_ = std::max(1LL, steps_of(a_.time_series_interval));
  if (a_.soil_bond_rule == Paper2AgglomerateSpec::SoilBondRule::compaction)
    compaction_.cls = run.solver().parameters().bonds.pair_class(soil_material, soil_material);
}

const char* AgglomerateStages::name(Stage s)
{
  switch (s)
  {
  case Stage::settle:
    return "settle";
  case Stage::compress:
    return "compress";
  case Stage::release:
    return "release";
  default:
    return "relax";
  }
}

std::string AgglomerateStages::csv_header() const
{
  std::string h = "step,time_s,stage,plane_z_m,plane_velocity_m_per_s,plane_force_N,"
                  "plane_force_filtered_N,floor_reaction_N,trough_reaction_N,kinetic_energy_J,"
                  "max_overlap_ratio,contacts";
  for (const auto& b : run_.solver().parameters().bonds.classes)
    h += ",bonds_" + b.name + "_intact,bonds_" + b.name + "_broken";
  return h;
}

void AgglomerateStages::start(CaseRun& run)
{
  // A continuation into the stopped run's directory keeps the rows up to the checkpoint's step S:
  // every row of step S was written before the checkpoint (its writer is the last observer).
  const long long S = run.first_step();
  const auto up_to_S = [S](const std::string& line) { return std::atoll(line.c_str()) <= S; };
  if (!restarted_ || csv_.resume(csv_header(), up_to_S) < 0)
  {
    csv_.open();
    csv_.out() << csv_header() << "\n";
    csv_.end_row();
  }
  if (restarted_)
    return; // the state after step S is restored: no second filter update, no repeated row
  measure();
  row(true);
  if (n_settle_ == 0)
    end_settle();
}

void AgglomerateStages::measure()
{
  const std::vector<dem::Vec3> f = dem::exact_wall_forces(run_.solver().walls(), run_.comm());
  F_plane_ = f[walls_.plane].z; // the particles push the plane up
  F_filtered_ += filter_weight_ * (F_plane_ - F_filtered_);
  R_floor_ = -f[walls_.floor].z;
  R_trough_ = 0;
  for (std::size_t w = walls_.floor; w < walls_.floor + TroughWalls::walls; ++w)
    R_trough_ -= f[w].z;
}

void AgglomerateStages::row(bool force)
{
  const dem::DemSolver& s = run_.solver();
  st_ = run_.solver().stats();
  if (csv_.active() && s.step_count() != last_row_)
  {
    last_row_ = s.step_count();
    std::ostream& out = csv_.out();
    out << s.step_count() << "," << std::setprecision(10) << s.time() << "," << name(stage_) << ","
        << plane_z_ << "," << plane_v_ << "," << F_plane_ << "," << F_filtered_ << "," << R_floor_
        << "," << R_trough_ << "," << std::setprecision(8) << kinetic(st_) << ","
        << st_.max_overlap_ratio << "," << st_.contacts;
    for (std::size_t k = 0; k < st_.bonds.intact.size(); ++k)
      out << "," << st_.bonds.intact[k] << "," << st_.bonds.broken[k];
    out << "\n";
    csv_.end_row();
  }
  progress_line(force);
}

void AgglomerateStages::progress_line(bool force)
{
  if (!run_.talk() || !run_.progress().due(force))
    return;
  std::cout << "  [" << name(stage_) << "] t = " << fmt(run_.solver().time())
            << " s  plane z = " << fmt(1e3 * plane_z_, 5) << " mm  F = " << fmt(F_plane_, 5)
            << " N (filtered " << fmt(F_filtered_, 5) << ")  KE = " << fmt(kinetic(st_), 3)
            << " J  max overlap " << fmt(st_.max_overlap_ratio, 3);
  for (std::size_t k = 0; k < st_.bonds.intact.size(); ++k)
    std::cout << "  " << st_.bonds.names[k] << " " << st_.bonds.intact[k];
  std::cout << "  rebuilds " << run_.solver().rebuilds() << "  elapsed " << fmt(run_.elapsed())
            << " s" << std::endl;
}

void AgglomerateStages::before_wall_update(dem::DemSolver& solver, double t_new)
{
  (void)t_new;
  if (stage_ == Stage::compress)
    plane_v_ = servo_.speed(F_filtered_);
  plane_z_ -= dt_ * plane_v_;
  drive_load_plane(solver.walls()[walls_.plane], plane_z_, plane_v_);
}

void AgglomerateStages::end_of_step(dem::DemSolver& solver)
{
  measure();
  if (solver.step_count() % ts_every_ == 0)
    row(false);
  switch (stage_)
  {
  case Stage::settle:
    if (++k_ >= n_settle_)
      end_settle();
    break;
  case Stage::compress:
    ++k_;
    count_hold();
    if (r_.reached || k_ >= n_compress_max_)
      end_compress();
    break;
  case Stage::release:
    ++k_;
    if ((F_plane_ == 0.0 && plane_z_ > highest_top(solver) + a_.plane_clearance) ||
        k_ >= n_compress_max_)
      end_release();
    break;
  case Stage::relax:
    if (++k_ >= n_relax_)
      end_relax();
    break;
  case Stage::bonded_relax:
    if (++k_ >= n_bonded_relax_)
      end_bonded_relax();
    break;
  case Stage::done:
    break;
  }
}

/// The hold: |F_f - F_target| <= tol F_target for n_hold consecutive steps; means over them.
void AgglomerateStages::count_hold()
{
  const double err = servo_.relative_error(F_filtered_);
  if (std::abs(err) > a_.load_tolerance)
  {
    r_.held = 0;
    return;
  }
  if (r_.held == 0)
    sum_F_ = sum_floor_ = sum_trough_ = sum_err2_ = r_.hold_max_error = 0;
  ++r_.held;
  sum_F_ += F_plane_, sum_floor_ += R_floor_, sum_trough_ += R_trough_; // unfiltered means
  sum_err2_ += err * err;
  r_.hold_max_error = std::max(r_.hold_max_error, std::abs(err));
  if (r_.held >= n_hold_)
    r_.reached = true;
}

void AgglomerateStages::bond()
{
  dem::DemSolver& s = run_.solver();
  r_.bond_time = s.time();
  const std::vector<std::int64_t> formed =
      compaction_.cls < 0
          ? s.form_bonds()
          : s.form_bonds(false, [this](std::int64_t a, std::int64_t b, int cls, double gap)
                         { return compaction_.accept(a, b, cls, gap); });
  r_.after_bonding = s.bond_counts();
  if (!run_.talk())
    return;
  std::cout << "  bonds formed at t = " << fmt(r_.bond_time, 5) << " s:";
  for (std::size_t k = 0; k < formed.size(); ++k)
    std::cout << " " << r_.after_bonding.names[k] << " " << formed[k];
  std::cout << "  (paper: potato_soil " << paper2::potato_soil_bonds << ", soil_soil "
            << paper2::soil_soil_bonds << ")" << std::endl;
}

void AgglomerateStages::stage_state(const char* name) const
{
  if (a_.stage_states)
    dem::write_checkpoint(run_.solver(), run_.output_dir() + "/" + name);
}

void AgglomerateStages::end_settle()
{
  dem::DemSolver& s = run_.solver();
  r_.settle_kinetic_energy = kinetic(st_);
  r_.compress_start = s.time();
  r_.settled_top = highest_top(s);
  plane_z_ = r_.settled_top + a_.plane_clearance;
  drive_load_plane(s.walls()[walls_.plane], plane_z_, 0.0);
  if (run_.talk())
    std::cout << "  settled: highest sphere top " << fmt(1e3 * r_.settled_top, 5)
              << " mm; compressing" << std::endl;
  stage_state("settled.h5");
  if (a_.bond_moment == Paper2AgglomerateSpec::BondMoment::before_compression)
    bond();
  stage_ = Stage::compress;
  k_ = 0;
}

void AgglomerateStages::end_compress()
{
  dem::DemSolver& s = run_.solver();
  r_.compress_end = s.time();
  const double n_avg = double(std::max(1LL, r_.held));
  r_.hold_force = sum_F_ / n_avg, r_.hold_floor = sum_floor_ / n_avg,
  r_.hold_trough = sum_trough_ / n_avg;
  r_.hold_rms_error = std::sqrt(sum_err2_ / n_avg);
  r_.compressed_height = plane_z_;
  row(true);
  r_.compressed_overlap = st_.max_overlap_ratio;
  r_.compressed_kinetic_energy = kinetic(st_);
  r_.compressed_q99 = height_quantile(s, soil_, a_.soil_radius, r_.settled_top, bed_quantile);
  if (run_.talk() && !r_.reached)
    std::cout << "warning: Paper2 agglomerate/max compression time = " << a_.max_compression_time
              << " s reached without holding the load within " << a_.load_tolerance * 100
              << " % for " << a_.hold_time << " s (F = " << F_plane_
              << " N); bonding anyway (summary.json: load.reached = false)" << std::endl;
  stage_state("compressed.h5");
  if (compaction_.cls >= 0)
  {
    compaction_.pressed = compacted_pairs(s, compaction_.cls, a_.compaction_force_ratio);
    r_.compacted_pairs = static_cast<long long>(compaction_.pressed.size());
    if (run_.talk())
      std::cout << "  compaction rule: " << r_.compacted_pairs
                << " soil-soil pairs pressed with F >= " << a_.compaction_force_ratio
                << " x sigma_c pi R_B^2 under the load" << std::endl;
  }
  if (a_.bond_moment == Paper2AgglomerateSpec::BondMoment::under_load)
    bond();
  // Release: the plane withdraws at the release speed until it is clear of the bed (no force,
  // `plane clearance` above the highest sphere; at most `max compression time`), and on during
  // the relaxation.
  plane_v_ = -a_.release_speed;
  r_.release_start = s.time();
  stage_ = Stage::release;
  k_ = 0;
}

void AgglomerateStages::end_release()
{
  r_.release_end = run_.solver().time();
  row(true);
  stage_ = Stage::relax;
  k_ = 0;
  if (n_relax_ == 0)
    end_relax();
}

void AgglomerateStages::end_relax()
{
  row(true);
  stage_state("released.h5");
  if (a_.bond_moment != Paper2AgglomerateSpec::BondMoment::after_release)
    return done();
  bond();
  stage_ = Stage::bonded_relax;
  k_ = 0;
  if (n_bonded_relax_ == 0)
    end_bonded_relax();
}

void AgglomerateStages::end_bonded_relax()
{
  row(true);
  done();
}

void AgglomerateStages::done()
{
  stage_ = Stage::done;
  run_.request_stop();
}

template <class Self, class F>
void AgglomerateStages::state_fields(Self& self, F&& f)
{
  f(self.stage_), f(self.k_), f(self.last_row_);
  f(self.plane_z_), f(self.plane_v_);
  f(self.F_plane_), f(self.F_filtered_), f(self.R_floor_), f(self.R_trough_);
  f(self.sum_F_), f(self.sum_floor_), f(self.sum_trough_), f(self.sum_err2_);
  // of the last row's statistics, what a stage end reads (the settling's kinetic energy)
  f(self.st_.kinetic_translational), f(self.st_.kinetic_rotational);
  f(self.st_.max_overlap_ratio), f(self.st_.contacts);
  auto& r = self.r_;
  f(r.settle_kinetic_energy), f(r.compress_start), f(r.settled_top), f(r.compress_end);
  f(r.release_start), f(r.release_end), f(r.bond_time), f(r.compacted_pairs);
  f(r.reached), f(r.held), f(r.hold_force), f(r.hold_floor), f(r.hold_trough);
  f(r.hold_rms_error), f(r.hold_max_error);
  f(r.compressed_height), f(r.compressed_overlap), f(r.compressed_kinetic_energy);
  f(r.compressed_q99);
}

void AgglomerateStages::save_state(std::vector<dem::CheckpointTable>& tables) const
{
  // Global values, the same on every rank (the plane force is summed exactly): rank 0 writes.
  const bool writer = run_.rank() == 0;
  std::vector<double> state;
  state_fields(*this, [&state](const auto& x) { state.push_back(to_number(x)); });
  const int cols = static_cast<int>(state.size());
  tables.push_back({stages_table, cols, writer ? state : std::vector<double>{}});
  const dem::BondCounts& b = r_.after_bonding; // empty before the bonding
  std::vector<double> bonded;
  for (std::size_t q = 0; q < b.formed.size(); ++q)
    bonded.insert(bonded.end(), {double(b.formed[q]), double(b.intact[q]), double(b.broken[q])});
  const int classes = static_cast<int>(run_.solver().parameters().bonds.classes.size());
  tables.push_back({bonded_table, 3 * classes, writer ? bonded : std::vector<double>{}});
  std::vector<double> pairs;
  for (const auto& [a, c] : compaction_.pressed)
    pairs.insert(pairs.end(), {double(a), double(c)});
  tables.push_back({pressed_table, 2, writer ? pairs : std::vector<double>{}});
}

void AgglomerateStages::restore_walls(const std::string& checkpoint, dem::DemSolver& solver)
{
  int cols = 0;
  state_fields(*this, [&cols](const auto&) { ++cols; });
  const std::vector<double> state = dem::read_checkpoint_table(checkpoint, stages_table, cols).rows;
  if (state.size() != static_cast<std::size_t>(cols))
    throw std::invalid_argument("checkpoint '" + checkpoint + "': " + stages_table +
                                " has not one row");
  std::size_t i = 0;
  state_fields(*this, [&](auto& x) { from_number(x, state[i++]); });
  if (stage_ < Stage::settle || stage_ > Stage::done)
    throw std::invalid_argument("checkpoint '" + checkpoint + "': " + stages_table +
                                " holds no stage (" + std::to_string(state[0]) + ")");
  const std::vector<std::string> names = [&]
  {
    std::vector<std::string> n;
    for (const auto& c : solver.parameters().bonds.classes)
      n.push_back(c.name);
    return n;
  }();
  const int classes = static_cast<int>(names.size());
  const std::vector<double> bonded =
      dem::read_checkpoint_table(checkpoint, bonded_table, 3 * classes).rows;
  r_.after_bonding = {};
  if (!bonded.empty())
  {
    r_.after_bonding.names = names;
    for (int q = 0; q < classes; ++q)
    {
      r_.after_bonding.formed.push_back(std::llround(bonded[3 * q]));
      r_.after_bonding.intact.push_back(std::llround(bonded[3 * q + 1]));
      r_.after_bonding.broken.push_back(std::llround(bonded[3 * q + 2]));
    }
  }
  const std::vector<double> pairs = dem::read_checkpoint_table(checkpoint, pressed_table, 2).rows;
  compaction_.pressed.clear();
  for (std::size_t k = 0; k + 1 < pairs.size(); k += 2)
    compaction_.pressed.emplace_back(std::llround(pairs[k]), std::llround(pairs[k + 1]));
  restarted_ = true;
  drive_load_plane(solver.walls()[walls_.plane], plane_z_, plane_v_);
}

void AgglomerateStages::finish(CaseRun& run)
{
  r_.final_top = highest_top(run.solver());
  r_.final_q99 = height_quantile(run.solver(), soil_, a_.soil_radius, r_.final_top, bed_quantile);
  r_.final_stats = st_;
  r_.final_plane_force = F_plane_;
  csv_.close();
}
} // namespace tuberflow::apps
