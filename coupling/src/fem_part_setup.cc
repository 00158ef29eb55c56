#include "fem_part_setup.h"

#include "fem/input_error.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace tuberflow::coupling::fem_side
{
namespace
{
constexpr char checkpoint_magic[] = "tuberflow-fem-part-checkpoint-1";

std::string to_string(const std::set<dealii::types::boundary_id>& ids)
{
  std::ostringstream s;
  s << "{";
  for (auto it = ids.begin(); it != ids.end(); ++it)
    s << (it == ids.begin() ? "" : ", ") << static_cast<unsigned int>(*it);
  s << "}";
  return s.str();
}
} // namespace

fem::GeneralizedAlphaCoefficients PartSetup::coefficients() const
{
  return parameters.time.scheme == fem::TimeScheme::newmark
           ? fem::GeneralizedAlphaCoefficients::newmark_average_acceleration()
           : fem::GeneralizedAlphaCoefficients::chung_hulbert(parameters.time.rho_infinity);
}

double PartSetup::traction_factor(const double t) const
{
  return fem::ramp_factor(t, parameters.boundary.ramp_time);
}

namespace
{
/// Coupled part/Dynamics = linearised: InputError unless the part can be linearised about its
/// static start (ReplicatedElasticSolver::linearise_about).
void require_linearisable(const PartSetup& setup)
{
  const std::string key = setup.options.part_file + ": Coupled part/Dynamics";
  const fem::CaseParameters& p = setup.parameters;
  fem::require(p.materials.model == fem::MaterialModel::neo_hookean, key, "linearised",
               "nonlinear with Material model/Model = linear (that model is linear already)");
  fem::require(p.coupled.solver == fem::PartSolver::direct, key, "linearised",
               "nonlinear unless Coupled part/Solver = direct");
  fem::require(setup.dynamic() && p.time.start_from_static, key, "linearised",
               "nonlinear unless the part is dynamic with Time/Start from static solution = true "
               "(the state it is linearised about)");
  fem::require(!p.boundary.time_dependent(), key, "linearised",
               "nonlinear unless Boundary conditions/Ramp time = 0 and Hub angular velocity = 0 "
               "(Dirichlet data constant in time)");
  fem::require(!setup.options.boundary_motion || setup.options.steady_boundary_motion, key,
               "linearised", "nonlinear for a part on a moving wall (its clamp moves)");
}
} // namespace

PartSetup read_part_setup(const FemPartOptions& options)
{
  PartSetup setup;
  setup.options = options;
  setup.parameters = fem::CaseParameters::read(options.part_file);
  fem::require(options.time_step >= 0.0, "FEM part time step (dt_FEM)", options.time_step,
               "> 0 s, or 0 for the part file's Time/Time step");
  if (options.time_step > 0.0)
    setup.parameters.time.time_step = options.time_step;
  if (options.youngs_modulus)
  {
    fem::MaterialTable& materials = setup.parameters.materials.materials;
    fem::require<PartOptionError>(materials.size() == 1, "part Young's modulus",
                                  *options.youngs_modulus,
                                  "empty for " + options.part_file + ", a part of " +
                                      std::to_string(materials.size()) +
                                      " materials (the key replaces the E of a part's one material)");
    materials.begin()->second.youngs_modulus = *options.youngs_modulus;
    materials.begin()->second.validate("Material " +
                                       std::to_string(materials.begin()->first));
  }
  if (options.override_gravity)
    for (unsigned int d = 0; d < 3; ++d)
      setup.parameters.boundary.gravity[d] = options.gravity[d];
  if (!fem::TimeParameters::is_set(setup.parameters.time.time_step))
    throw fem::InputError(options.part_file +
                          ": Time/Time step is not set; it is required (> 0 s) unless the "
                          "coupling gives the FEM part's time step");
  fem::require(!options.coupled_boundary_ids.empty(), "coupled boundary ids of " + options.part_file,
               "{}", "at least one boundary id of the part");
  for (const int id : options.coupled_boundary_ids)
  {
    fem::require(id >= 0 && id <= 255, "coupled boundary ids of " + options.part_file, id,
                 "0..255");
    setup.coupled_ids.insert(static_cast<dealii::types::boundary_id>(id));
  }
  const fem::PartSolverParameters& solver = setup.parameters.coupled;
  fem::require(solver.solver != fem::PartSolver::modal ||
                 setup.parameters.materials.model == fem::MaterialModel::linear,
               options.part_file + ": Coupled part/Solver", "modal",
               "direct | iterative with Material model/Model = neo-Hookean (the modal model is "
               "linear)");
  if (solver.linearised)
    require_linearisable(setup);
  fem::require(solver.linearised || solver.relinearisation_distance == 0.0,
               options.part_file + ": Coupled part/Relinearisation distance",
               solver.relinearisation_distance, "0 unless Coupled part/Dynamics = linearised");
  return setup;
}

void validate_against_mesh(const PartSetup& setup, const dealii::Triangulation<3>& triangulation)
{
  setup.parameters.boundary.validate(triangulation);
  const std::vector<dealii::types::boundary_id> list = triangulation.get_boundary_ids();
  const std::set<dealii::types::boundary_id> mesh_ids(list.begin(), list.end());
  const std::set<dealii::types::boundary_id> dirichlet = setup.parameters.boundary.dirichlet_ids();
  std::set<dealii::types::boundary_id> allowed;
  for (const auto id : mesh_ids)
    if (dirichlet.count(id) == 0)
      allowed.insert(id);
  for (const auto id : setup.coupled_ids)
    fem::require(allowed.count(id) > 0, "coupled boundary ids of " + setup.options.part_file,
                 static_cast<unsigned int>(id),
                 "a boundary id of the mesh without a Dirichlet condition, " + to_string(allowed));
}

CheckpointWriter::CheckpointWriter(const std::string& kind) : kind_(kind) {}

void CheckpointWriter::add(const std::string& name, const std::vector<double>& values)
{
  std::string bytes(values.size() * sizeof(double), '\0');
  if (!values.empty())
    std::memcpy(bytes.data(), values.data(), bytes.size());
  records_.emplace_back(name, std::move(bytes));
}

void CheckpointWriter::add(const std::string& name, const double value)
{
  add(name, std::vector<double>{value});
}

void CheckpointWriter::add_text(const std::string& name, const std::string& text)
{
  records_.emplace_back(name, text);
}

void CheckpointWriter::write(const std::string& file) const
{
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out)
      throw std::runtime_error("coupling: cannot write the FEM checkpoint " + tmp);
    const auto put_string = [&](const std::string& s) {
      const std::uint64_t n = s.size();
      out.write(reinterpret_cast<const char*>(&n), sizeof(n));
      out.write(s.data(), static_cast<std::streamsize>(n));
    };
    put_string(checkpoint_magic);
    put_string(kind_);
    const std::uint64_t n = records_.size();
    out.write(reinterpret_cast<const char*>(&n), sizeof(n));
    for (const auto& [name, bytes] : records_)
    {
      put_string(name);
      put_string(bytes);
    }
    if (!out)
      throw std::runtime_error("coupling: writing the FEM checkpoint " + tmp + " failed");
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0)
    throw std::runtime_error("coupling: cannot rename " + tmp + " to " + file);
}

