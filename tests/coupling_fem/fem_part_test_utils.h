#pragma once
// Shared set-up of the FEM-part tests: a part file for a small cantilever (or any text) written
// to the build tree, and FemPart construction through the factory the plugin exports.
#include "coupling/fem_part.h"
#include "coupling/fem_part_factory.h"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace tuberflow::coupling::testing
{
/// Cantilever along x, clamped at x = 0 (boundary 0); tip face x = L (1), other faces (2).
struct PartSpec
{
  double length = 0.4;  // L [m]
  double width = 0.1;   // b [m]
  double height = 0.1;  // h [m]
  unsigned int cells_along = 4;
  unsigned int cells_across = 1;
  unsigned int degree = 2;
  double youngs_modulus = 1.0e7; // [Pa]
  double poisson_ratio = 0.3;    // [-]
  double density = 1000.0;       // [kg/m^3]
  std::string model = "linear";  // linear | neo-Hookean
  std::string scheme = "newmark";
  double time_step = 5.0e-3;     // [s], ~T1 / 20 for the default beam
  double rho_infinity = 0.8;
  std::string solver = "direct"; // direct | modal | iterative
  unsigned int modes = 10;
  std::string clamped = "0";
  double newton_tolerance = 1e-12;
  double cg_tolerance = 1e-12;
  std::string extra; // appended (later "set" lines win)
};

inline std::string part_text(const PartSpec& s)
{
  std::ostringstream p;
  p.precision(17);
  p << "subsection Discretisation\n  set Polynomial degree = " << s.degree << "\nend\n"
    << "subsection Geometry\n  set Part = cantilever\n  subsection Cantilever\n"
    << "    set Length = " << s.length << "\n    set Width = " << s.width
    << "\n    set Height = " << s.height << "\n    set Cells along length = " << s.cells_along
    << "\n    set Cells across = " << s.cells_across << "\n  end\nend\n"
    << "subsection Material model\n  set Model = " << s.model << "\nend\n"
    << "subsection Material 0\n  set Young's modulus = " << s.youngs_modulus
    << "\n  set Poisson's ratio = " << s.poisson_ratio << "\n  set Density = " << s.density
    << "\nend\n"
    << "subsection Boundary conditions\n  set Clamped boundary ids = " << s.clamped << "\nend\n"
    << "subsection Time\n  set Scheme = " << s.scheme << "\n  set Time step = " << s.time_step
    << "\n  set Spectral radius at infinity = " << s.rho_infinity << "\nend\n"
    << "subsection Linear solver\n  set Preconditioner = gamg\n  set Relative tolerance = "
    << s.cg_tolerance << "\n  set Max iterations = 20000\nend\n"
    << "subsection Nonlinear solver\n  set Residual tolerance = " << s.newton_tolerance
    << "\n  set Increment tolerance = " << s.newton_tolerance << "\n  set Max iterations = 50\nend\n"
    << "subsection Coupled part\n  set Solver = " << s.solver << "\n  set Modes = " << s.modes
    << "\nend\n"
    << s.extra;
  return p.str();
}

/// Rank 0 writes `text` to WORK_DIR/name_<pid of rank 0>.prm; every rank returns the path. The
/// process id keeps the files of test executables that run at the same time apart (ctest -j runs
/// the 2- and 3-rank tests together: with one shared name, one truncated the file while the other
/// read it, and a rank that read it empty threw while the others waited in a collective).
inline std::string write_part_file(const std::string& name, const std::string& text, MPI_Comm comm)
{
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  long long pid = static_cast<long long>(getpid());
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, comm);
  const std::string path = std::string(TUBERFLOW_COUPLING_FEM_WORK_DIR) + "/" + name + "_" +
                           std::to_string(pid) + ".prm";
  if (rank == 0)
  {
    std::ofstream out(path);
    out << text;
  }
  MPI_Barrier(comm);
  return path;
}

inline FemPartOptions options(const std::string& part_file, const std::set<int>& ids)
{
  FemPartOptions o;
  o.part_file = part_file;
  o.coupled_boundary_ids = ids;
  o.output_directory = std::string(TUBERFLOW_COUPLING_FEM_WORK_DIR);
  return o;
}

/// A part of `spec` (file `name`), coupled on the tip and side faces.
inline std::unique_ptr<FemPart> make_part(const std::string& name, const PartSpec& spec,
                                          MPI_Comm comm, const std::set<int>& ids = {1, 2})
{
  const std::string file = write_part_file(name, part_text(spec), MPI_COMM_WORLD);
  return create_fem_part(options(file, ids), comm);
}

/// A force pattern on the surface nodes (3 per node) [N]: each node gets F_total / n_nodes
/// in the direction `direction`, scaled by (1 + x / L) so that it is not uniform.
inline std::vector<double> surface_load(const FemSurface& s, const std::array<double, 3>& total,
                                        const double length)
{
  std::vector<double> f(3 * s.n_nodes());
  double weight_sum = 0.0;
  for (const auto& X : s.reference)
    weight_sum += 1.0 + X[0] / length;
  for (std::size_t k = 0; k < s.n_nodes(); ++k)
    for (unsigned int c = 0; c < 3; ++c)
      f[3 * k + c] = total[c] * (1.0 + s.reference[k][0] / length) / weight_sum;
  return f;
}

/// Bitwise equality of two vectors of doubles.
inline bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b)
{
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

/// FNV-1a hash of the bytes of a vector of doubles (rank comparisons).
inline std::uint64_t hash(const std::vector<double>& values)
{
  std::uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(values.data());
  for (std::size_t i = 0; i < values.size() * sizeof(double); ++i)
    h = (h ^ bytes[i]) * 1099511628211ull;
  return h;
}

inline double max_abs(const std::vector<double>& v)
{
  double m = 0.0;
  for (const double x : v)
    m = std::max(m, std::abs(x));
  return m;
}

inline double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b)
{
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
} // namespace tuberflow::coupling::testing
