#pragma once
// The DEM-FEM coupling as a DEM step observer (dem/step_observer.h): a deforming FEM surface is a
// DEM mesh wall, and the DEM contact forces on it are the FEM's surface loads.
//
// Windows. One FEM step dt_FEM = n dt_DEM is one window of n DEM steps; window w spans
// [T_w, T_w+1], T_w = t_0 + w n dt. The FEM surface x_w = X + u(T_w) is known at window ends.
//
// What the DEM sees (both schemes). During window w the wall follows the FEM surface linearly
// interpolated in time, with the velocity of that motion:
//
//   x(T_w + r dt) = x_w + (r / n) (x_w+1 - x_w),   v = (x_w+1 - x_w) / (n dt),   r = 1 .. n,
//
// (r = n gives x_w+1 exactly), so the wall is continuous and its velocity is consistent with its
// positions (no impulse from a velocity that the positions do not follow).
//
// What the FEM gets (both schemes). The particles receive, in velocity Verlet, the impulse
// dt/2 F(T_w) + dt F(t_1) + ... + dt F(t_n-1) + dt/2 F(T_w+1) from the forces the wall exerts
// (the two half kicks around each force evaluation); the coupled wall receives minus that. The
// observer sums the wall's contact forces with exactly these weights (after_forces(), which dem
// also calls once after setup() for t_0), mapped per contact onto the face's nodes with the FEM's
// shape functions at the contact point (coupling/load_accumulator.h), in fixed point
// (coupling/fixed_point.h): J_a = impulse on node a over the window, F_a = J_a / (n dt) the
// window-averaged load. Applied by the FEM as a constant load over one step of n dt, it carries
// exactly the impulse J_a. The force evaluation at a window boundary counts half in each window.
//
// Explicit staggered scheme (default; the conventional serial staggered procedure with
// subcycling: Felippa, Park & Farhat 2001, Comput. Methods Appl. Mech. Eng. 190: 3247-3270; the
// "Gauss Seidel Weak" coupled solver of Kratos' CoSimulationApplication, which couples its DEM
// and structural solvers; Project Chrono's vehicle co-simulation module, "explicit
// force-displacement co-simulation" of a deformable mesh with DEM terrain; preCICE's
// serial-explicit scheme, Bungartz et al. 2016, Comput. Fluids 141: 250-258). At T_w:
//
//   1. the DEM closes window w-1: H_w-1 = J_w-1 / (n dt)                   (all ranks, exact sums)
//   2. the FEM advances T_w -> T_w+1 with the predicted load L_w:
//        constant predictor (default): L_w = H_w-1, the last window's load    (L_0 = 0)
//        linear predictor (option):    L_w = 2 H_w-1 - H_w-2
//   3. the DEM subcycles n steps towards the new surface x_w+1, accumulating J_w
//
// Momentum: with the constant predictor the FEM receives in its step over [T_w, T_w+1] the
// impulse J_w-1 the particles transferred over [T_w-1, T_w]: one window late, but every impulse
// exactly once. After window w's hand-over the FEM has received sum_{k<=w} J_k. The linear
// predictor's weights (2, -1) also sum to 1, so sum_w L_w T telescopes to sum_w J_w + (J_last -
// J_before-last): exact whenever the load has stopped changing (e.g. nothing touches the
// surface), and off by at most one window's impulse change in between (tests/coupling).
// Energy: the lag makes the work of the load on the FEM (L_w . du_w) differ from the work of the
// contact forces on the wall (H_w . du_w). With the constant predictor the error is first order
// in dt_FEM and positive (energy is gained at every impact); the linear predictor makes it second
// order. The measured drift (README) is about 3 (dt_FEM / t_c) / mu per impact for the constant
// predictor, t_c the contact time and mu the part's effective mass over the particle's.
//
// Iterated scheme (option; block Gauss-Seidel fixed point per window, Kuettler & Wall 2008; Kratos
// "Gauss Seidel Strong" with its Aitken accelerator; preCICE serial-implicit with Aitken).
// At T_w the DEM state (a copy of the solver: dem/solver.h) and the FEM state (save_state) are
// kept, and for i = 0, 1, ...:
//
//   FEM: restore, advance T_w -> T_w+1 with F_i + c_w-1          -> surface x_w+1(i)
//   DEM: a scratch copy of the solver runs the n steps towards it -> H(F_i), window load
//   r_i = H(F_i) - F_i;  stop when |r_i| <= rtol |H(F_i)| + atol;  else F_i+1 = Aitken(F_i, r_i)
//
// with F_0 the predictor (as in the explicit scheme). The solver itself then runs the window
// towards the accepted surface (reproducing the accepted iteration bitwise, replay_difference = 0,
// unless other observers change the DEM state: they are not run in the iterations), so every other
// observer sees each step once. The impulse defect of the accepted iterate, c_w = J_w / (n dt) -
// F_acc, is added to the next window's load, so momentum is conserved exactly as in the explicit
// scheme (up to the last window's pending c_w). Cost: (iterations + 1) DEM windows and iterations
// FEM steps per window.
//
// Rank independence: the surface and the FEM state are replicated and computed the same way on
// every rank; the loads are exact integer sums (each contact mapped once, by the rank owning the
// particle); the norms and the Aitken factor are computed from replicated vectors. So particle
// states and FEM loads are bitwise the same at any rank count and decomposition.
#include "coupling/aitken.h"
#include "coupling/coupling_output.h"
#include "coupling/coupling_parameters.h"
#include "coupling/fem_part.h"
#include "coupling/fixed_point.h"
#include "coupling/load_accumulator.h"
#include "coupling/rigid_fit.h"
#include "coupling/surface_wall.h"

