#include "fem/fem_case.h"

#include "fem/elastic_solver.h"
#include "fem/frequency_estimate.h"
#include "fem/input_error.h"
#include "fem/output_writer.h"
#include "fem/point_locator.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/fe_values.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
/// Collapses all whitespace runs of a (multi-line) deal.II message into single spaces.
std::string one_line(const std::string& text)
{
  std::istringstream in(text);
  std::string word, out;
  while (in >> word)
    out += (out.empty() ? "" : " ") + word;
  return out;
}

/// The subsection path ("A/B") open at line `line` (1-based) of a .prm text.
std::string subsection_path_at(const std::string& text, const unsigned int line)
{
  std::istringstream in(text);
  std::vector<std::string> path;
  std::string content;
  for (unsigned int n = 1; n < line && std::getline(in, content); ++n)
  {
    content = content.substr(0, content.find('#'));
    std::istringstream words(content);
    std::string first;
    words >> first;
    if (first == "subsection")
    {
      std::string name;
      std::getline(words >> std::ws, name);
      path.push_back(one_line(name));
    }
    else if (first == "end" && !path.empty())
      path.pop_back();
  }
  std::string joined;
  for (const auto& p : path)
    joined += p + "/";
  return joined;
}

/// Prefixes the entry name in deal.II's "Line <n>: ... for the entry named KEY does not match"
/// with its subsection path, so that the message names e.g. "Material model/Model".
std::string with_subsection_path(std::string message, const std::string& text)
{
  const std::string line_tag = "Line <", entry_tag = "for the entry named ";
  const auto line_pos = message.find(line_tag);
  const auto entry_pos = message.find(entry_tag);
  if (line_pos == std::string::npos || entry_pos == std::string::npos)
    return message;
  const unsigned int line = std::stoul(message.substr(line_pos + line_tag.size()));
  message.insert(entry_pos + entry_tag.size(), subsection_path_at(text, line));
  return message;
}

Point<3> parse_point(const std::string& text)
{
  const auto v = Utilities::string_to_double(Utilities::split_string_list(text));
  return Point<3>(v[0], v[1], v[2]);
}

/// External load f(t) = f_gravity + r(t) f_traction (zero for t > 0 after a release).
class LoadHistory
{
public:
  LoadHistory(const ElasticSolver& solver, const BoundaryParameters& bc, const bool release)
    : gravity_(solver.make_vector()), traction_(solver.make_vector()), ramp_time_(bc.ramp_time),
      release_(release)
  {
    solver.assemble_load(bc.gravity, {}, Tensor<1, 3>(), gravity_);
    solver.assemble_load(Tensor<1, 3>(), bc.traction_ids, bc.traction, traction_);
  }

  /// f at time t; `full` ignores ramp and release (used for a static preload).
  void at(const double t, VectorType& f, const bool full = false) const
  {
    if (release_ && !full && t > 0.0)
    {
      f = 0.0;
      return;
    }
    f = gravity_;
    f.add(full ? 1.0 : ramp_factor(t, ramp_time_), traction_);
  }

private:
  VectorType gravity_, traction_;
  double ramp_time_;
  bool release_;
};

/// u -> the displacement of the configuration X + u turned by R about c: every node x of the
/// Lagrange field goes to R (x - c) + c (exact for the interpolated field: the map is affine).
void rotate_configuration(const ElasticSolver& solver, const Tensor<2, 3>& R, const Point<3>& c,
                          VectorType& u)
{
  VectorType ghosted = solver.make_ghosted_vector();
  ghosted = u;
  const FiniteElement<3>& fe = solver.dof_handler().get_fe();
  const Quadrature<3> nodes(fe.base_element(0).get_unit_support_points());
  FEValues<3> fe_values(solver.mapping(), fe, nodes, update_quadrature_points);
  std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
  const IndexSet& owned = solver.dof_handler().locally_owned_dofs();
  for (const auto& cell : solver.dof_handler().active_cell_iterators())
    if (cell->is_locally_owned())
    {
      fe_values.reinit(cell);
      cell->get_dof_indices(dofs);
      for (unsigned int q = 0; q < nodes.size(); ++q)
      {
        const Point<3>& X = fe_values.quadrature_point(q);
        Tensor<1, 3> x = X - c;
        for (unsigned int d = 0; d < 3; ++d)
          x[d] += ghosted(dofs[fe.component_to_system_index(d, q)]);
        const Tensor<1, 3> x_new = R * x + c;
        for (unsigned int d = 0; d < 3; ++d)
          if (const auto i = dofs[fe.component_to_system_index(d, q)]; owned.is_element(i))
            u[i] = x_new[d] - X[d];
      }
    }
  u.compress(VectorOperation::insert);
}
} // namespace

