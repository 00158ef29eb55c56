#pragma once
// VTU/PVTU time series (ParaView) of displacement, velocity, von Mises stress and material id.
// The fields live on the reference mesh (warp by `displacement` to see the deformed part); the
// stress is the Hooke stress (linear model) or the Cauchy stress (neo-Hookean model).
// Files are written under temporary names and renamed when complete, so a reader never sees a
// half-written file; a .pvd record lists all time steps.
#include "fem/elastic_solver.h"

#include <deal.II/lac/vector.h>

#include <string>
#include <utility>
#include <vector>

namespace tuberflow::fem
{
/// von Mises equivalent stress sqrt(3/2 s : s), s = sigma - tr(sigma)/3 I, of the Hooke stress
/// sigma = lambda tr(eps) I + 2 mu eps [Pa].
double von_mises_stress(const dealii::SymmetricTensor<2, 3>& strain, const Material& material);
/// sqrt(3/2 s : s) of a given stress sigma [Pa].
double von_mises_of_stress(const dealii::SymmetricTensor<2, 3>& sigma);

/// What the writer needs of a model: its mesh, dofs, materials, model and communicator.
struct OutputSource
{
  const dealii::DoFHandler<3>& dof_handler;
  const dealii::Mapping<3>& mapping;
  const MaterialTable& materials;
  MaterialModel model;
  MPI_Comm comm;
  /// The mesh is replicated on every rank (serial Triangulation): rank 0 writes one .vtu per
  /// record instead of one piece per rank and a .pvtu.
  bool replicated = false;
};

class OutputWriter
{
public:
  OutputWriter(const ElasticSolver& solver, std::string directory, std::string basename);
  OutputWriter(const OutputSource& source, std::string directory, std::string basename);

  /// Collective; `u`, `v` with ghost entries. Returns the .pvtu file name (relative).
  std::string write(const VectorType& u, const VectorType& v, double time);
  /// Replicated model: the same fields on every rank. Returns the .vtu file name (relative).
  std::string write(const dealii::Vector<double>& u, const dealii::Vector<double>& v, double time);
  /// The records written so far: (time, file) as listed in basename.pvd.
  const std::vector<std::pair<double, std::string>>& records() const { return records_; }
  /// Continue a series after a restart: the records up to (and including) `time` are kept.
  void set_records(std::vector<std::pair<double, std::string>> records) { records_ = std::move(records); }

private:
  template <typename Vector>
  std::string write_fields(const Vector& u, const Vector& v, double time);
  void write_pvd() const; ///< rank 0: basename.pvd listing records_

  OutputSource source_;
  std::string directory_;
  std::string basename_;
  std::vector<std::pair<double, std::string>> records_;
};
} // namespace tuberflow::fem