#include "dem/output.h"
#include "dem/solver.h"
#include "dem/step_observer.h"

#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace tuberflow::coupling
{
class CouplingObserver final : public dem::StepObserver
{
public:
  /// `fem` (its time step must be params.ratio x the DEM time step) and `params` (validated)
  /// must outlive the observer.
  CouplingObserver(FemPart& fem, const CouplingParameters& params);
  ~CouplingObserver() override;

  /// After setup(), for a solver whose state was imported (no force evaluation in setup(), so the
  /// coupling has not started): the start-up checks (no particle touching the surface unless
  /// `overlap at start = allow`; the explicit scheme) before anything is written. Throws
  /// std::invalid_argument. Otherwise they run in the first step. No-op once started.
  void check_imported_start(const dem::DemSolver& solver);

  /// The triangulated FEM surface: make the solver's coupled wall from it (make_coupled_wall).
  const SurfaceTriangles& triangles() const { return tri_; }

  /// Before solver.setup(): drives `solver.walls()[wall]` (made by make_coupled_wall from
  /// triangles()), puts it at the FEM's initial surface and adds this observer to the solver.
  void attach(dem::DemSolver& solver, std::size_t wall);

  /// Checkpoint of the coupling at the end of a step (any step: a window is open from the
  /// first force evaluation on), appended to `tables` on every rank (coupling_checkpoint.cc):
  /// "coupling_state" (checkpoint_name + "_state"), replicated, written by rank 0 (the window's start step, the surface at
  /// its ends and the wall's vertices now, the loads, predictor and carry, the cumulative
  /// impulses, the open and the last window's records, the summary), and
  /// "coupling_window_sums", each rank's part of the open window's exact sums. Together with
  /// the FEM part's checkpoint (FemPart::write_checkpoint, at the window's end T_w+1) it is what
  /// a continuation needs beyond the DEM checkpoint of `solver`.
  void save_state(const dem::DemSolver& solver, std::vector<dem::CheckpointTable>& tables) const;
  /// On `run --restart`, instead of attach() (before solver.setup()): `solver` has read the DEM
  /// checkpoint `checkpoint`, whose coupling tables this reads; then the FEM part reads its
  /// checkpoint `fem_checkpoint` (FemPart::read_checkpoint). Puts wall `wall` where the stopped
  /// run had it and adds this observer; the continued run is the uninterrupted one bitwise, at
  /// any rank count. Throws std::invalid_argument (naming what does not match) if the checkpoint
  /// lacks the tables or belongs to another surface, ratio, time step or FEM state.
  void resume(dem::DemSolver& solver, std::size_t wall, const std::string& checkpoint,
              const std::string& fem_checkpoint);

  void before_wall_update(dem::DemSolver& solver, double t_new) override;
  void after_forces(dem::DemSolver& solver) override;

  /// Prefix of its checkpoint tables (NAME_state, NAME_window_sums): one per coupled part.
  std::string checkpoint_name = "coupling";
  /// Names the part in the errors of its FEM steps ("coupled part 'b3' (wall blade_3): ..."),
  /// empty: no prefix.
  std::string part_label;
  /// Called (on every rank) when a window is complete, e.g. with SeriesWriter::add. It runs inside
  /// after_forces() of the window's last step (particle velocities half a step behind).
  std::function<void(const WindowRecord&)> on_window;
  /// Fill WindowRecord::fem_kinetic / fem_strain (costs FemPart::energies() once per window:
  /// for a full model two sparse products, a third of a direct belt window) ...
  bool record_energies = false;
  /// ... or, when set, at the windows ending at a time t [s] for which it returns true (the
  /// rows of the coupling series); collective: the same answer on every rank.
  std::function<bool(double t)> energies_due;

  long long windows() const { return completed_; }
  const WindowRecord& last_window() const { return record_; }
  const CouplingSummary& summary() const { return summary_; }
  /// The load of the last completed window, per node and component [N].
  const std::vector<double>& window_load() const { return window_load_; }
  /// Impulse not yet handed to the FEM (explicit: the last window's; iterated: its defect) [N s].
  std::array<double, 3> pending_impulse() const;

private:
  class ScratchObserver;
  using clock = std::chrono::steady_clock;
  /// FEM and DEM clocks (sums of different steps) may differ by round-off, never by this
  /// fraction of a window [-].
  static constexpr double time_tolerance = 1e-3;
  /// A number for a message (6 significant digits).
  static std::string num(double v);

  /// resume(): the coupling_state table (checked against the case) into the observer, and the
  /// wall's vertices and vertex velocities at the checkpoint.
  void read_state_table(const std::string& checkpoint, std::vector<dem::Vec3>& vertices,
                        std::vector<dem::Vec3>& vertex_velocities);
  /// resume(): the open window's sums of all ranks, onto rank 0.
  void read_window_sums(const std::string& checkpoint);
  /// attach() and resume(): the wall is the FEM surface, the time steps agree.
  void check_wall_and_steps(dem::DemSolver& solver, std::size_t wall) const;
  void start(dem::DemSolver& solver);
  struct Touching
  {
    long long count = 0;                                      ///< particles (or contacts)
    long long min_id = std::numeric_limits<long long>::max(); ///< the smallest global id
  };
  /// Owned particles touching the coupled surface now (geometric test, no force evaluation).
  Touching count_touching(const dem::DemSolver& solver) const;
  /// Throws std::invalid_argument if any rank has touching particles (collective), naming one.
  void check_clear_of_surface(const dem::DemSolver& solver, const Touching& local) const;
  long long attach_step_ = 0; ///< the solver's step count at attach()
  bool start_checked_ = false; ///< check_imported_start() passed
  /// begin_window() for a window that opened at step step0, time t0 (an imported state's first
  /// window opens at t_0 but begins in the first step's before_wall_update()).
  void begin_window_at(dem::DemSolver& solver, std::int64_t step0, double t0);
  void begin_window(dem::DemSolver& solver);
  void finish_window(dem::DemSolver& solver);
  void iterate_window(dem::DemSolver& solver);
  /// Runs the window on a scratch copy of `solver` towards x1_; returns its load in `load`.
  void run_trial(dem::DemSolver& solver, std::vector<double>& load);
  /// FEM step with `load` from the current FEM state; sets x1_, vel_, max_deflection_next_.
  void advance_fem(const std::vector<double>& load);
  /// Puts the solver's wall at the surface of its step in the window (and states how far it
  /// moved: Wall::add_vertex_step_bound).
  void set_surface(dem::DemSolver& solver);
  /// dx_ and step_bound_ from x0_ and x1_.
  void update_motion();
  void map(dem::DemSolver& solver, LoadAccumulator& acc, int weight);
  /// Sums `acc` over ranks; window-averaged nodal load [N] and the wall's window impulse [N s].
  void reduce(const LoadAccumulator& acc, std::vector<double>& load,
              std::array<double, 3>& wall_impulse, long long& contacts);

  FemPart& fem_;
  CouplingParameters params_;
  const FemSurface& surface_;
  SurfaceTriangles tri_;
  LoadAccumulator acc_;       ///< the window being run by the solver
  LoadAccumulator acc_trial_; ///< iterated: the window run by the scratch copy
  FixedSum fixed_sum_;
  AitkenRelaxation aitken_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::size_t wall_ = 0;
  long long n_ = 1;
  double dt_ = 0;
  long long step0_ = 0; ///< DEM step count at the current window's start
  bool started_ = false;
  long long completed_ = 0; ///< windows completed

  std::vector<dem::Vec3> X_, x0_, x1_, vel_;
  std::vector<dem::Vec3> dx_; ///< x1_ - x0_: the window's motion of each surface node [m]
  /// vel_ is constant over a window: it is copied into a solver's mesh once per change (version
  /// counted in advance_fem), not every DEM step; which mesh got which version.
  long long vel_version_ = 0, vel_version_applied_ = -1;
  const dem::MeshGeometry* vel_applied_to_ = nullptr;
  std::vector<double> u_, v_;
  std::vector<fixed128> reduce_buffer_;
  std::vector<double> window_load_;   ///< H of the last completed window [N]
  std::vector<double> previous_load_; ///< H of the window before [N]
  std::vector<double> next_load_;     ///< the predictor: what the FEM gets next (explicit), first
                                      ///< iterate (iterated) [N]
  std::vector<double> F_, H_, r_, trial_;
  std::vector<double> accepted_;   ///< iterated: the accepted iterate of the current window
  std::vector<double> carry_;      ///< iterated: impulse defect of the last window / (n dt) [N]
  std::array<double, 3> handed_{}; ///< cumulative impulse handed to the FEM [N s]
  std::array<double, 3> on_particles_{}; ///< cumulative impulse the wall gave the particles [N s]
  double max_deflection_next_ = 0, max_deformation_next_ = 0;
  double step_bound_ = 0; ///< bound of a vertex's displacement per DEM step in the window [m]

  std::unique_ptr<RigidFit> rigid_fit_; ///< of the reference surface X_ (max_deformation)
  std::unique_ptr<dem::DemSolver> scratch_;
  std::unique_ptr<ScratchObserver> scratch_observer_;

  WindowRecord record_, current_;
  CouplingSummary summary_;
  clock::time_point window_start_;
};
} // namespace tuberflow::coupling
