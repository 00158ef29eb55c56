// The FEM part, time-stepped by fem::TimeIntegratorT (or a static solve per step for
// Time/Scheme = static), over one of three models (Coupled part/Solver):
//   direct    - fem::ReplicatedElasticSolver, the whole mesh on every rank;
//   iterative - fem::ElasticSolver, the distributed mesh (CG + AMG);
//   modal     - fem::ModalModel, reduced coordinates z over a replicated full model (u = T z).
// One template for the three; they differ in where the mesh lives (so how values are read and
// summed) and, for the modal model, in the map between the model's unknowns and the dofs.
#include "fem_part_backends.h"

#include "fem_dirichlet.h"
#include "fem_part_setup.h"
#include "fem_surface_builder.h"

#include "fem/elastic_solver.h"
#include "fem/modal_model.h"
#include "fem/output_writer.h"
#include "fem/replicated_solver.h"
#include "fem/time_integrator.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <Eigen/Core>

#include <filesystem>
#include <type_traits>

namespace tuberflow::coupling::fem_side
{
using namespace dealii;

namespace
{
template <class Solver>
constexpr bool is_modal = std::is_same_v<Solver, fem::ModalModel>;
/// The mesh is on every rank (direct and modal): no communication, rank-independent results.
template <class Solver>
constexpr bool is_replicated = std::is_same_v<Solver, fem::ReplicatedElasticSolver> || is_modal<Solver>;

template <class Solver>
class IntegratedFemPart final : public FemPart
{
public:
  IntegratedFemPart(PartSetup setup, MPI_Comm comm);

  const FemSurface& surface() const override { return surface_.surface; }
  double time() const override { return state_.time; }
  double time_step() const override { return dt_; }
  void surface_state(std::vector<double>& u, std::vector<double>& v) const override;
  void surface_displacement(std::vector<double>& u) const override;
  void set_surface_forces(const std::vector<double>& f) override;
  void advance() override;
  void save_state() override;
  void restore_state() override;
  FemEnergies energies() const override;
  std::array<double, 3> support_reaction() const override;
  FemStepStatistics statistics() const override
  {
    FemStepStatistics s = statistics_;
    if constexpr (std::is_same_v<Solver, fem::ReplicatedElasticSolver>)
      s.factorisations = solver_->factorisation_statistics().count;
    return s;
  }
  void write_output() override;
  void write_checkpoint(const std::string& file) const override;
  void read_checkpoint(const std::string& file) override;

private:
  using Vector = typename Solver::vector_type;
  /// Vectors over the dofs of the mesh (the model's own vectors except for the modal model).
  using FullVector = std::conditional_t<is_modal<Solver>, dealii::Vector<double>, Vector>;
  using State = fem::DynamicStateT<Vector>;
  using Tria = std::conditional_t<is_replicated<Solver>, Triangulation<3>,
                                  parallel::distributed::Triangulation<3>>;
  /// Everything save_state() keeps.
  struct Snapshot
  {
    State state, previous;
    std::vector<double> step_surface_forces;
    bool has_previous = false;
    std::vector<double> surface_forces;
    FemStepStatistics statistics;
    fem::ReplicatedElasticSolver::TangentState tangent;
    dealii::Vector<double> linearisation_point; ///< Dynamics = linearised (direct solver)
    unsigned long long linearisation_version = 0;
  };

  void create_solver();
  void set_initial_state();
  void set_initial_motion();
  /// The model of the dofs: the replicated full model under the modal one, else the solver.
  auto& dof_model() const
  {
    if constexpr (is_modal<Solver>)
      return *full_;
    else
      return *solver_;
  }
  /// x over the dofs (u = T z for the modal model).
  FullVector to_dofs(const Vector& x) const;
  /// Full-dof external load at t with the given surface forces (the support reaction).
  void dof_external_load(double t, const std::vector<double>& surface_forces, FullVector& f) const;
  void scatter_surface_forces(const std::vector<double>& forces, FullVector& f) const;
  /// A step whose Newton failed, again in 2, 4, ... substeps; returns the Newton iterations.
  unsigned int advance_in_substeps(const Vector& f_n, const Vector& f_np1, const std::string& first_error);
  static constexpr unsigned int max_substep_halvings = 4; ///< at most 16 substeps
  /// The values stay valid until the next call.
  /// part_scale: the part's own conditions scaled (load steps of a static start of a part
  /// whose clamp moves; the rigid motion itself is never scaled).
  const fem::DirichletValues& dirichlet_values(double t, double part_scale = 1.0) const;
  fem::DirichletValues nodal_dirichlet_values(const DirichletMaps& maps) const;
  /// The last maps and their nodal values: a clamp at rest (or a finished pre-stretch ramp) gives
  /// the same maps every step, and evaluating them at every Dirichlet node was a tenth of the
  /// modal step.
  mutable DirichletMaps cached_maps_;
  mutable fem::DirichletValues cached_values_;
  mutable bool has_cached_values_ = false;
  /// f(t) = f_gravity + r(t) f_traction (0 for t > 0 after Time/Release loads) + surface load.
  void external_load(double t, Vector& f) const;
  /// Values of `x` at the surface dofs, identical on every rank.
  std::vector<double> surface_values(const Vector& x) const;
  void apply_surface_forces();
  std::vector<double> to_global(const Vector& x) const;
  void from_global(const std::vector<double>& values, Vector& x) const;
  double sum(double local) const;
  MPI_Comm mesh_comm() const { return is_replicated<Solver> ? MPI_COMM_SELF : comm_; }
  State make_state() const;
  /// Dynamics = linearised: a new expansion point at u_n once u_n is farther than Coupled
  /// part/Relinearisation distance from the last one (max norm over the dofs).
  void relinearise_if_moved();
  Snapshot snapshot() const;
  void restore(const Snapshot& s);
  std::string kind() const;

