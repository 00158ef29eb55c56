#include "fem/output_writer.h"

#include "fem/neo_hookean.h"

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace tuberflow::fem
{
using namespace dealii;

namespace
{
void rename_or_throw(const std::string& from, const std::string& to)
{
  if (std::rename(from.c_str(), to.c_str()) != 0)
    throw std::runtime_error("fem::OutputWriter: cannot rename " + from + " to " + to);
}

class VonMisesPostprocessor : public DataPostprocessorScalar<3>
{
public:
  VonMisesPostprocessor(const MaterialTable& materials, const MaterialModel model)
    : DataPostprocessorScalar<3>("von_mises_stress", update_gradients), materials_(materials),
      model_(model)
  {
  }

  void evaluate_vector_field(const DataPostprocessorInputs::Vector<3>& inputs,
                             std::vector<Vector<double>>& computed) const override
  {
    const auto cell = inputs.template get_cell<3>();
    const Material& m = materials_.at(cell->material_id());
    for (unsigned int q = 0; q < computed.size(); ++q)
    {
      Tensor<2, 3> grad;
      for (unsigned int c = 0; c < 3; ++c)
        grad[c] = inputs.solution_gradients[q][c];
      computed[q](0) =
        model_ == MaterialModel::linear
          ? von_mises_stress(symmetrize(grad), m)
          : von_mises_of_stress(NeoHookean(m).cauchy_stress(grad));
    }
  }

private:
  const MaterialTable& materials_;
  MaterialModel model_;
};
} // namespace

double von_mises_stress(const SymmetricTensor<2, 3>& strain, const Material& material)
{
  const SymmetricTensor<2, 3> sigma = material.lambda() * trace(strain) * unit_symmetric_tensor<3>() +
                                      2.0 * material.mu() * strain;
  return von_mises_of_stress(sigma);
}

double von_mises_of_stress(const SymmetricTensor<2, 3>& sigma)
{
  const SymmetricTensor<2, 3> s = deviator(sigma);
  return std::sqrt(3.0 / 2.0 * (s * s));
}

OutputWriter::OutputWriter(const ElasticSolver& solver, std::string directory,
                           std::string basename)
  : OutputWriter(OutputSource{solver.dof_handler(), solver.mapping(), solver.materials(),
                              solver.model(), solver.communicator(), false},
                 std::move(directory), std::move(basename))
{
}

OutputWriter::OutputWriter(const OutputSource& source, std::string directory, std::string basename)
  : source_(source), directory_(std::move(directory)), basename_(std::move(basename))
{
}

std::string OutputWriter::write(const VectorType& u, const VectorType& v, const double time)
{
  return write_fields(u, v, time);
}

std::string OutputWriter::write(const Vector<double>& u, const Vector<double>& v, const double time)
{
  return write_fields(u, v, time);
}

template <typename VectorT>
std::string OutputWriter::write_fields(const VectorT& u, const VectorT& v, const double time)
{
  const MPI_Comm comm = source_.comm;
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
  const unsigned int step = records_.size();
  constexpr unsigned int n_digits = 4;

  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector_field(
    3, DataComponentInterpretation::component_is_part_of_vector);
  const VonMisesPostprocessor von_mises(source_.materials, source_.model);
  DataOut<3> data_out;
  data_out.attach_dof_handler(source_.dof_handler);
  data_out.add_data_vector(u, std::vector<std::string>(3, "displacement"),
                           DataOut<3>::type_dof_data, vector_field);
  data_out.add_data_vector(v, std::vector<std::string>(3, "velocity"), DataOut<3>::type_dof_data,
                           vector_field);
  data_out.add_data_vector(u, von_mises);
  Vector<float> material(source_.dof_handler.get_triangulation().n_active_cells());
  for (const auto& cell : source_.dof_handler.active_cell_iterators())
    if (cell->is_locally_owned())
      material(cell->active_cell_index()) = cell->material_id();
  data_out.add_data_vector(material, "material_id");
  data_out.build_patches(source_.mapping, source_.dof_handler.get_fe().degree);

  const std::string stem = basename_ + "_" + Utilities::int_to_string(step, n_digits);
  if (source_.replicated)
  {
    // Every rank holds the whole field: rank 0 writes it as one file.
    const std::string file = stem + ".vtu";
    records_.emplace_back(time, file);
    if (rank == 0)
    {
      {
        std::ofstream out(directory_ + "/" + file + ".tmp");
        data_out.write_vtu(out);
      }
      rename_or_throw(directory_ + "/" + file + ".tmp", directory_ + "/" + file);
      write_pvd();
    }
    MPI_Barrier(comm);
    return file;
  }
  const std::string piece = stem + "." + Utilities::int_to_string(rank, n_digits) + ".vtu";
  {
    std::ofstream out(directory_ + "/" + piece + ".tmp");
    data_out.write_vtu(out);
  }
  rename_or_throw(directory_ + "/" + piece + ".tmp", directory_ + "/" + piece);
  MPI_Barrier(comm); // all pieces complete before the record points to them

  const std::string record = stem + ".pvtu";
  records_.emplace_back(time, record);
  if (rank == 0)
  {
    std::vector<std::string> pieces;
    for (unsigned int r = 0; r < n_ranks; ++r)
      pieces.push_back(stem + "." + Utilities::int_to_string(r, n_digits) + ".vtu");
    {
      std::ofstream out(directory_ + "/" + record + ".tmp");
      data_out.write_pvtu_record(out, pieces);
    }
    rename_or_throw(directory_ + "/" + record + ".tmp", directory_ + "/" + record);
    write_pvd();
  }
  return record;
}

void OutputWriter::write_pvd() const
{
  const std::string pvd = directory_ + "/" + basename_ + ".pvd";
  {
    std::ofstream out(pvd + ".tmp");
    DataOutBase::write_pvd_record(out, records_);
  }
  rename_or_throw(pvd + ".tmp", pvd);
}
} // namespace tuberflow::fem
