#pragma once
// The stages of the Paper 2 agglomerate generation (Sec. 2.2.2, Figure 3) as one observer of the
// run (phase drive), a small state machine that also drives the load plane and writes
// DIR/timeseries.csv:
//
//   settle        soil and potatoes settle under gravity (settle time); the plane is parked.
//   compress      the plane is put just above the bed and driven by the servo of dem/servo.h,
//                 v = clip(g (F_target - F_f), -v_max, v_max), until |F_f - F_target| <=
//                 tol F_target has held for `hold time` (or `max compression time` passed).
//   release       the plane withdraws at `release speed` until it is clear of the bed.
//   relax         the bed relaxes for `relax time` (the plane keeps withdrawing).
//   bonded relax  with `bond moment = after release` only: bonds form after the relaxation,
//                 then `bonded relax time` of further relaxation.
// With `bond moment = under load` the bonds form at the end of the compression, with `before
// compression` at the end of the settling. With `soil-soil bond rule = compaction` the soil-soil
// pairs pressed hard enough are chosen at the end of the hold and bond after the release if they
// still touch (compaction_rule.h). With `stage states` the bed is written at the ends of the
// settling (settled.h5), of the hold (compressed.h5) and of the relaxation (released.h5).
//
// Every step: before the wall update the plane moves to z(t + dt) = z(t) - dt v (v positive
// downwards, chosen from the filtered force of the previous step) with material velocity -v e_z
// (Wall::driven_velocity); after the step the plane force is summed exactly (Wall::force_fixed,
// rank-independent) and low-pass filtered, F_f <- F_f + (dt / max(tau, dt)) (F - F_f).
//
// A checkpoint holds the stages' whole state (save_state: the stage and its step count, the
// plane's height and speed, the filtered force, the hold's sums, the record so far, the bond
// counts after bonding and the compaction rule's pairs), so a case stopped in any stage continues
// (`--restart`) to bitwise the uninterrupted run's summary and time series, on any rank count;
// into the stopped run's directory, timeseries.csv keeps its rows up to the checkpoint's step.
#include "case/case_run.h"
#include "case/series_file.h"
#include "machines/paper2_agglomerate/agglomerate_spec.h"
#include "machines/paper2_agglomerate/compaction_rule.h"

#include "dem/bonds.h"
#include "dem/servo.h"

#include <cstddef>
#include <string>
#include <vector>

namespace tuberflow::apps
{
/// Indices of the trough's walls and of the load plane among the solver's walls.
struct TroughWalls
{
  std::size_t floor = 0;                  ///< the floor, followed by the four side walls
  std::size_t plane = 0;                  ///< the load plane
  double park_z = 0;                      ///< the plane's height while the bed settles [m]
  static constexpr std::size_t walls = 5; ///< floor and four side walls
};

/// What the stages measured, for summary.json.
struct StageRecord
{
  double settle_kinetic_energy = 0, compress_start = 0, settled_top = 0;
  double compress_end = 0, release_start = 0, release_end = 0, bond_time = 0;
  long long compacted_pairs = 0; ///< soil-soil pairs chosen by the compaction rule (0: not used)
  bool reached = false;
  long long held = 0; ///< steps the load was held within the tolerance
  double hold_force = 0, hold_floor = 0, hold_trough = 0, hold_rms_error = 0, hold_max_error = 0;
  double compressed_height = 0, compressed_overlap = 0, compressed_kinetic_energy = 0,
         compressed_q99 = 0;
  double final_top = 0, final_q99 = 0, final_plane_force = 0;
  dem::BondCounts after_bonding;
  dem::SolverStats final_stats;
};

class AgglomerateStages : public RunObserver
{
public:
  AgglomerateStages(CaseRun& run, const Paper2AgglomerateSpec& spec, const TroughWalls& walls,
                    int soil_material);
  void start(CaseRun& run) override;
  void before_wall_update(dem::DemSolver& solver, double t_new) override;
  void end_of_step(dem::DemSolver& solver) override;
  void finish(CaseRun& run) override;
  void save_state(std::vector<dem::CheckpointTable>& tables) const override;
  /// Restores all of the stages' state (the plane's position depends on all of it) and puts the
  /// plane where the stopped run had it.
  void restore_walls(const std::string& checkpoint, dem::DemSolver& solver) override;
  const StageRecord& record() const { return r_; }

  /// The quantile of the soil tops reported as the bed height [-].
  static constexpr double bed_quantile = 0.99;

private:
  enum class Stage
  {
    settle,
    compress,
    release,
    relax,
    bonded_relax,
    done
  };
  static const char* name(Stage s);
  /// Calls f(member) for every scalar of the state a continuation needs, in the order of the
  /// checkpoint table "agglomerate_stages" (one visitor for writing and reading it).
  template <class Self, class F>
  static void state_fields(Self& self, F&& f);
  std::string csv_header() const;
  void measure();
  void row(bool force);
  void progress_line(bool force);
  void count_hold();
  void bond();
  void stage_state(const char* name) const;
  void end_settle();
  void end_compress();
  void end_release();
  void end_relax();
  void end_bonded_relax();
  void done();

  CaseRun& run_;
  const Paper2AgglomerateSpec& a_;
  TroughWalls walls_;
  int soil_;
  double dt_;
  dem::ServoController servo_;
  double filter_weight_;
  long long n_settle_, n_hold_, n_compress_max_, n_relax_, n_bonded_relax_, ts_every_;
  SeriesFile csv_;
  Stage stage_ = Stage::settle;
  long long k_ = 0; ///< steps in the current stage
  long long last_row_ =
      -1; ///< step of the last CSV row (a stage end may coincide with a regular row)
  double plane_z_, plane_v_ = 0; ///< v: velocity along -z (down, into the bed) [m/s]
  double F_plane_ = 0, F_filtered_ = 0, R_floor_ = 0, R_trough_ = 0;
  double sum_F_ = 0, sum_floor_ = 0, sum_trough_ = 0, sum_err2_ = 0;
  dem::SolverStats st_; ///< the statistics of the last row
  StageRecord r_;
  CompactionRule compaction_; ///< soil-soil compaction rule (soil-soil bond rule = compaction)
  bool restarted_ = false;    ///< continued from a checkpoint (restore_walls)
};
} // namespace tuberflow::apps
