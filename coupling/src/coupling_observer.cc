#include "coupling/coupling_observer.h"
#include "coupling/rigid_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace tuberflow::coupling
{
namespace
{
/// Units of the nodal sums: 2^-(force bits + shape bits) N.
constexpr int nodal_bits = force_fraction_bits + shape_fraction_bits;
double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double norm(const std::vector<double>& a)
{
  double s = 0;
  for (double x : a)
    s += x * x;
  return std::sqrt(s);
}
} // namespace

std::string CouplingObserver::num(double v)
{
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// Runs on the scratch copy of the solver (iterated scheme): the same surface and mapping as the
/// solver's own window, into acc_trial_.
class CouplingObserver::ScratchObserver final : public dem::StepObserver
{
public:
  explicit ScratchObserver(CouplingObserver& o) : o_(o) {}
  void before_wall_update(dem::DemSolver& s, double) override { o_.set_surface(s); }
  void after_forces(dem::DemSolver& s) override
  {
    o_.map(s, o_.acc_trial_, s.step_count() - o_.step0_ < o_.n_ ? 2 : 1);
  }

private:
  CouplingObserver& o_;
};

CouplingObserver::CouplingObserver(FemPart& fem, const CouplingParameters& p)
    : fem_(fem), params_(p), surface_(fem.surface()), tri_(triangulate(surface_)),
      acc_(surface_, tri_), acc_trial_(surface_, tri_), aitken_(p.aitken_initial_factor),
      n_(p.ratio)
{
  if (n_ < 1)
    throw std::invalid_argument(coupling_section + "/ratio = " + std::to_string(n_) +
                                " is outside the allowed range [1, " +
                                std::to_string(CouplingParameters::max_ratio) + "]");
  const std::size_t N = surface_.n_nodes();
  X_.resize(N);
  for (std::size_t k = 0; k < N; ++k)
    X_[k] = {surface_.reference[k][0], surface_.reference[k][1], surface_.reference[k][2]};
  x0_ = x1_ = vel_ = dx_ = X_;
  rigid_fit_ = std::make_unique<RigidFit>(X_);
  reduce_buffer_.assign(3 * N + 4, 0);
  for (auto* v :
       {&window_load_, &previous_load_, &next_load_, &F_, &H_, &r_, &trial_, &accepted_, &carry_})
    v->assign(3 * N, 0.0);
}

CouplingObserver::~CouplingObserver() = default;

void CouplingObserver::check_wall_and_steps(dem::DemSolver& solver, std::size_t wall) const
{
  const dem::Wall& w = solver.walls().at(wall);
  if (!w.is_mesh() || w.mesh().vertices.size() != X_.size() ||
      w.mesh().triangles != tri_.mesh.triangles)
    throw std::logic_error("CouplingObserver: wall '" + w.name() +
                           "' is not the FEM surface (make it with make_coupled_wall)");
  const double T = static_cast<double>(n_) * solver.parameters().time_step;
  if (std::abs(fem_.time_step() - T) > 1e-12 * T)
    throw std::invalid_argument(coupling_section + "/ratio = " + std::to_string(n_) +
                                ": the FEM time step " + num(fem_.time_step()) +
                                " s must be ratio x the DEM time step = " + num(T) + " s");
}

void CouplingObserver::attach(dem::DemSolver& solver, std::size_t wall)
{
  check_wall_and_steps(solver, wall);
  dem::Wall& w = solver.walls()[wall];
  dt_ = solver.parameters().time_step;
  const double T = static_cast<double>(n_) * dt_;
  if (std::abs(fem_.time() - solver.time()) > time_tolerance * T)
    throw std::invalid_argument("the FEM part starts at t = " + num(fem_.time()) +
                                " s, the DEM at " + num(solver.time()) + " s");
  comm_ = solver.comm();
  wall_ = wall;
  attach_step_ = solver.step_count();
  w.record_mesh_hits = true;
  fem_.surface_state(u_, v_);
  for (std::size_t k = 0; k < X_.size(); ++k)
  {
    x1_[k] = X_[k] + dem::Vec3{u_[3 * k], u_[3 * k + 1], u_[3 * k + 2]};
    vel_[k] = {v_[3 * k], v_[3 * k + 1], v_[3 * k + 2]};
  }
  w.set_vertices(x1_, vel_);
  solver.add_observer(*this);
}

void CouplingObserver::check_imported_start(const dem::DemSolver& solver)
{
  if (started_ || start_checked_)
    return;
  if (params_.scheme != Scheme::explicit_staggered)
    throw std::invalid_argument(
        coupling_section + "/scheme = iterated needs a force evaluation at the start, and an "
        "imported state (a machine's, e.g. the separator's agglomerate) has none: use explicit");
  check_clear_of_surface(solver, count_touching(solver));
  start_checked_ = true;
}

void CouplingObserver::before_wall_update(dem::DemSolver& solver, double)
{
  if (!started_)
  {
    // An imported state (a machine continuing another run's state, e.g. the separator's
    // agglomerate) keeps its file's forces: setup() evaluates none, and the coupling starts here,
    // at t_0. The window's t_0 evaluation would have had no coupled contacts (the start-up
    // check), so the window's sums are the same as from an evaluation.
    if (solver.step_count() != attach_step_ + 1) // the first step, counted already
      throw std::logic_error(
          "CouplingObserver: the coupling starts with the force evaluation of DemSolver::setup() "
          "or the first step after it (attach, or resume on a restart, before setup())");
    check_imported_start(solver); // done already if the caller checked after setup()
    started_ = true;
    begin_window_at(solver, attach_step_, solver.time() - dt_);
  }
  set_surface(solver);
}

CouplingObserver::Touching CouplingObserver::count_touching(const dem::DemSolver& solver) const
{
  // The surface's box test, then the exact closest point per triangle (MeshGeometry::touches).
  const dem::MeshGeometry& m = solver.walls()[wall_].mesh();
  const dem::ParticleStore& p = solver.particles();
  dem::Vec3 lo, hi;
  m.bounds(lo, hi);
  Touching n;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (m.touches(p.x[i], p.radius[i], lo, hi))
    {
      ++n.count;
      n.min_id = std::min<long long>(n.min_id, p.gid[i]);
    }
  return n;
}

void CouplingObserver::after_forces(dem::DemSolver& solver)
{
  if (!started_)
  {
    start(solver);
    return;
  }
  if (solver.step_count() - step0_ < n_)
  {
    map(solver, acc_, 2);
    return;
  }
  map(solver, acc_, 1); // the window's last force evaluation: half of it belongs to the next window
  finish_window(solver);
  begin_window(solver);
}

void CouplingObserver::start(dem::DemSolver& solver)
{
  // Start-up check: no particle may touch the FEM surface at t_0 (the first force evaluation).
  const auto& hits = solver.walls()[wall_].mesh_hits;
  long long id = std::numeric_limits<long long>::max();
  for (const auto& h : hits)
    id = std::min<long long>(id, solver.particles().gid[h.particle]);
  check_clear_of_surface(solver, {static_cast<long long>(hits.size()), id});
  started_ = true;
  begin_window(solver);
}

void CouplingObserver::check_clear_of_surface(const dem::DemSolver& solver,
                                              const Touching& local) const
{
  if (params_.allow_start_overlap)
    return;
  long long n_global = 0, id_global = 0;
  MPI_Allreduce(&local.count, &n_global, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  MPI_Allreduce(&local.min_id, &id_global, 1, MPI_LONG_LONG, MPI_MIN, comm_);
  if (n_global > 0)
    throw std::invalid_argument(coupling_section + "/mesh wall = '" + solver.walls()[wall_].name() +
                                "': " + std::to_string(n_global) +
                                " particle contacts overlap the FEM surface at the start (e.g. "
                                "particle id " + std::to_string(id_global) + "); place the "
                                "particles clear of the part (or set " + coupling_section +
                                "/overlap at start = allow)");
}

void CouplingObserver::begin_window(dem::DemSolver& solver)
{
  begin_window_at(solver, solver.step_count(), solver.time());
}

void CouplingObserver::begin_window_at(dem::DemSolver& solver, std::int64_t step0, double t0)
{
  window_start_ = clock::now();
  current_ = WindowRecord{};
  current_.window = completed_;
  acc_.clear();
  map(solver, acc_, 1); // the window's first force evaluation (the previous window's last)
  step0_ = step0;
  const double T = static_cast<double>(n_) * dt_;
  if (std::abs(fem_.time() - t0) > time_tolerance * T)
    throw std::logic_error("CouplingObserver: FEM time " + num(fem_.time()) + " s and DEM time " +
                           num(t0) + " s differ at a window start");
  x0_ = x1_;
  if (params_.scheme == Scheme::explicit_staggered)
  {
    advance_fem(next_load_); // the predicted load (zero before the first window)
    for (std::size_t k = 0; k < next_load_.size(); ++k)
      handed_[k % 3] += next_load_[k] * T;
  }
  else
    iterate_window(solver);
}

void CouplingObserver::iterate_window(dem::DemSolver& solver)
{
  const double T = static_cast<double>(n_) * dt_;
  fem_.save_state();
  F_ = next_load_; // the predictor (zero before the first window)
  aitken_.reset();
  double ratio = 0;
  for (int it = 1; it <= params_.max_iterations; ++it)
  {
    if (it > 1)
      fem_.restore_state();
    for (std::size_t k = 0; k < F_.size(); ++k)
      trial_[k] = F_[k] + carry_[k];
    advance_fem(trial_);
    run_trial(solver, H_);
    for (std::size_t k = 0; k < F_.size(); ++k)
      r_[k] = H_[k] - F_[k];
    const double r = norm(r_), h = norm(H_);
    ratio = h > 0 ? r / h : r;
    current_.coupling_iterations = it;
    if (r <= params_.relative_tolerance * h + params_.absolute_tolerance)
    {
      accepted_ = F_;
      for (std::size_t k = 0; k < trial_.size(); ++k)
        handed_[k % 3] += trial_[k] * T;
      return;
    }
    aitken_.update(F_, r_);
  }
  throw std::runtime_error(
      "coupling window " + std::to_string(completed_) + " at t = " + num(solver.time()) +
      " s: the iterated scheme did not converge in " + coupling_section +
      "/max iterations = " + std::to_string(params_.max_iterations) +
      " (last |H(F) - F| / |H(F)| = " + num(ratio) + "); raise it or " + coupling_section +
      "/relative tolerance, or lower " + coupling_section + "/ratio");
}

void CouplingObserver::run_trial(dem::DemSolver& solver, std::vector<double>& load)
{
  if (!scratch_)
  {
    scratch_ = std::make_unique<dem::DemSolver>(solver); // a copy has no observers (dem/solver.h)
    scratch_observer_ = std::make_unique<ScratchObserver>(*this);
    scratch_->add_observer(*scratch_observer_);
  }
  else
    *scratch_ = solver; // the saved window start; keeps the scratch's observer
  acc_trial_ = acc_;    // the window's first force evaluation, already mapped
  for (long long k = 0; k < n_; ++k)
    scratch_->step();
  std::array<double, 3> J{};
  long long contacts = 0;
  reduce(acc_trial_, load, J, contacts);
}

void CouplingObserver::advance_fem(const std::vector<double>& load)
{
  const auto t0 = clock::now();
  fem_.set_surface_forces(load);
  try
  {
    fem_.advance();
  }
  catch (const std::runtime_error& e)
  {
    if (part_label.empty())
      throw;
    throw std::runtime_error(part_label + ": " + e.what());
  }
  fem_.surface_displacement(u_);
  current_.fem_seconds += seconds_since(t0);
  current_.fem_iterations += fem_.statistics().iterations;
  const auto t1 = clock::now();
  const double T = static_cast<double>(n_) * dt_;
  double d2 = 0;
  for (std::size_t k = 0; k < X_.size(); ++k)
  {
    const dem::Vec3 u{u_[3 * k], u_[3 * k + 1], u_[3 * k + 2]};
    d2 = std::max(d2, norm2(u));
    x1_[k] = X_[k] + u;
  }
  update_motion();
  for (std::size_t k = 0; k < X_.size(); ++k)
    vel_[k] = (1.0 / T) * dx_[k];
  ++vel_version_;
  max_deflection_next_ = std::sqrt(d2);
  max_deformation_next_ = rigid_fit_->max_deviation(x1_);
  current_.exchange_seconds += seconds_since(t1);
}

void CouplingObserver::update_motion()
{
  // Every vertex moves (x1 - x0) / n per DEM step of the window; x0 + (r/n)(x1 - x0) is rounded
  // to within 2 eps (|x0| + |x1 - x0|) per component, so a step's displacement differs from
  // |x1 - x0| / n by less than 8 eps max(|x0| + |x1|) (a margin of ~1e-15 m per step).
  double s2 = 0, a2 = 0, b2 = 0;
  for (std::size_t k = 0; k < X_.size(); ++k)
  {
    dx_[k] = x1_[k] - x0_[k];
    s2 = std::max(s2, norm2(dx_[k]));
    a2 = std::max(a2, norm2(x0_[k]));
    b2 = std::max(b2, norm2(x1_[k]));
  }
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const double size = std::sqrt(a2) + std::sqrt(b2); // >= max_k |x0_k| + |x1_k|
  step_bound_ = std::sqrt(s2) / static_cast<double>(n_) + 8 * eps * size;
}

void CouplingObserver::set_surface(dem::DemSolver& solver)
{
  const auto t0 = clock::now();
  dem::Wall& w = solver.walls()[wall_];
  w.add_vertex_step_bound(step_bound_); // instead of a scan of every vertex for the rebuild test
  dem::MeshGeometry& m = w.mesh();
  const long long r = solver.step_count() - step0_;
  if (r >= n_)
    m.vertices = x1_;
  else
  {
    const double theta = static_cast<double>(r) / static_cast<double>(n_);
    for (std::size_t k = 0; k < X_.size(); ++k)
      m.vertices[k] = x0_[k] + theta * dx_[k];
  }
  // Every trial of the iterated scheme follows an advance_fem(), so a scratch solver reassigned
  // from the real one (with older velocities) always sees a new version.
  if (&m != vel_applied_to_ || vel_version_ != vel_version_applied_)
  {
    m.vertex_velocities = vel_;
    vel_applied_to_ = &m, vel_version_applied_ = vel_version_;
  }
  current_.exchange_seconds += seconds_since(t0);
}

void CouplingObserver::map(dem::DemSolver& solver, LoadAccumulator& acc, int weight)
{
  const auto t0 = clock::now();
  acc.add(solver.walls()[wall_].mesh_hits, weight);
  current_.map_seconds += seconds_since(t0);
}

void CouplingObserver::reduce(const LoadAccumulator& acc, std::vector<double>& load,
                              std::array<double, 3>& wall_impulse, long long& contacts)
{
  const auto t0 = clock::now();
  const std::size_t n3 = acc.nodal().size();
  std::copy(acc.nodal().begin(), acc.nodal().end(), reduce_buffer_.begin());
  for (int d = 0; d < 3; ++d)
    reduce_buffer_[n3 + d] = acc.total()[d];
  reduce_buffer_[n3 + 3] = acc.contacts();
  fixed_sum_.allreduce_sparse(reduce_buffer_, comm_); // only the loaded faces' nodes are nonzero
  // F_a = A_a 2^-80 / (2 n) (coupling/load_accumulator.h); J_wall = sum w F_fix 2^-40 dt / 2.
  const double per_window = 1.0 / (2.0 * static_cast<double>(n_));
  for (std::size_t k = 0; k < n3; ++k)
    load[k] = fixed_to_double(reduce_buffer_[k], nodal_bits) * per_window;
  for (int d = 0; d < 3; ++d)
    wall_impulse[d] = fixed_to_double(reduce_buffer_[n3 + d], force_fraction_bits) * (0.5 * dt_);
  contacts = static_cast<long long>(reduce_buffer_[n3 + 3]);
  current_.exchange_seconds += seconds_since(t0);
}

void CouplingObserver::finish_window(dem::DemSolver& solver)
{
  std::array<double, 3> J{};
  long long weighted =
      0; // sum of weight x contacts, weights 1, 2, ..., 2, 1: 2 n per contact present throughout
  reduce(acc_, window_load_, J, weighted);
  current_.contacts = static_cast<double>(weighted) / (2.0 * static_cast<double>(n_));
  for (int d = 0; d < 3; ++d)
    on_particles_[d] -= J[d];
  // The predictor for the next window from H_w (window_load_) and H_w-1 (previous_load_).
  const bool linear = params_.predictor == Predictor::linear;
  for (std::size_t k = 0; k < window_load_.size(); ++k)
  {
    next_load_[k] = linear ? 2 * window_load_[k] - previous_load_[k] : window_load_[k];
    previous_load_[k] = window_load_[k];
  }
  if (params_.scheme == Scheme::iterated)
  {
    double diff = 0;
    for (std::size_t k = 0; k < window_load_.size(); ++k)
    {
      carry_[k] = window_load_[k] - accepted_[k]; // the accepted iterate's impulse defect
      diff = std::max(diff, std::abs(window_load_[k] - H_[k]));
    }
    current_.replay_difference = diff;
  }
  current_.time = solver.time();
  current_.fem_force = {};
  for (std::size_t k = 0; k < window_load_.size(); ++k)
    current_.fem_force[k % 3] += window_load_[k];
  current_.impulse_to_fem = handed_;
  current_.impulse_on_particles = on_particles_;
  current_.max_deflection = max_deflection_next_;
  current_.max_deformation = max_deformation_next_;
  if (energies_due ? energies_due(solver.time()) : record_energies)
  {
    const auto t0 = clock::now();
    const FemEnergies e = fem_.energies(); // FEM work (two matrix products for a full model)
    current_.fem_kinetic = e.kinetic, current_.fem_strain = e.strain;
    current_.fem_seconds += seconds_since(t0);
  }
  current_.dem_seconds = seconds_since(window_start_) - current_.fem_seconds -
                         current_.map_seconds - current_.exchange_seconds;
  record_ = current_;
  ++completed_;
  summary_.add(record_);
  if (on_window)
    on_window(record_);
}

std::array<double, 3> CouplingObserver::pending_impulse() const
{
  return {-on_particles_[0] - handed_[0], -on_particles_[1] - handed_[1],
          -on_particles_[2] - handed_[2]};
}
} // namespace tuberflow::coupling
