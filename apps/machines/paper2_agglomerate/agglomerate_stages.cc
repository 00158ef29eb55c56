#include "machines/paper2_agglomerate/agglomerate_stages.h"

#include "machines/paper2_agglomerate/agglomerate_geometry.h"
#include "machines/paper2_agglomerate/bed_height.h"
#include "util/text.h"

#include "dem/output.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>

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

void AgglomerateStages::start(CaseRun& run)
{
  csv_.open();
  if (csv_.active())
  {
    csv_.out() << "step,time_s,stage,plane_z_m,plane_velocity_m_per_s,plane_force_N,plane_force_"
                  "filtered_N,"
                  "floor_reaction_N,trough_reaction_N,kinetic_energy_J,max_overlap_ratio,contacts";
    for (const auto& b : run.solver().parameters().bonds.classes)
      csv_.out() << ",bonds_" << b.name << "_intact,bonds_" << b.name << "_broken";
    csv_.out() << "\n";
    csv_.end_row();
  }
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

void AgglomerateStages::finish(CaseRun& run)
{
  r_.final_top = highest_top(run.solver());
  r_.final_q99 = height_quantile(run.solver(), soil_, a_.soil_radius, r_.final_top, bed_quantile);
  r_.final_stats = st_;
  r_.final_plane_force = F_plane_;
  csv_.close();
}
} // namespace tuberflow::apps
