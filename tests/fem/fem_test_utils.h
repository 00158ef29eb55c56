#pragma once
// Shared set-up of the FEM tests: parameter text for a cantilever, a model built from it and the
// beam-theory reference values.
#include "fem/boundary_conditions.h"
#include "fem/elastic_solver.h"
#include "fem/fem_case.h"
#include "fem/part_geometry.h"

#include <deal.II/distributed/tria.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <string>

namespace tuberflow::fem::testing
{
/// Cantilever along x, clamped at x = 0 (boundary 0), tip face x = L (boundary 1).
struct CantileverSpec
{
  double length = 1.0;        // L [m]
  double width = 0.1;         // b [m]
  double height = 0.1;        // h [m]
  unsigned int cells_along = 10;
  unsigned int cells_across = 1;
  double youngs_modulus = 1.0e7; // [Pa]
  double poisson_ratio = 0.3;
  double density = 1000.0;       // [kg/m^3]
  double tip_force = -1.0;       // total z force on the tip face [N]
};

inline std::string cantilever_prm(const CantileverSpec& s, const std::string& extra = "")
{
  std::ostringstream p;
  p.precision(17);
  p << "subsection Geometry\n  set Part = cantilever\n  subsection Cantilever\n"
    << "    set Length = " << s.length << "\n    set Width = " << s.width
    << "\n    set Height = " << s.height << "\n    set Cells along length = " << s.cells_along
    << "\n    set Cells across = " << s.cells_across << "\n  end\nend\n"
    << "subsection Material 0\n  set Young's modulus = " << s.youngs_modulus
    << "\n  set Poisson's ratio = " << s.poisson_ratio << "\n  set Density = " << s.density
    << "\nend\n"
    << "subsection Boundary conditions\n  set Clamped boundary ids = 0\n"
    << "  set Traction boundary ids = 1\n  set Traction = 0, 0, "
    << s.tip_force / (s.width * s.height) << "\nend\n"
    << "subsection Linear solver\n  set Relative tolerance = 1e-12\nend\n"
    << "subsection Output\n  set Monitor point = " << s.length << ", 0, 0\nend\n"
    << extra;
  return p.str();
}

/// Euler-Bernoulli tip deflection with Timoshenko shear correction (Timoshenko & Gere 1972;
/// shear coefficient of a rectangle after Cowper 1966): P L^3 / (3 E I) + P L / (kappa G A).
inline double timoshenko_tip_deflection(const CantileverSpec& s)
{
  const double I = s.width * std::pow(s.height, 3) / 12.0;
  const double A = s.width * s.height;
  const double G = s.youngs_modulus / (2.0 * (1.0 + s.poisson_ratio));
  const double kappa = 10.0 * (1.0 + s.poisson_ratio) / (12.0 + 11.0 * s.poisson_ratio);
  return s.tip_force * std::pow(s.length, 3) / (3.0 * s.youngs_modulus * I) +
         s.tip_force * s.length / (kappa * G * A);
}

/// First bending frequency of an Euler-Bernoulli cantilever:
/// f1 = 1.875^2 / (2 pi L^2) sqrt(E I / (rho A)) [Hz] (Timoshenko, Young & Weaver 1974).
inline double euler_bernoulli_first_frequency(const CantileverSpec& s)
{
  constexpr double lambda1 = 1.87510407;
  const double I = s.width * std::pow(s.height, 3) / 12.0;
  const double A = s.width * s.height;
  return lambda1 * lambda1 / (2.0 * M_PI * s.length * s.length) *
         std::sqrt(s.youngs_modulus * I / (s.density * A));
}

/// Mesh, Dirichlet data and solver of a case, for tests that drive the library directly.
struct Model
{
  Model(const std::string& prm_text, MPI_Comm comm)
    : parameters(CaseParameters::parse(prm_text, "test")), triangulation(comm),
      dirichlet(parameters.boundary)
  {
    create_part_mesh(parameters.geometry, triangulation);
    parameters.boundary.validate(triangulation);
    solver = std::make_unique<ElasticSolver>(triangulation, parameters.materials.materials,
                                             parameters.degree, parameters.solver, dirichlet.ids(),
                                             parameters.materials.model, parameters.newton);
    solver->setup();
  }

  DirichletValues dirichlet_values(const double t, const double load_factor = 1.0) const
  {
    return dirichlet.values(solver->dof_handler(), t, load_factor);
  }

  CaseParameters parameters;
  dealii::parallel::distributed::Triangulation<3> triangulation;
  DirichletBoundary dirichlet;
  std::unique_ptr<ElasticSolver> solver;
};
} // namespace tuberflow::fem::testing