SolveStatistics solve_static(ElasticSolver& solver, const DirichletBoundary& dirichlet,
                             const VectorType& f, const double time, VectorType& u,
                             NewtonStatistics* last_newton)
{
  if (solver.model() == MaterialModel::linear)
    return solver.solve(0.0, 1.0, f, dirichlet.values(solver.dof_handler(), time), u);
  SolveStatistics total;
  const unsigned int n_load = solver.newton_parameters().load_steps;
  VectorType f_k = solver.make_vector();
  for (unsigned int k = 1; k <= n_load; ++k)
  {
    double s = 0, s_load = 0, s_previous = 0, unused = 0;
    solver.newton_parameters().load_factors(k, s, s_load);
    if (k > 1)
      solver.newton_parameters().load_factors(k - 1, s_previous, unused);
    if (dirichlet.hub_only() && s != s_previous)
    {
      const HubRotation hub_k = dirichlet.hub(s), hub_previous = dirichlet.hub(s_previous);
      rotate_configuration(solver, hub_k.rotation(time) * transpose(hub_previous.rotation(time)),
                           hub_k.axis_point(), u);
    }
    f_k.equ(s_load, f);
    NewtonStatistics newton;
    try
    {
      newton = solver.solve_nonlinear(0.0, 0.0, 1.0, f_k,
                                      dirichlet.values(solver.dof_handler(), time, s), u);
    }
    catch (const NewtonError& e)
    {
      throw NewtonError(std::string(e.what()) + " (static load step " + std::to_string(k) + " of " +
                        std::to_string(n_load) + ")");
    }
    total.iterations += newton.linear_iterations;
    total.newton_iterations += newton.iterations;
    if (last_newton != nullptr)
      *last_newton = newton;
  }
  return total;
}

namespace
{
/// Records the displacement at the monitor point after every step.
class Monitor
{
public:
  Monitor(const ElasticSolver& solver, const OutputParameters& output)
    : locator_(solver), location_(locator_.locate({output.monitor_point})),
      component_(output.monitor_component), ghosted_(solver.make_ghosted_vector())
  {
  }

  void record(const VectorType& u, const double t, CaseSummary& summary)
  {
    ghosted_ = u;
    const Tensor<1, 3> value = locator_.values(ghosted_, location_)[0];
    summary.monitor_displacement = value;
    summary.monitor_times.push_back(t);
    summary.monitor_values.push_back(value[component_]);
    summary.monitor_max_abs = std::max(summary.monitor_max_abs, std::abs(value[component_]));
  }

private:
  PointLocator locator_;
  std::vector<PointLocation> location_;
  unsigned int component_;
  VectorType ghosted_;
};
} // namespace

void OutputParameters::declare_parameters(ParameterHandler& prm)
{
  using namespace Patterns;
  prm.enter_subsection("Output");
  prm.declare_entry("Write VTU", "false", Bool(), "Write a VTU/PVTU time series (+ .pvd)");
  prm.declare_entry("Interval", "10", Integer(1), "Write every n-th time step [-]");
  prm.declare_entry("Monitor point", "0, 0, 0", List(Double(), 3, 3),
                    "Point (reference configuration) whose displacement is recorded [m]");
  prm.declare_entry("Monitor component", "2", Integer(0, 2),
                    "Displacement component used for the frequency estimate, 0 = x [-]");
  prm.declare_entry("Verbose", "false", Bool(), "Progress and timing table on rank 0");
  prm.leave_subsection();
}

void OutputParameters::parse_parameters(ParameterHandler& prm)
{
  prm.enter_subsection("Output");
  write_vtu = prm.get_bool("Write VTU");
  interval = prm.get_integer("Interval");
  monitor_point = parse_point(prm.get("Monitor point"));
  monitor_component = prm.get_integer("Monitor component");
  verbose = prm.get_bool("Verbose");
  prm.leave_subsection();
}

void CaseParameters::declare_parameters(ParameterHandler& prm)
{
  prm.enter_subsection("Discretisation");
  prm.declare_entry("Polynomial degree", "2", Patterns::Integer(1, 4),
                    "Degree of the FE_Q displacement elements [-]; use 2 for rubber (nu ~ 0.47)");
  prm.leave_subsection();
  GeometryParameters::declare_parameters(prm);
  MaterialParameters::declare_parameters(prm);
  BoundaryParameters::declare_parameters(prm);
  TimeParameters::declare_parameters(prm);
  LinearSolverParameters::declare_parameters(prm);
  NewtonParameters::declare_parameters(prm);
  OutputParameters::declare_parameters(prm);
  PartSolverParameters::declare_parameters(prm);
}

