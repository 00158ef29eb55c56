#pragma once
// Parameters of a coupled DEM-FEM case (the `Coupling` section of a case file; the reading is a
// thin layer over this struct: from_entries()). Keys, units and ranges (coupling/README.md):
//
//   mesh wall             name of the DEM wall the FEM surface drives (a mesh wall)      required
//   part file             FEM part .prm (inputs/fem/*.prm), relative to the case file      required
//   boundary ids          comma-separated FEM boundary ids touched by particles (>= 0)     required
//   ratio                 n = dt_FEM / dt_DEM, integer in [1, 100000] [-] required scheme explicit
//   | iterated                                               explicit load predictor        load
//   the FEM gets for window w+1 from the measured H_w, H_w-1:   constant
//                         constant (H_w) | linear (2 H_w - H_w-1); iterated: its first guess
//   Aitken initial factor omega_0 of the iterated scheme, in (0, 1] [-]                     0.5
//   relative tolerance    iterated: converged when |H(F) - F| <= rtol |H(F)| + atol, (0, 1)  1e-4
//                         (contacts that start or switch triangles within a window make H(F)
//                         piecewise smooth: beds stall at ~1e-5 .. 1e-4)
//   absolute tolerance    atol [N], >= 0 (Euclidean norm over all nodal components)         0
//   max iterations        iterated: fixed-point iterations per window, [1, 1000] [-]        50
//   output interval       coupling time series row every this [s], >= 0 (0: every window)   0
//   overlap at start      error | allow: particles touching the surface at the start     error
//
// Only numerical controls have defaults; the wall, the part, the ids and the ratio must be given.
#include "dem/walls.h"

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace tuberflow::coupling
{
enum class Scheme
{
  explicit_staggered, ///< FEM with the last window's load, then the DEM subcycles (default)
  iterated            ///< fixed-point iterations per window with Aitken relaxation
};

/// What the FEM gets for the next window from the windows measured so far (explicit scheme), or
/// the first iterate of a window (iterated scheme). Both weight sets sum to 1, so the loads
/// handed to the FEM telescope to the measured impulses (momentum: coupling_observer.h).
enum class Predictor
{
  constant, ///< L_w+1 = H_w (the last window's load; first order in dt_FEM)
  linear    ///< L_w+1 = 2 H_w - H_w-1 (extrapolated to the next window; second order)
};

struct CouplingParameters
{
  std::string mesh_wall;
  std::string part_file;
  std::set<int> boundary_ids;
  /// `part Young's modulus` [Pa]: E of the part's one material instead of the part file's (a
  /// candidate parameter of the validation workflow: the part's compliance); unset = the part
  /// file's.
  std::optional<double> part_youngs_modulus;
  long long ratio = 0;
  Scheme scheme = Scheme::explicit_staggered;
  Predictor predictor = Predictor::constant;
  double aitken_initial_factor = 0.5;
  double relative_tolerance = 1e-4;
  double absolute_tolerance = 0;
  int max_iterations = 50;
  double output_interval = 0;
  bool allow_start_overlap = false; ///< `overlap at start = allow`

  static constexpr long long max_ratio = 100000;
  /// Upper end of `part Young's modulus` [Pa] (diamond: ~1.2e12 Pa; a larger value is a typo).
  static constexpr double max_part_youngs_modulus = 1e12;
  static constexpr int max_max_iterations = 1000;
};

/// Section name used in messages ("Coupling/ratio = ...").
inline const std::string coupling_section = "Coupling";

/// Checks every value against its range; the part file must exist. Throws std::invalid_argument
/// "Coupling/<key> = <value> ..." naming the allowed range.
void validate(const CouplingParameters& p);

/// Checks the parameters against the DEM case: `mesh wall` names one of `walls`, and it is a mesh.
void validate_against_walls(const CouplingParameters& p, const std::vector<dem::Wall>& walls);
/// Index of the coupled wall in `walls` (after validate_against_walls).
std::size_t coupled_wall_index(const CouplingParameters& p, const std::vector<dem::Wall>& walls);

/// Largest FEM boundary id (deal.II's types::boundary_id of the FEM part is 8 bits).
constexpr int max_boundary_id = 255;
/// Comma-separated boundary ids in [0, max_boundary_id]; `name` (e.g. "Coupling/boundary ids")
/// heads the std::invalid_argument messages. Blanks around items are allowed; empty text gives
/// an empty set.
std::set<int> parse_boundary_ids(const std::string& text, const std::string& name);

/// Reads the section from key -> text entries (keys as above; unknown keys and missing required
/// ones are errors), resolves `part file` relative to `base_directory` (unless absolute) and
/// validates. Integers must be written as integers ("20", not "20.0").
CouplingParameters from_entries(const std::map<std::string, std::string>& entries,
                                const std::string& base_directory);

std::string to_string(Scheme s);
std::string to_string(Predictor p);
} // namespace tuberflow::coupling