  PartSetup setup_;
  MPI_Comm comm_;
  double dt_;
  std::unique_ptr<Tria> triangulation_;
  std::unique_ptr<fem::ReplicatedElasticSolver> full_; ///< under the modal model only
  std::unique_ptr<Solver> solver_;
  /// Modal: the rows of T at the surface dofs, row-major (Eigen's vectorised products: the
  /// surface state and the load projection are the modal step's largest costs).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> surface_rows_;
  std::unique_ptr<fem::TimeIntegratorT<Solver>> integrator_; ///< null for the static scheme
  SurfaceDofs surface_;
  std::array<std::vector<types::global_dof_index>, 3> reaction_dofs_; ///< owned, per component
  Vector f_gravity_, f_traction_, f_surface_; ///< the model's load vectors
  FullVector dof_gravity_, dof_traction_;     ///< the same over the dofs (for the reaction)
  std::vector<double> surface_forces_;
  State state_, previous_; ///< previous_: t_n of the last step (alpha-level reaction)
  /// The surface forces of the last step (the load it balanced, for the reaction).
  std::vector<double> step_surface_forces_;
  bool has_previous_ = false;
  Snapshot saved_;
  bool has_saved_ = false;
  FemStepStatistics statistics_;
  std::unique_ptr<fem::OutputWriter> writer_;
};

template <class Solver>
IntegratedFemPart<Solver>::IntegratedFemPart(PartSetup setup, const MPI_Comm comm)
  : setup_(std::move(setup)), comm_(comm), dt_(setup_.parameters.time.time_step)
{
  if constexpr (is_replicated<Solver>)
    triangulation_ = std::make_unique<Tria>();
  else
    triangulation_ = std::make_unique<Tria>(comm);
  fem::create_part_mesh(setup_.parameters.geometry, *triangulation_);
  validate_against_mesh(setup_, *triangulation_);
  create_solver();
  const auto& model = dof_model();
  surface_ = build_surface(model.dof_handler(), model.mapping(), setup_.options.coupled_boundary_ids,
                           mesh_comm());
  if constexpr (is_modal<Solver>)
  {
    const fem::ModalModel::Matrix rows = solver_->rows(surface_.dofs);
    surface_rows_.resize(rows.m(), rows.n());
    for (unsigned int r = 0; r < rows.m(); ++r)
      for (unsigned int c = 0; c < rows.n(); ++c)
        surface_rows_(r, c) = rows(r, c);
    statistics_.dofs = solver_->size();
  }
  else
    statistics_.dofs = model.dof_handler().n_dofs();

  // The dofs whose nodal balance gives the support reaction: the Dirichlet dofs; for the modal
  // model all dofs (support_reaction()).
  const IndexSet& owned = model.dof_handler().locally_owned_dofs();
  const std::set<types::boundary_id> ids = setup_.parameters.boundary.dirichlet_ids();
  for (unsigned int c = 0; c < 3; ++c)
  {
    ComponentMask mask(3, false);
    mask.set(c, true);
    const IndexSet dofs = is_modal<Solver> ? DoFTools::extract_dofs(model.dof_handler(), mask)
                                           : DoFTools::extract_boundary_dofs(model.dof_handler(),
                                                                             mask, ids);
    for (const auto i : dofs)
      if (owned.is_element(i))
        reaction_dofs_[c].push_back(i);
  }

  const fem::BoundaryParameters& bc = setup_.parameters.boundary;
  dof_gravity_ = model.make_vector();
  dof_traction_ = model.make_vector();
  model.assemble_load(bc.gravity, {}, Tensor<1, 3>(), dof_gravity_);
  model.assemble_load(Tensor<1, 3>(), bc.traction_ids, bc.traction, dof_traction_);
  if constexpr (is_modal<Solver>)
  {
    solver_->project(dof_gravity_, f_gravity_);
    solver_->project(dof_traction_, f_traction_);
  }
  else
  {
    f_gravity_ = dof_gravity_;
    f_traction_ = dof_traction_;
  }
  f_surface_ = solver_->make_vector();
  surface_forces_.assign(3 * surface_.surface.n_nodes(), 0.0);
  step_surface_forces_ = surface_forces_;
  state_ = make_state();
  previous_ = make_state();
  set_initial_state();
}

template <class Solver>
void IntegratedFemPart<Solver>::create_solver()
{
  const fem::CaseParameters& p = setup_.parameters;
  if constexpr (is_modal<Solver>)
  {
    full_ = std::make_unique<fem::ReplicatedElasticSolver>(*triangulation_, p.materials.materials,
                                                           p.degree, p.boundary.dirichlet_ids(),
                                                           p.materials.model, p.newton);
    full_->setup();
    solver_ = std::make_unique<Solver>(*full_, p.coupled.modes);
  }
  else
  {
    if constexpr (is_replicated<Solver>)
      solver_ = std::make_unique<Solver>(*triangulation_, p.materials.materials, p.degree,
                                         p.boundary.dirichlet_ids(), p.materials.model, p.newton);
    else
      solver_ = std::make_unique<Solver>(*triangulation_, p.materials.materials, p.degree, p.solver,
                                         p.boundary.dirichlet_ids(), p.materials.model, p.newton);
    solver_->setup();
  }
}

template <class Solver>
typename IntegratedFemPart<Solver>::State IntegratedFemPart<Solver>::make_state() const
{
  return State{solver_->make_vector(), solver_->make_vector(), solver_->make_vector(), 0.0};
}

template <class Solver>
void IntegratedFemPart<Solver>::set_initial_motion()
{
  // A moving clamp starts the part in the rigid motion of t = 0 (strain-free for neo-Hookean);
  // the modal model starts in the static response to the clamps' motion and velocity.
  const RigidMotion m = setup_.options.boundary_motion(0.0);
  if constexpr (is_modal<Solver>)
  {
    fem::DirichletValues u_D, v_D;
    for (const fem::DirichletDof& d : full_->dirichlet_dofs())
    {
      u_D.emplace_hint(u_D.end(), d.dof, rigid_displacement(m, d.X)[d.component]);
      v_D.emplace_hint(v_D.end(), d.dof, rigid_velocity(m, d.X)[d.component]);
    }
    for (const auto& [i, g] : solver_->reduced_dirichlet(u_D))
      state_.u[i] = g;
    for (const auto& [i, g] : solver_->reduced_dirichlet(v_D))
      state_.v[i] = g;
  }
  else
  {
    VectorTools::interpolate(solver_->mapping(), solver_->dof_handler(), RigidMotionField(m, false),
                             state_.u);
    VectorTools::interpolate(solver_->mapping(), solver_->dof_handler(), RigidMotionField(m, true),
                             state_.v);
  }
}

template <class Solver>
void IntegratedFemPart<Solver>::set_initial_state()
{
  if (setup_.options.boundary_motion)
    set_initial_motion();
  const fem::TimeParameters& tp = setup_.parameters.time;
  Vector f_0 = solver_->make_vector();
  external_load(0.0, f_0);
  if (tp.start_from_static || !setup_.dynamic())
  {
    // Static equilibrium at t = 0: under the loads of t = 0 for the static scheme, under the full
    // loads (ramp ignored, as `tuberflow fem`) for Time/Start from static solution.
    Vector f = f_0;
    if (setup_.dynamic())
    {
      f = f_gravity_;
      f.add(1.0, f_traction_);
    }
    const fem::DirichletValues& dirichlet = dirichlet_values(0.0);
    if (solver_->model() == fem::MaterialModel::linear)
      solver_->solve(0.0, 1.0, f, dirichlet, state_.u);
    else
    {
      const unsigned int n_load = setup_.parameters.newton.load_steps;
      for (unsigned int k = 1; k <= n_load; ++k)
      {
        double s = 0, s_load = 0;
        setup_.parameters.newton.load_factors(k, s, s_load);
        Vector f_k = f;
        f_k *= s_load;
        // A moving clamp keeps its rigid motion in every load step; only the part's own
        // conditions (a pre-stretch) are stepped.
        fem::DirichletValues d_k = setup_.options.boundary_motion ? dirichlet_values(0.0, s) : dirichlet;
        if (!setup_.options.boundary_motion)
          for (auto& [dof, value] : d_k)
            value *= s;
        solver_->solve_nonlinear(0.0, 0.0, 1.0, f_k, d_k, state_.u);
      }
    }
  }
  if constexpr (std::is_same_v<Solver, fem::ReplicatedElasticSolver>)
    if (setup_.parameters.coupled.linearised) // small motions about the static start
      solver_->linearise_about(state_.u);
  if (setup_.dynamic())
  {
    integrator_ = std::make_unique<fem::TimeIntegratorT<Solver>>(
      *solver_, setup_.coefficients(), tp.rayleigh_alpha, tp.rayleigh_beta, dt_);
    integrator_->initialize(state_, f_0);
  }
}

template <class Solver>
const fem::DirichletValues& IntegratedFemPart<Solver>::dirichlet_values(const double t,
                                                                         const double part_scale) const
{
  const fem::BoundaryParameters& bc = setup_.parameters.boundary;
  const DirichletMaps maps = setup_.options.boundary_motion
                               ? rigid_motion_maps(bc, setup_.options.boundary_motion(t), t, part_scale)
                               : part_dirichlet_maps(bc, t);
  const auto same = [](const DirichletMaps& a, const DirichletMaps& b) {
    if (a.size() != b.size())
      return false;
    for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j)
      if (i->first != j->first || i->second.G != j->second.G || i->second.h != j->second.h)
        return false;
    return true;
  };
  if (has_cached_values_ && same(maps, cached_maps_))
    return cached_values_; // the same maps give the same values, bit for bit
  cached_values_ = nodal_dirichlet_values(maps);
  cached_maps_ = maps;
  has_cached_values_ = true;
  return cached_values_;
}

template <class Solver>
fem::DirichletValues IntegratedFemPart<Solver>::nodal_dirichlet_values(const DirichletMaps& maps) const
{
  fem::DirichletValues values;
  if constexpr (is_replicated<Solver>)
  {
    for (const fem::DirichletDof& d : dof_model().dirichlet_dofs()) // ascending dofs
      values.emplace_hint(values.end(), d.dof, maps.at(d.boundary_id).at(d.X)[d.component]);
    if constexpr (is_modal<Solver>)
      return solver_->reduced_dirichlet(values);
  }
  else
  {
    // Descending ids: a dof on two Dirichlet boundaries takes the lower id's value, as in the
    // replicated model (interpolate_boundary_values overwrites).
    for (auto it = maps.rbegin(); it != maps.rend(); ++it)
      VectorTools::interpolate_boundary_values(solver_->mapping(), solver_->dof_handler(),
                                               it->first, AffineField(it->second), values);
  }
  return values;
}

template <class Solver>
void IntegratedFemPart<Solver>::external_load(const double t, Vector& f) const
{
  f = f_surface_;
  if (setup_.loads_released(t))
    return;
  f.add(1.0, f_gravity_);
  f.add(setup_.traction_factor(t), f_traction_);
}

template <class Solver>
void IntegratedFemPart<Solver>::dof_external_load(const double t,
                                                  const std::vector<double>& surface_forces,
                                                  FullVector& f) const
{
  f = 0.0;
  scatter_surface_forces(surface_forces, f);
  if (setup_.loads_released(t))
    return;
  f.add(1.0, dof_gravity_);
  f.add(setup_.traction_factor(t), dof_traction_);
}

template <class Solver>
std::vector<double> IntegratedFemPart<Solver>::surface_values(const Vector& x) const
{
  const auto& dofs = surface_.dofs;
  std::vector<double> out(dofs.size(), 0.0);
  if constexpr (is_modal<Solver>)
  {
    // u_surface = T_surface z
    Eigen::Map<Eigen::VectorXd>(out.data(), static_cast<Eigen::Index>(out.size())) =
      surface_rows_ * Eigen::Map<const Eigen::VectorXd>(x.begin(), static_cast<Eigen::Index>(x.size()));
  }
  else if constexpr (is_replicated<Solver>)
  {
    for (std::size_t k = 0; k < dofs.size(); ++k)
      out[k] = x[dofs[k]];
  }
  else
  {
    // Each dof is owned by one rank: the sum over ranks is exact and the same everywhere.
    const IndexSet& owned = solver_->dof_handler().locally_owned_dofs();
    for (std::size_t k = 0; k < dofs.size(); ++k)
      if (owned.is_element(dofs[k]))
        out[k] = x(dofs[k]);
    Utilities::MPI::sum(out, comm_, out);
  }
  return out;
}

template <class Solver>
void IntegratedFemPart<Solver>::surface_state(std::vector<double>& u, std::vector<double>& v) const
{
  u = surface_values(state_.u);
  v = surface_values(state_.v);
}

template <class Solver>
void IntegratedFemPart<Solver>::surface_displacement(std::vector<double>& u) const
{
  u = surface_values(state_.u);
}

template <class Solver>
void IntegratedFemPart<Solver>::set_surface_forces(const std::vector<double>& f)
{
  if (f.size() != surface_forces_.size())
    throw std::invalid_argument("coupling: set_surface_forces() got " + std::to_string(f.size()) +
                                " values: allowed 3 per surface node = " +
                                std::to_string(surface_forces_.size()));
  surface_forces_ = f;
  apply_surface_forces();
}

template <class Solver>
void IntegratedFemPart<Solver>::scatter_surface_forces(const std::vector<double>& forces,
                                                       FullVector& f) const
{
  // Consistent nodal forces of the surface nodes add to their dofs' entries of the load vector.
  const IndexSet& owned = dof_model().dof_handler().locally_owned_dofs();
  std::vector<types::global_dof_index> indices;
  std::vector<double> values;
  for (std::size_t k = 0; k < surface_.dofs.size(); ++k)
    if (owned.is_element(surface_.dofs[k]))
    {
      indices.push_back(surface_.dofs[k]);
      values.push_back(forces[k]);
    }
  f.add(indices, values);
  f.compress(VectorOperation::add);
}

template <class Solver>
void IntegratedFemPart<Solver>::apply_surface_forces()
{
  f_surface_ = 0.0;
  if constexpr (is_modal<Solver>)
  {
    // f_r = T_surface^T f = sum_k f_k (row k of T_surface), over the loaded surface dofs only
    // (the contacts touch a few nodes), in ascending k.
    Eigen::Map<Eigen::VectorXd> f_r(f_surface_.begin(), static_cast<Eigen::Index>(f_surface_.size()));
    for (std::size_t k = 0; k < surface_forces_.size(); ++k)
      if (surface_forces_[k] != 0.0)
        f_r += surface_forces_[k] * surface_rows_.row(static_cast<Eigen::Index>(k)).transpose();
  }
  else
    scatter_surface_forces(surface_forces_, f_surface_);
}

template <class Solver>
void IntegratedFemPart<Solver>::advance()
{
  Timer timer;
  const double t_n = state_.time, t_np1 = t_n + dt_;
  relinearise_if_moved();
  const fem::DirichletValues& dirichlet = dirichlet_values(t_np1); // no copy per step
  previous_ = state_;
  has_previous_ = true;
  step_surface_forces_ = surface_forces_;
  Vector f_np1 = solver_->make_vector();
  external_load(t_np1, f_np1);
  const bool linear = solver_->model() == fem::MaterialModel::linear;
  if (integrator_)
  {
    Vector f_n = solver_->make_vector();
    external_load(t_n, f_n);
    try
    {
      const fem::SolveStatistics s = integrator_->advance(state_, f_n, f_np1, dirichlet);
      statistics_.iterations = linear ? s.iterations : s.newton_iterations;
    }
    catch (const fem::NewtonError& e)
    {
      if (linear)
        throw;
      statistics_.iterations = advance_in_substeps(f_n, f_np1, e.what());
    }
  }
  else
  {
    // Quasi-static part: equilibrium under the loads of t_{n+1}; v = (u_{n+1} - u_n) / dt is
    // the velocity of the linear interpolation in time the DEM sees.
    if (linear)
      statistics_.iterations = solver_->solve(0.0, 1.0, f_np1, dirichlet, state_.u).iterations;
    else
      statistics_.iterations =
        solver_->solve_nonlinear(0.0, 0.0, 1.0, f_np1, dirichlet, state_.u).iterations;
    state_.v = state_.u;
    state_.v.add(-1.0, previous_.u);
    state_.v *= 1.0 / dt_;
    state_.a = 0.0;
    state_.time = t_np1;
  }
  statistics_.solve_seconds = timer.wall_time();
}

template <class Solver>
unsigned int IntegratedFemPart<Solver>::advance_in_substeps(const Vector& f_n, const Vector& f_np1,
                                                           const std::string& first_error)
{
  // Newton failed on the whole step (a load change too large for one step of the finite-strain
  // part): the step is taken again from its start in 2, 4, ... 2^max_substep_halvings equal
  // substeps of the same scheme, the load interpolated linearly in time (the coupled surface
  // load is constant over the step, so the impulse handed to the part is the same). Every rank
  // fails and retries alike (replicated arithmetic). The DEM sees only the step's end.
  const double t_n = previous_.time;
  for (unsigned int level = 1; level <= max_substep_halvings; ++level)
  {
    const unsigned int n_sub = 1u << level;
    const double h = dt_ / n_sub;
    state_ = previous_;
    fem::TimeIntegratorT<Solver> sub(*solver_, setup_.coefficients(),
                                     setup_.parameters.time.rayleigh_alpha,
                                     setup_.parameters.time.rayleigh_beta, h);
    unsigned int iterations = 0;
    try
    {
      Vector f_a = f_n, f_b = solver_->make_vector();
      for (unsigned int k = 1; k <= n_sub; ++k)
      {
        const double w = double(k) / n_sub;
        f_b = f_n;
        f_b *= 1.0 - w;
        f_b.add(w, f_np1);
        const double t_k = k == n_sub ? t_n + dt_ : t_n + k * h;
        iterations += sub.advance(state_, f_a, f_b, dirichlet_values(t_k)).newton_iterations;
        f_a = f_b;
      }
      state_.time = t_n + dt_;
      ++statistics_.substepped_steps;
      return iterations;
    }
    catch (const fem::NewtonError&)
    {
      if (level == max_substep_halvings)
        throw fem::NewtonError(first_error + "; the step (t = " + std::to_string(t_n) + " s) also "
                               "failed in " + std::to_string(n_sub) + " substeps");
    }
  }
  throw std::logic_error("advance_in_substeps: unreachable");
}

template <class Solver>
FemEnergies IntegratedFemPart<Solver>::energies() const
{
  FemEnergies e;
  e.kinetic = setup_.dynamic() ? solver_->kinetic_energy(state_.v) : 0.0;
  e.strain = solver_->strain_energy(state_.u);
  return e;
}

template <class Solver>
typename IntegratedFemPart<Solver>::FullVector IntegratedFemPart<Solver>::to_dofs(const Vector& x) const
{
  if constexpr (is_modal<Solver>)
  {
    FullVector u;
    solver_->expand(x, u);
    return u;
  }
  else
    return x;
}

template <class Solver>
std::array<double, 3> IntegratedFemPart<Solver>::support_reaction() const
{
  // The nodal balance at a Dirichlet dof, M a + C v + f_int(u) = f + r, gives the force r the
  // support exerts there; summed per component. A time step balances inertia at t_{n+1-alpha_m}
  // and the rest at t_{n+1-alpha_f} (time_integrator.h), so r is taken at those levels: on the
  // free dofs the same combination is zero, so sum r = sum (M a + C v) - sum f exactly
  // (sum K u = 0 for the translations), the momentum balance of the part. The modal model's
  // u = T z does not balance every free dof (truncation): its reaction is that momentum balance,
  // the sum of the nodal balance over all dofs, evaluated on u = T z.
  const auto& model = dof_model();
  const bool dynamic = setup_.dynamic();
  const fem::GeneralizedAlphaCoefficients c =
    dynamic ? setup_.coefficients() : fem::GeneralizedAlphaCoefficients();
  const double am = has_previous_ ? c.alpha_m : 0.0, af = has_previous_ ? c.alpha_f : 0.0;
  const State& old = has_previous_ ? previous_ : state_;
  const auto level = [&](const Vector& x_np1, const Vector& x_n, const double alpha) {
    FullVector x = to_dofs(x_np1);
    if (alpha != 0.0)
      x.sadd(1.0 - alpha, alpha, to_dofs(x_n));
    return x;
  };
  FullVector r = model.make_vector(), tmp = model.make_vector();
  // f_int and f at the alpha_f level: (1 - af) g(t_{n+1}) + af g(t_n)
  model.internal_force(to_dofs(state_.u), r);
  dof_external_load(state_.time, step_surface_forces_, tmp);
  r.add(-1.0, tmp);
  if (af != 0.0)
  {
    FullVector r_n = model.make_vector();
    model.internal_force(to_dofs(old.u), r_n);
    dof_external_load(old.time, step_surface_forces_, tmp);
    r_n.add(-1.0, tmp);
    r.sadd(1.0 - af, af, r_n);
  }
  if (dynamic)
  {
    const FullVector a = level(state_.a, old.a, am);
    const FullVector v = level(state_.v, old.v, af);
    const fem::TimeParameters& tp = setup_.parameters.time;
    model.mass_matrix().vmult(tmp, a);
    r.add(1.0, tmp);
    if (tp.rayleigh_alpha != 0.0)
    {
      model.mass_matrix().vmult(tmp, v);
      r.add(tp.rayleigh_alpha, tmp);
    }
    if (tp.rayleigh_beta != 0.0)
    {
      model.stiffness_matrix().vmult(tmp, v);
      r.add(tp.rayleigh_beta, tmp);
    }
  }
  std::array<double, 3> reaction{};
  for (unsigned int component = 0; component < 3; ++component)
  {
    double local = 0.0;
    for (const auto i : reaction_dofs_[component])
      local += r(i);
    reaction[component] = sum(local);
  }
  return reaction;
}

template <class Solver>
double IntegratedFemPart<Solver>::sum(const double local) const
{
  if constexpr (is_replicated<Solver>)
    return local;
  else
    return Utilities::MPI::sum(local, comm_);
}

template <class Solver>
void IntegratedFemPart<Solver>::write_output()
{
  const std::string& dir = setup_.options.output_directory;
  if (dir.empty())
    throw std::invalid_argument("coupling: write_output() needs FemPartOptions::output_directory");
  const auto& model = dof_model();
  if (!writer_)
  {
    if (Utilities::MPI::this_mpi_process(comm_) == 0)
      std::filesystem::create_directories(dir);
    MPI_Barrier(comm_);
    const fem::OutputSource source{model.dof_handler(), model.mapping(), model.materials(),
                                   model.model(), comm_, is_replicated<Solver>};
    writer_ = std::make_unique<fem::OutputWriter>(source, dir, setup_.options.output_name);
  }
  if constexpr (is_replicated<Solver>)
    writer_->write(to_dofs(state_.u), to_dofs(state_.v), state_.time);
  else
  {
    Vector u = solver_->make_ghosted_vector(), v = solver_->make_ghosted_vector();
    u = state_.u;
    v = state_.v;
    writer_->write(u, v, state_.time);
  }
}

template <class Solver>
void IntegratedFemPart<Solver>::relinearise_if_moved()
{
  if constexpr (std::is_same_v<Solver, fem::ReplicatedElasticSolver>)
  {
    const double distance = setup_.parameters.coupled.relinearisation_distance;
    if (!solver_->linearised() || distance == 0.0)
      return;
    const Vector& u0 = solver_->linearisation_point();
    for (unsigned int i = 0; i < state_.u.size(); ++i)
      if (std::abs(state_.u[i] - u0[i]) > distance)
      {
        solver_->linearise_about(state_.u);
        ++statistics_.relinearisations;
        return;
      }
  }
}

template <class Solver>
typename IntegratedFemPart<Solver>::Snapshot IntegratedFemPart<Solver>::snapshot() const
{
  Snapshot s{state_, previous_, step_surface_forces_, has_previous_, surface_forces_, statistics_, {}, {}, 0};
  if constexpr (std::is_same_v<Solver, fem::ReplicatedElasticSolver>)
  {
    s.tangent = solver_->tangent_state();
    if (solver_->linearised())
    {
      s.linearisation_point = solver_->linearisation_point();
      s.linearisation_version = solver_->linearisation_version();
    }
  }
  return s;
}

template <class Solver>
void IntegratedFemPart<Solver>::restore(const Snapshot& s)
{
  state_ = s.state;
  previous_ = s.previous;
  step_surface_forces_ = s.step_surface_forces;
  has_previous_ = s.has_previous;
  surface_forces_ = s.surface_forces;
  statistics_ = s.statistics;
  apply_surface_forces();
  if constexpr (std::is_same_v<Solver, fem::ReplicatedElasticSolver>)
    if (solver_->model() != fem::MaterialModel::linear)
    {
      if (solver_->linearised()) // first the expansion point the tangent belongs to
        solver_->restore_linearisation(s.linearisation_point, s.linearisation_version);
      solver_->restore_tangent(s.tangent); // the same factor: bitwise the same continuation
    }
}

template <class Solver>
void IntegratedFemPart<Solver>::save_state()
{
  saved_ = snapshot();
  has_saved_ = true;
}

template <class Solver>
void IntegratedFemPart<Solver>::restore_state()
{
  if (!has_saved_)
    throw std::logic_error("coupling: FemPart::restore_state() before save_state()");
  restore(saved_);
}

template <class Solver>
std::vector<double> IntegratedFemPart<Solver>::to_global(const Vector& x) const
{
  std::vector<double> values(x.size(), 0.0);
  if constexpr (is_replicated<Solver>)
    std::copy(x.begin(), x.end(), values.begin());
  else
  {
    for (const auto i : solver_->dof_handler().locally_owned_dofs())
      values[i] = x(i);
    Utilities::MPI::sum(values, comm_, values); // disjoint: exact
  }
  return values;
}

template <class Solver>
void IntegratedFemPart<Solver>::from_global(const std::vector<double>& values, Vector& x) const
{
  if constexpr (is_replicated<Solver>)
    std::copy(values.begin(), values.end(), x.begin());
  else
  {
    for (const auto i : solver_->dof_handler().locally_owned_dofs())
      x(i) = values[i];
    x.compress(VectorOperation::insert);
  }
}

template <class Solver>
std::string IntegratedFemPart<Solver>::kind() const
{
  return setup_.parameters.coupled.solver_name() + " " + fem::material_model_name(solver_->model()) +
         (setup_.parameters.coupled.linearised ? " linearised" : "");
}

template <class Solver>
void IntegratedFemPart<Solver>::write_checkpoint(const std::string& file) const
{
  const Snapshot s = snapshot();
  CheckpointWriter w(kind());
  w.add("unknowns", double(statistics_.dofs));
  w.add("ranks", is_replicated<Solver> ? 1.0 : double(Utilities::MPI::n_mpi_processes(comm_)));
  w.add("time step", dt_);
  const auto add_state = [&](const std::string& name, const State& st) {
    w.add(name + " u", to_global(st.u));
    w.add(name + " v", to_global(st.v));
    w.add(name + " a", to_global(st.a));
    w.add(name + " time", st.time);
  };
  add_state("state", s.state);
  add_state("previous", s.previous);
  w.add("step surface forces", s.step_surface_forces);
  w.add("has previous", s.has_previous ? 1.0 : 0.0);
  w.add("surface forces", s.surface_forces);
  w.add("statistics", {s.statistics.solve_seconds, double(s.statistics.iterations)});
  if constexpr (std::is_same_v<Solver, fem::ReplicatedElasticSolver>)
  {
    const auto& t = s.tangent;
    w.add("tangent u", t.version == 0 ? std::vector<double>() : to_global(t.u));
    w.add("tangent coefficients", {t.c_M, t.c_D, t.c_int, t.version == 0 ? 0.0 : 1.0});
    w.add("linearisation point", s.linearisation_version == 0 ? std::vector<double>()
                                                              : to_global(s.linearisation_point));
    w.add("relinearisations", double(s.statistics.relinearisations));
  }
  w.add_text("output records", writer_ ? pack_records(writer_->records()) : std::string());
  if (Utilities::MPI::this_mpi_process(comm_) == 0)
    w.write(file);
  MPI_Barrier(comm_);
}

template <class Solver>
void IntegratedFemPart<Solver>::read_checkpoint(const std::string& file)
{
  const CheckpointReader r(file, kind());
  const auto require_same = [&](const std::string& name, const double value) {
    if (r.scalar(name) != value)
      throw std::invalid_argument("FEM part checkpoint = '" + file + "' is invalid: its " + name +
                                  " = " + std::to_string(r.scalar(name)) + ", the part's " +
                                  std::to_string(value) + " (allowed a checkpoint of this part)");
  };
  require_same("unknowns", double(statistics_.dofs));
  require_same("ranks", is_replicated<Solver> ? 1.0 : double(Utilities::MPI::n_mpi_processes(comm_)));
  require_same("time step", dt_);
  const std::size_t n = statistics_.dofs;
  Snapshot s{make_state(), make_state(), {}, false, {}, {}, {}, {}, 0};
  const auto read_state = [&](const std::string& name, State& st) {
    from_global(r.get(name + " u", n), st.u);
    from_global(r.get(name + " v", n), st.v);
    from_global(r.get(name + " a", n), st.a);
    st.time = r.scalar(name + " time");
  };
  read_state("state", s.state);
  read_state("previous", s.previous);
  s.step_surface_forces = r.get("step surface forces", surface_forces_.size());
  s.has_previous = r.scalar("has previous") != 0.0;
  s.surface_forces = r.get("surface forces", surface_forces_.size());
  const std::vector<double> stats = r.get("statistics", 2);
  s.statistics = statistics_;
  s.statistics.solve_seconds = stats[0];
  s.statistics.iterations = static_cast<unsigned int>(stats[1]);
  if constexpr (std::is_same_v<Solver, fem::ReplicatedElasticSolver>)
  {
    const std::vector<double> c = r.get("tangent coefficients", 4);
    s.tangent.c_M = c[0];
    s.tangent.c_D = c[1];
    s.tangent.c_int = c[2];
    if (c[3] != 0.0)
    {
      s.tangent.u = solver_->make_vector();
      from_global(r.get("tangent u", n), s.tangent.u);
      // The restarted part refactorises the checkpoint's tangent (the same numbers as the
      // interrupted run's factor): a version no factor of this solver has forces it.
      s.tangent.version = ~0ull;
    }
    if (solver_->linearised())
    {
      s.linearisation_point = solver_->make_vector();
      from_global(r.get("linearisation point", n), s.linearisation_point);
      s.linearisation_version = ~0ull; // as the tangent: re-expanded at the checkpoint's point
      s.statistics.relinearisations = static_cast<unsigned long long>(r.scalar("relinearisations"));
    }
  }
  restore(s);
  const std::string records = r.text("output records");
  if (!records.empty())
  {
    if (!writer_)
    {
      const auto& model = dof_model();
      const fem::OutputSource source{model.dof_handler(), model.mapping(), model.materials(),
                                     model.model(), comm_, is_replicated<Solver>};
      writer_ = std::make_unique<fem::OutputWriter>(source, setup_.options.output_directory,
                                                     setup_.options.output_name);
    }
    writer_->set_records(unpack_records(records));
  }
}
} // namespace

std::unique_ptr<FemPart> make_direct_part(PartSetup setup, const MPI_Comm comm)
{
  return std::make_unique<IntegratedFemPart<fem::ReplicatedElasticSolver>>(std::move(setup), comm);
}

std::unique_ptr<FemPart> make_iterative_part(PartSetup setup, const MPI_Comm comm)
{
  return std::make_unique<IntegratedFemPart<fem::ElasticSolver>>(std::move(setup), comm);
}

std::unique_ptr<FemPart> make_modal_part(PartSetup setup, const MPI_Comm comm)
{
  return std::make_unique<IntegratedFemPart<fem::ModalModel>>(std::move(setup), comm);
}
} // namespace tuberflow::coupling::fem_side