void CaseParameters::parse_parameters(ParameterHandler& prm)
{
  prm.enter_subsection("Discretisation");
  degree = prm.get_integer("Polynomial degree");
  prm.leave_subsection();
  geometry.parse_parameters(prm);
  materials.parse_parameters(prm);
  boundary.parse_parameters(prm);
  time.parse_parameters(prm);
  solver.parse_parameters(prm);
  newton.parse_parameters(prm);
  output.parse_parameters(prm);
  coupled.parse_parameters(prm);
  newton.verbose = output.verbose;
}

CaseParameters CaseParameters::read(const std::string& file)
{
  std::ifstream in(file);
  require(in.good(), "parameter file", "'" + file + "'", "an existing, readable .prm file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), file);
}

CaseParameters CaseParameters::parse(const std::string& text, const std::string& source)
{
  ParameterHandler prm;
  declare_parameters(prm);
  try
  {
    prm.parse_input_from_string(text);
  }
  catch (const ExceptionBase& e)
  {
    // print_info() holds the user-facing part (line, key, value, pattern).
    std::ostringstream info;
    e.print_info(info);
    std::string message = with_subsection_path(one_line(info.str()), text);
    const std::string generic_source = " of file <input string>";
    if (const auto pos = message.find(generic_source); pos != std::string::npos)
      message.erase(pos, generic_source.size());
    throw InputError(source + ": " + message);
  }
  CaseParameters p;
  p.parse_parameters(prm);
  return p;
}

namespace
{
/// One run of a case on a set-up solver: the loads, the monitor, the VTU writer (if any) and
/// the state, with the scheme's solves (static, or a time-stepping scheme) recorded in `summary`.
class CaseRun
{
public:
  CaseRun(const CaseParameters& parameters, const MPI_Comm comm, ElasticSolver& solver,
          const DirichletBoundary& dirichlet, const std::string& output_directory,
          CaseSummary& summary)
    : parameters_(parameters), comm_(comm), solver_(solver), dirichlet_(dirichlet),
      summary_(summary), loads_(solver, parameters.boundary, parameters.time.release_loads),
      monitor_(solver, parameters.output),
      writer_(parameters.output.write_vtu && !output_directory.empty()
                ? std::make_unique<OutputWriter>(solver, output_directory, "solution")
                : nullptr),
      u_ghosted_(solver.make_ghosted_vector()), v_ghosted_(solver.make_ghosted_vector()),
      state_{solver.make_vector(), solver.make_vector(), solver.make_vector(), 0.0},
      f_n_(solver.make_vector()), f_np1_(solver.make_vector())
  {
  }

  /// Time/Scheme = static: one static solve under the loads at the end time (0 if unset).
  void run_static();
  /// A time-stepping scheme: the initial state (from the static solution at t = 0 if asked),
  /// then the steps up to the end time, and the frequency of the monitored displacement.
  void run_dynamic();

private:
  /// Writes a VTU record of `s` (if VTU output is on).
  void write(const DynamicState& s)
  {
    if (!writer_)
      return;
    u_ghosted_ = s.u;
    v_ghosted_ = s.v;
    summary_.output_files.push_back(writer_->write(u_ghosted_, v_ghosted_, s.time));
  }

  /// Adds the iterations of one solve to the summary's totals and maxima.
  void count(const SolveStatistics& stats)
  {
    summary_.iterations_total += stats.iterations;
    summary_.iterations_max = std::max(summary_.iterations_max, stats.iterations);
    summary_.newton_iterations_total += stats.newton_iterations;
    summary_.newton_iterations_max =
      std::max(summary_.newton_iterations_max, stats.newton_iterations);
  }

  const CaseParameters& parameters_;
  const MPI_Comm comm_;
  ElasticSolver& solver_;
  const DirichletBoundary& dirichlet_;
  CaseSummary& summary_;
  const LoadHistory loads_;
  Monitor monitor_;
  std::unique_ptr<OutputWriter> writer_;
  VectorType u_ghosted_, v_ghosted_;
  DynamicState state_;
  VectorType f_n_, f_np1_;
};

void CaseRun::run_static()
{
  const TimeParameters& tp = parameters_.time;
  state_.time = TimeParameters::is_set(tp.end_time) ? tp.end_time : 0.0; // loads constant if unset
  Timer step_timer(comm_, true);
  loads_.at(state_.time, f_n_, true);
  NewtonStatistics newton;
  count(solve_static(solver_, dirichlet_, f_n_, state_.time, state_.u, &newton));
  summary_.last_newton_residuals = newton.residual_norms;
  summary_.time_per_step = step_timer.wall_time();
  summary_.iterations_per_step = summary_.iterations_total;
  summary_.n_steps = 1;
  monitor_.record(state_.u, state_.time, summary_);
  summary_.energy_initial = summary_.energy_final = solver_.strain_energy(state_.u);
  write(state_);
}

void CaseRun::run_dynamic()
{
  const TimeParameters& tp = parameters_.time;
  if (tp.start_from_static)
  {
    loads_.at(0.0, f_n_, true);
    NewtonStatistics newton;
    count(solve_static(solver_, dirichlet_, f_n_, 0.0, state_.u, &newton));
    summary_.last_newton_residuals = newton.residual_norms;
  }
  const GeneralizedAlphaCoefficients coefficients =
    tp.scheme == TimeScheme::newmark ? GeneralizedAlphaCoefficients::newmark_average_acceleration()
                                     : GeneralizedAlphaCoefficients::chung_hulbert(tp.rho_infinity);
  TimeIntegrator integrator(solver_, coefficients, tp.rayleigh_alpha, tp.rayleigh_beta,
                            tp.time_step);
  loads_.at(0.0, f_n_);
  if (tp.release_loads)
    f_n_ = 0.0;
  count(integrator.initialize(state_, f_n_));
  summary_.energy_initial = integrator.energy(state_);
  monitor_.record(state_.u, state_.time, summary_);
  write(state_);

  const unsigned int n_steps = static_cast<unsigned int>(std::lround(tp.end_time / tp.time_step));
  Timer step_timer(comm_, true);
  unsigned int step_iterations = 0;
  for (unsigned int step = 1; step <= n_steps; ++step)
  {
    const double t_np1 = step * tp.time_step;
    loads_.at(t_np1, f_np1_);
    const SolveStatistics stats =
      integrator.advance(state_, f_n_, f_np1_, dirichlet_.values(solver_.dof_handler(), t_np1));
    count(stats);
    if (stats.newton_iterations > 0)
      summary_.last_newton_residuals = integrator.last_newton().residual_norms;
    step_iterations += stats.iterations;
    f_n_ = f_np1_;
    monitor_.record(state_.u, state_.time, summary_);
    if (step % parameters_.output.interval == 0)
      write(state_);
  }
  step_timer.stop();
  summary_.n_steps = n_steps;
  summary_.time_per_step = n_steps > 0 ? step_timer.wall_time() / n_steps : 0.0;
  summary_.iterations_per_step = n_steps > 0 ? double(step_iterations) / n_steps : 0.0;
  summary_.energy_final = integrator.energy(state_);
  summary_.first_frequency =
    frequency_from_crossings(summary_.monitor_times, summary_.monitor_values);
}
} // namespace

CaseSummary run_case(const CaseParameters& parameters, const MPI_Comm comm,
                     const std::string& output_directory)
{
  Timer wall_timer(comm, true);
  ConditionalOStream pcout(std::cout,
                           parameters.output.verbose && Utilities::MPI::this_mpi_process(comm) == 0);
  parameters.time.require_for_case(parameters.boundary.time_dependent());
  CaseSummary summary;
  summary.n_ranks = Utilities::MPI::n_mpi_processes(comm);
  summary.scheme = parameters.time.scheme_name();
  summary.material_model = material_model_name(parameters.materials.model);

  parallel::distributed::Triangulation<3> triangulation(comm);
  create_part_mesh(parameters.geometry, triangulation);
  parameters.boundary.validate(triangulation);
  const DirichletBoundary dirichlet(parameters.boundary);

  ElasticSolver solver(triangulation, parameters.materials.materials, parameters.degree,
                       parameters.solver, dirichlet.ids(), parameters.materials.model,
                       parameters.newton);
  solver.setup();
  summary.n_dofs = solver.dof_handler().n_dofs();
  summary.n_cells = triangulation.n_global_active_cells();
  pcout << "fem: " << summary.n_cells << " cells, " << summary.n_dofs << " dofs on "
        << summary.n_ranks << " rank(s), scheme " << summary.scheme << ", material model "
        << summary.material_model << std::endl;

  CaseRun run(parameters, comm, solver, dirichlet, output_directory, summary);
  if (parameters.time.scheme == TimeScheme::static_solve)
    run.run_static();
  else
    run.run_dynamic();
  summary.wall_time = wall_timer.wall_time();
  pcout << "fem: " << summary.n_steps << " step(s), " << summary.iterations_total
        << " CG iterations, " << summary.newton_iterations_total << " Newton iterations, "
        << summary.time_per_step << " s/step" << std::endl;
  if (parameters.output.verbose)
    solver.timer().print_summary();
  return summary;
}
} // namespace tuberflow::fem
