#pragma once
// Output pieces of a coupled run that the case runner writes: the coupling time series (CSV, one
// row per window or per output interval) and the summary values (summary.json keys).
#include <array>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace tuberflow::coupling
{
/// What one coupling window did (written as one time series row).
struct WindowRecord
{
  long long window = 0;                   ///< index w (window w spans [T_w, T_w+1])
  double time = 0;                        ///< T_w+1, the window's end [s]
  std::array<double, 3> fem_force{};      ///< sum over nodes of the window's load on the FEM [N]
  std::array<double, 3> impulse_to_fem{}; ///< cumulative impulse handed to the FEM [N s]
  std::array<double, 3>
      impulse_on_particles{}; ///< cumulative impulse the coupled wall gave the particles [N s]
  double max_deflection = 0;  ///< max |u| of the surface nodes at T_w+1 [m]
  double contacts =
      0; ///< mean number of contacts on the coupled wall per DEM step of the window (global) [-]
  int coupling_iterations = 1;           ///< fixed-point iterations (1: explicit scheme)
  unsigned long long fem_iterations = 0; ///< linear/Newton iterations of the window's FEM step(s)
  double fem_seconds = 0;                ///< wall time of FEM advance + surface state + energies [s]
  double dem_seconds =
      0; ///< wall time of the DEM substeps (incl. iterations), without the coupling's own work [s]
  double map_seconds = 0;       ///< contact forces -> nodal loads [s]
  double exchange_seconds = 0;  ///< reductions, load conversion, surface interpolation [s]
  double replay_difference = 0; ///< iterated: max |load of the run - load of its accepted
                                ///< iteration| [N] (0: bitwise replay)
  double fem_kinetic = 0; ///< FEM kinetic energy at T_w+1 [J] (CouplingObserver::record_energies)
  double fem_strain = 0;  ///< FEM strain energy at T_w+1 [J] (idem)
  /// Max distance of a surface node from the surface's least-squares rigid motion at T_w+1
  /// (rigid_fit.h) [m]: the deformation without hub rotation or support motion.
  double max_deformation = 0;
};

void write_series_header(std::ostream& out);
void write_series_row(std::ostream& out, const WindowRecord& r);

/// A record as doubles, appended to `out` (checkpoints; every field is a double or an integer
/// below 2^53), and read back from `p`, which advances past it.
void pack(const WindowRecord& r, std::vector<double>& out);
WindowRecord unpack_record(const double*& p);

/// Writes the header, then a row for the first window and for every window that ends at least
/// `interval` [s] after the last row (interval 0: every window). `out` may be null (ranks other
/// than 0): then nothing is written.
class SeriesWriter
{
public:
  SeriesWriter(std::ostream* out, double interval) : out_(out), interval_(interval) {}
  /// Whether a window ending at `time` [s] gets a row: the same answer on every rank (the
  /// writing rank and the others count rows alike), so a collective FEM query may depend on it.
  bool due(double time) const { return !any_ || time >= last_ + interval_; }
  void add(const WindowRecord& r);
  /// The row state (checkpoints): whether a row was written, and the time of the last one [s].
  bool any() const { return any_; }
  double last_time() const { return last_; }
  void resume(bool any, double last_time) { any_ = any, last_ = last_time; }

private:
  std::ostream* out_;
  double interval_;
  double last_ = 0;
  bool any_ = false;
};

/// Run totals over windows, as summary.json keys (SI units in the key names).
class CouplingSummary
{
public:
  void add(const WindowRecord& r);
  std::vector<std::pair<std::string, double>> entries() const;
  /// The totals as doubles (checkpoints), and back; `p` advances past them.
  void pack(std::vector<double>& out) const;
  void unpack(const double*& p);

private:
  long long windows_ = 0;
  long long iterations_ = 0;
  int max_iterations_ = 0;
  double max_deflection_ = 0, max_deformation_ = 0, peak_force_ = 0;
  double fem_ = 0, dem_ = 0, map_ = 0, exchange_ = 0;
  WindowRecord last_;
};
} // namespace tuberflow::coupling
