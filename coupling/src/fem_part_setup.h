#pragma once
// What every FEM part implementation shares: the validated part file and options, the time-
// dependent loads, the support-reaction sum, and the checkpoint file format.
#include "coupling/fem_part.h"

#include "fem/fem_case.h"

#include <deal.II/base/tensor.h>
#include <deal.II/grid/tria.h>

#include <cstdint>
#include <iosfwd>
#include <set>
#include <string>
#include <vector>

namespace tuberflow::coupling::fem_side
{
struct PartSetup
{
  FemPartOptions options;
  fem::CaseParameters parameters; ///< Time/Time step already overridden by options.time_step
  std::set<dealii::types::boundary_id> coupled_ids;
  bool dynamic() const { return parameters.time.scheme != fem::TimeScheme::static_solve; }
  /// Generalised-alpha / Newmark coefficients of Time/Scheme (dynamic schemes only).
  fem::GeneralizedAlphaCoefficients coefficients() const;
  /// Body load factor at time t: f_body(t) = f_gravity + ramp(t) f_traction, or 0 for t > 0
  /// after Time/Release loads (the part file's own loads; surface loads come on top).
  double traction_factor(double t) const;
  bool loads_released(double t) const { return parameters.time.release_loads && t > 0.0; }
};

/// Reads the part file (InputError -> std::invalid_argument, exit code 2) and checks the
/// options that need no mesh.
PartSetup read_part_setup(const FemPartOptions& options);

/// Checks the coupled boundary ids against the mesh: each must be a boundary id of the mesh and
/// carry no Dirichlet condition. Also the part file's own Boundary conditions ids.
void validate_against_mesh(const PartSetup& setup, const dealii::Triangulation<3>& triangulation);

/// Binary checkpoint of a part: a tagged sequence of records; write on one rank, read on all.
class CheckpointWriter
{
public:
  explicit CheckpointWriter(const std::string& kind);
  void add(const std::string& name, const std::vector<double>& values);
  void add(const std::string& name, double value);
  void add_text(const std::string& name, const std::string& text);
  /// Writes `file` atomically (temporary name, then rename). Call on one rank only.
  void write(const std::string& file) const;

private:
  std::string kind_;
  std::vector<std::pair<std::string, std::string>> records_; ///< name, bytes
};

class CheckpointReader
{
public:
  /// Reads `file`; throws std::invalid_argument naming the file if it is missing, not a
  /// checkpoint or of another kind of part.
  CheckpointReader(const std::string& file, const std::string& kind);
  /// The record `name`; throws std::invalid_argument if it is missing or (size != 0) of another
  /// size.
  std::vector<double> get(const std::string& name, std::size_t size = 0) const;
  double scalar(const std::string& name) const { return get(name, 1)[0]; }
  const std::string& text(const std::string& name) const;

private:
  const std::string& bytes(const std::string& name) const;
  std::string file_;
  std::vector<std::pair<std::string, std::string>> records_; ///< name, bytes
};

/// Output records (time, file) as text and back (for checkpoints).
std::string pack_records(const std::vector<std::pair<double, std::string>>& records);
std::vector<std::pair<double, std::string>> unpack_records(const std::string& packed);
} // namespace tuberflow::coupling::fem_side