CheckpointReader::CheckpointReader(const std::string& file, const std::string& kind) : file_(file)
{
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::invalid_argument("FEM part checkpoint = '" + file +
                                "' is invalid: allowed an existing, readable checkpoint file");
  const auto get_string = [&]() {
    std::uint64_t n = 0;
    in.read(reinterpret_cast<char*>(&n), sizeof(n));
    if (!in || n > (std::uint64_t(1) << 40))
      throw std::invalid_argument("FEM part checkpoint = '" + file +
                                  "' is invalid: allowed a complete FEM part checkpoint");
    std::string s(n, '\0');
    in.read(s.data(), static_cast<std::streamsize>(n));
    if (!in)
      throw std::invalid_argument("FEM part checkpoint = '" + file +
                                  "' is invalid: allowed a complete FEM part checkpoint");
    return s;
  };
  if (get_string() != checkpoint_magic)
    throw std::invalid_argument("FEM part checkpoint = '" + file +
                                "' is invalid: allowed a file written by write_checkpoint()");
  const std::string found_kind = get_string();
  if (found_kind != kind)
    throw std::invalid_argument("FEM part checkpoint = '" + file + "' (of a " + found_kind +
                                " part) is invalid: allowed a checkpoint of a " + kind + " part");
  std::uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof(n));
  for (std::uint64_t k = 0; k < n && in; ++k)
  {
    std::string name = get_string();
    records_.emplace_back(std::move(name), get_string());
  }
}

const std::string& CheckpointReader::bytes(const std::string& name) const
{
  for (const auto& [key, bytes] : records_)
    if (key == name)
      return bytes;
  throw std::invalid_argument("FEM part checkpoint = '" + file_ + "' is invalid: it lacks '" +
                              name + "' (allowed a checkpoint of the same part file)");
}

std::vector<double> CheckpointReader::get(const std::string& name, const std::size_t size) const
{
  const std::string& b = bytes(name);
  std::vector<double> values(b.size() / sizeof(double), 0.0);
  if (!b.empty())
    std::memcpy(values.data(), b.data(), values.size() * sizeof(double));
  if (size != 0 && values.size() != size)
    throw std::invalid_argument("FEM part checkpoint = '" + file_ + "' is invalid: '" + name +
                                "' has " + std::to_string(values.size()) + " values, the part " +
                                std::to_string(size) + " (allowed a checkpoint of the same part "
                                "file and mesh)");
  return values;
}

const std::string& CheckpointReader::text(const std::string& name) const { return bytes(name); }

std::string pack_records(const std::vector<std::pair<double, std::string>>& records)
{
  std::ostringstream s;
  s << std::setprecision(17);
  for (const auto& [time, file] : records)
    s << time << ' ' << file << '\n';
  return s.str();
}

std::vector<std::pair<double, std::string>> unpack_records(const std::string& packed)
{
  std::vector<std::pair<double, std::string>> records;
  std::istringstream s(packed);
  double time = 0.0;
  std::string file;
  while (s >> time >> file)
    records.emplace_back(time, file);
  return records;
}
} // namespace tuberflow::coupling::fem_side
