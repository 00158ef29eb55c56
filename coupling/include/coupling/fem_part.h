#pragma once
// The step-wise interface of a finite-element part as the DEM-FEM coupling sees it.
//
// It is plain C++ (no deal.II types), because the DEM executable must never map deal.II's
// libraries unless a case is coupled: the implementation lives in the FEM plugin module
// (coupling/src/fem_part_*.cc over fem/, built into libtuberflow_fem_plugin.so) and is created
// through the C entry point below, found with dlsym(). Life cycle, per coupling window of
// n = dt_FEM / dt_DEM DEM steps (explicit staggered scheme; the iterated scheme adds
// save_state()/restore_state() around each iteration):
//
//   part = create(options)             surface(), surface_state() at t0
//   loop:  set_surface_forces(F_avg)   window-averaged consistent nodal loads of the last window
//          advance()                   t -> t + dt_FEM
//          surface_state(u, v)         the surface at the window's end (the DEM interpolates)
//
// Every call is collective over the part's communicator and every rank passes and receives the
// same data (the surface and its state are replicated on all ranks; they are small).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <mpi.h>

namespace tuberflow::coupling
{
/// The coupled boundary of the part: the faces with one of the requested boundary ids, with the
/// nodes of the finite element on them. Node order is ascending in node_ids, and the same on every
/// rank. A face of degree p has (p+1)^2 nodes in tensor-product (lexicographic) order: the node
/// with 1D indices (i, j) is faces[f * (p+1)^2 + j * (p+1) + i] and sits at the reference-face
/// coordinates (xi, eta) = (support_points[i], support_points[j]) in [0, 1]^2. The face's shape
/// functions are the Lagrange products N_ij(xi, eta) = l_i(xi) l_j(eta) on those points: exactly
/// the traces of the element's FE_Q(p) shape functions on the face (Q2 mid-side and centre nodes
/// included). The outward normal is along dX/dxi x dX/deta.
struct FemSurface
{
  int degree = 1;                              ///< p [-]
  std::vector<double> support_points;          ///< p + 1 points in [0, 1], ascending, 0 and 1 first/last
  std::vector<std::uint64_t> node_ids;         ///< stable id of every surface node, ascending
  std::vector<std::array<double, 3>> reference; ///< X of every node, reference configuration [m]
  std::vector<std::int32_t> faces;             ///< (p+1)^2 node indices per face
  std::vector<int> face_boundary_ids;          ///< per face

  std::size_t n_nodes() const { return reference.size(); }
  std::size_t nodes_per_face() const { return std::size_t(degree + 1) * std::size_t(degree + 1); }
  std::size_t n_faces() const { return face_boundary_ids.size(); }
};

/// Rigid motion prescribed on the part's clamped (Dirichlet) boundary at time t: a point X of the
/// reference configuration goes to x = R (X - pivot) + pivot + translation, with velocity
/// omega x (x - pivot - translation) + velocity. R is row-major.
struct RigidMotion
{
  std::array<double, 9> rotation{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  std::array<double, 3> pivot{}, translation{}; ///< [m]
  std::array<double, 3> omega{};                ///< [rad/s]
  std::array<double, 3> velocity{};             ///< of the pivot [m/s]
};

struct FemEnergies
{
  double kinetic = 0; ///< 1/2 v.M v [J]
  double strain = 0;  ///< stored elastic energy [J]
};

struct FemStepStatistics
{
  double solve_seconds = 0;    ///< wall time of the last advance() [s]
  unsigned iterations = 0;     ///< linear (or Newton) iterations of the last advance() [-]
  unsigned long long dofs = 0; ///< number of unknowns [-]
  /// Steps whose Newton solve failed whole and were taken again in substeps, since the start [-]
  unsigned long long substepped_steps = 0;
  /// Coupled part/Dynamics = linearised: moves of the expansion point since the start [-]
  unsigned long long relinearisations = 0;
  /// Direct model: numeric factorisations of its step operator or Newton tangent by this
  /// process (not carried over by a checkpoint) [-]
  unsigned long long factorisations = 0;
};

/// An invalid FemPartOptions value that comes from a key of the case (`part Young's modulus`),
/// not from the part file: the caller names the case's key path, not the part file.
struct PartOptionError : std::invalid_argument
{
  using std::invalid_argument::invalid_argument;
};

struct FemPartOptions
{
  std::string part_file;              ///< FEM part .prm (inputs/fem/*.prm style)
  std::set<int> coupled_boundary_ids; ///< boundary ids of the surface the particles touch
  double time_step = 0;               ///< dt_FEM [s]: overrides the part file's time step
  /// E [Pa] of the part's material instead of the part file's (the part must have one
  /// material); unset: the part file's. Everything that follows from E (the static start's
  /// stresses, e.g. a pre-stretched strap's tension) follows the new value.
  std::optional<double> youngs_modulus;
  std::string output_directory;       ///< for write_output() (VTU/PVTU + PVD)
  std::string output_name = "fem";    ///< their base name: NAME.pvd, NAME_0000.vtu, ...
  /// Optional rigid motion of the clamped boundary (overrides the part file's own motion).
  std::function<RigidMotion(double t)> boundary_motion;
  /// boundary_motion gives the same motion at every t (a fixed placement of the part).
  bool steady_boundary_motion = false;
  /// With override_gravity: g [m/s^2] instead of the part file's Boundary conditions/Gravity
  /// (a coupled run gives its parts the DEM case's gravity).
  bool override_gravity = false;
  std::array<double, 3> gravity{};
};

class FemPart
{
public:
  virtual ~FemPart() = default;

  virtual const FemSurface& surface() const = 0;
  virtual double time() const = 0;      ///< [s]
  virtual double time_step() const = 0; ///< dt_FEM [s]

  /// Displacement u and velocity v of every surface node at time() (3 per node, xyz) [m], [m/s].
  virtual void surface_state(std::vector<double>& u, std::vector<double>& v) const = 0;
  /// Displacement u alone (3 per node) [m]: what every window needs (the DEM takes the
  /// velocity of the linear interpolation in time, not the FEM's).
  virtual void surface_displacement(std::vector<double>& u) const = 0;
  /// Consistent nodal forces on the surface nodes (3 per node) [N], applied as a constant load
  /// over the following advance() calls until replaced.
  virtual void set_surface_forces(const std::vector<double>& f) = 0;
  /// One FEM time step: time() -> time() + time_step().
  virtual void advance() = 0;

  /// In-memory copy of the complete state (for iterations of a window), and back.
  virtual void save_state() = 0;
  virtual void restore_state() = 0;

  virtual FemEnergies energies() const = 0;
  /// Force the clamped boundary exerts on the part [N] (minus the sum of the reactions).
  virtual std::array<double, 3> support_reaction() const = 0;
  virtual FemStepStatistics statistics() const = 0;

  /// Writes the fields at time() as one record of DIR/fem.pvd (VTU/PVTU).
  virtual void write_output() = 0;
  /// Complete state for a restart (HDF5 or binary file `file`), and back.
  virtual void write_checkpoint(const std::string& file) const = 0;
  virtual void read_checkpoint(const std::string& file) = 0;
};
} // namespace tuberflow::coupling

/// Entry point of the FEM plugin (C linkage, found with dlsym): creates a part on `comm`. Input
/// errors are thrown as std::invalid_argument (the caller maps them to exit code 2).
extern "C" tuberflow::coupling::FemPart*
tuberflow_create_fem_part(const tuberflow::coupling::FemPartOptions* options, MPI_Comm comm);
