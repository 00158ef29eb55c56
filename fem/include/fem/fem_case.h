#pragma once
// A complete FEM case read from a .prm file: mesh of a part, materials, boundary conditions,
// time integration, solver and output, and the run loop that ties them together.
#include "fem/boundary_conditions.h"
#include "fem/linear_solver.h"
#include "fem/material.h"
#include "fem/newton_solver.h"
#include "fem/part_geometry.h"
#include "fem/part_solver.h"
#include "fem/time_integrator.h"

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <mpi.h>

#include <string>
#include <vector>

namespace tuberflow::fem
{
struct OutputParameters
{
  bool write_vtu = false;             ///< VTU/PVTU time series
  unsigned int interval = 10;         ///< write every n-th step [-]
  dealii::Point<3> monitor_point;     ///< point whose displacement is recorded [m]
  unsigned int monitor_component = 2; ///< component used for the frequency estimate [-]
  bool verbose = false;               ///< progress and timing on rank 0

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Reads subsection "Output".
  void parse_parameters(dealii::ParameterHandler& prm);
};

struct CaseParameters
{
  unsigned int degree = 2; ///< polynomial degree of the FE_Q displacement [-]
  GeometryParameters geometry;
  MaterialParameters materials;
  BoundaryParameters boundary;
  TimeParameters time;
  LinearSolverParameters solver;
  NewtonParameters newton; ///< used with Material model/Model = neo-Hookean
  OutputParameters output;
  PartSolverParameters coupled; ///< "Coupled part": read by the coupling only

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);
  /// Reads a .prm file. Unknown keys, values outside their pattern, a missing file and invalid
  /// physical values all throw InputError with a one-line message naming key (with its
  /// subsection path, e.g. "Material model/Model"), value and range.
  static CaseParameters read(const std::string& file);
  /// Same for the text of a .prm file; `source` names it in messages.
  static CaseParameters parse(const std::string& text, const std::string& source = "input");
};

struct CaseSummary
{
  unsigned int n_ranks = 0;
  unsigned long long n_dofs = 0;
  unsigned long long n_cells = 0;
  std::string scheme;
  std::string material_model;                   ///< "linear" | "neo-Hookean"
  unsigned int n_steps = 0;
  dealii::Tensor<1, 3> monitor_displacement;   ///< final displacement at the monitor point [m]
  double monitor_max_abs = 0.0;                 ///< max |u_c| of the monitored component [m]
  double first_frequency = 0.0;                 ///< from mid-level crossings, 0 if none [Hz]
  unsigned int iterations_total = 0;
  unsigned int iterations_max = 0;
  double iterations_per_step = 0.0;             ///< mean CG iterations of the time steps [-]
  unsigned int newton_iterations_total = 0;     ///< Newton corrections of all solves [-]
  unsigned int newton_iterations_max = 0;       ///< most of one time step / static solve [-]
  std::vector<double> last_newton_residuals;    ///< ||R|| history of the last Newton solve [N]
  double time_per_step = 0.0;                   ///< wall time per implicit step [s]
  double wall_time = 0.0;                       ///< whole run [s]
  double energy_initial = 0.0;                  ///< 1/2 v.Mv + 1/2 u.Ku [J]
  double energy_final = 0.0;                    ///< [J]
  std::vector<double> monitor_times;            ///< [s]
  std::vector<double> monitor_values;           ///< monitored component [m]
  std::vector<std::string> output_files;        ///< .pvtu records written
};

/// Static equilibrium under the load `f` (full value) with the Dirichlet data at `time`; `u` is
/// the initial guess and the result. Linear model: one solve. Neo-Hookean: Nonlinear
/// solver/Load steps equal increments s = k / n of the load and of the Dirichlet data
/// (prescribed displacement, hub angle), each solved by Newton from the last solution. If the
/// hub is the only Dirichlet condition, that solution is first turned rigidly by the hub's angle
/// increment (exact for a free blade; the linear lift of a finite rotation through the tangent
/// would stretch the blade and make the tangent indefinite). (Extrapolating 2 u_{k-1} - u_{k-2}
/// was tried and dropped: bending deflections are rotation-like and their extrapolation
/// stretches a beam.) `last_newton` (optional) gets the last Newton history.
SolveStatistics solve_static(ElasticSolver& solver, const DirichletBoundary& dirichlet,
                             const VectorType& f, double time, VectorType& u,
                             NewtonStatistics* last_newton = nullptr);

/// Runs a case on `comm`; VTU files go to `output_directory` if Output/Write VTU is set.
CaseSummary run_case(const CaseParameters& parameters, MPI_Comm comm,
                     const std::string& output_directory);
} // namespace tuberflow::fem
