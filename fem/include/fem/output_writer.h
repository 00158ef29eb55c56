#pragma once
// VTU/PVTU time series (ParaView) of displacement, velocity, von Mises stress and material id.
// The fields live on the reference mesh (warp by `displacement` to see the deformed part); the
// stress is the Hooke stress (linear model) or the Cauchy stress (neo-Hookean model).
// Files are written under temporary names and renamed when complete, so a reader never sees a
// half-written file; a .pvd record lists all time steps.
#include "fem/elastic_solver.h"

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

class OutputWriter
{
public:
  OutputWriter(const ElasticSolver& solver, std::string directory, std::string basename);

  /// Collective; `u`, `v` with ghost entries. Returns the .pvtu file name (relative).
  std::string write(const VectorType& u, const VectorType& v, double time);

private:
  const ElasticSolver& solver_;
  std::string directory_;
  std::string basename_;
  std::vector<std::pair<double, std::string>> records_;
};
} // namespace tuberflow::fem
