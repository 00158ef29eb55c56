// The coupling's part of a checkpoint (CouplingObserver::save_state / resume): what a run needs,
// beyond the DEM checkpoint and the FEM part's own, to continue a coupled case bitwise.
//
// A checkpoint is written at the end of a step. From the first force evaluation on a window is
// always open there: the window that closes in a step's after_forces() opens the next one at once
// (the FEM advances to T_w+1, the surface x_w+1 is known). So the state is the same at every step:
//   - the open window: its start step, the surface at both ends and its velocity, the loads of
//     the last two windows, the predictor, the iterated scheme's accepted iterate, last trial
//     load and carry, the deflections measured at T_w+1, its partial record (timings, iterations);
//   - the exact sums of its force evaluations so far, which each rank holds for the contacts of
//     its own particles;
//   - the wall's vertices and vertex velocities as the DEM sees them at this step;
//   - run totals: the impulses handed over and received, the windows completed, the last window's
//     record and the summary.
// The sums are integers (fixed_point.h): a continuation on any rank count puts their total on
// rank 0 and zeros elsewhere, and the next reduction gives the same bits.
#include "coupling/coupling_observer.h"

#include "dem/output.h"

#include <cstdint>
#include <stdexcept>

namespace tuberflow::coupling
{
namespace
{
/// A fixed128 as four 32-bit limbs, each exact in a double (most significant first).
constexpr int limbs = 4;
constexpr int limb_bits = 32;

void append_limbs(fixed128 v, std::vector<double>& out)
{
  const auto u = static_cast<unsigned __int128>(v);
  for (int k = limbs - 1; k >= 0; --k)
    out.push_back(static_cast<double>(static_cast<std::uint32_t>(u >> (k * limb_bits))));
}

fixed128 from_limbs(const double* l)
{
  unsigned __int128 u = 0;
  for (int k = 0; k < limbs; ++k)
    u = (u << limb_bits) | static_cast<std::uint32_t>(l[k]);
  return static_cast<fixed128>(u); // two's complement
}

void append(const std::vector<dem::Vec3>& v, std::vector<double>& out)
{
  for (const auto& x : v)
    out.insert(out.end(), {x[0], x[1], x[2]});
}

void read(const double*& p, std::vector<dem::Vec3>& v)
{
  for (auto& x : v)
    x = {p[0], p[1], p[2]}, p += 3;
}

void read(const double*& p, std::vector<double>& v)
{
  for (double& x : v)
    x = *p++;
}
} // namespace

void CouplingObserver::save_state(const dem::DemSolver& solver,
                                  std::vector<dem::CheckpointTable>& tables) const
{
  if (!started_)
    throw std::logic_error("CouplingObserver::save_state before the first force evaluation");
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  dem::CheckpointTable state{checkpoint_name + "_state", 1, {}};
  if (rank == 0)
  {
    auto& o = state.rows;
    const auto& mesh = solver.walls()[wall_].mesh();
    o.insert(o.end(), {static_cast<double>(X_.size()), static_cast<double>(n_), dt_,
                       static_cast<double>(step0_), static_cast<double>(completed_),
                       max_deflection_next_, max_deformation_next_});
    o.insert(o.end(), handed_.begin(), handed_.end());
    o.insert(o.end(), on_particles_.begin(), on_particles_.end());
    for (const auto* v : {&x0_, &x1_, &vel_, &mesh.vertices, &mesh.vertex_velocities})
      append(*v, o);
    for (const auto* v : {&window_load_, &previous_load_, &next_load_, &accepted_, &carry_, &H_})
      o.insert(o.end(), v->begin(), v->end());
    pack(current_, o);
    pack(record_, o);
    summary_.pack(o);
  }
  tables.push_back(std::move(state));

  dem::CheckpointTable sums{checkpoint_name + "_window_sums", limbs, {}};
  for (const fixed128 a : acc_.nodal())
    append_limbs(a, sums.rows);
  for (const fixed128 a : acc_.total())
    append_limbs(a, sums.rows);
  append_limbs(acc_.contacts(), sums.rows);
  tables.push_back(std::move(sums));
}

void CouplingObserver::read_state_table(const std::string& checkpoint,
                                        std::vector<dem::Vec3>& vertices,
                                        std::vector<dem::Vec3>& vertex_velocities)
{
  const std::string state_table = checkpoint_name + "_state";
  const std::size_t N = X_.size(), n3 = 3 * N;
  const dem::CheckpointTable t = dem::read_checkpoint_table(checkpoint, state_table, 1);
  const double* p = t.rows.data();
  const auto mismatch = [&](const std::string& what, double theirs, double ours) {
    return std::invalid_argument("checkpoint '" + checkpoint + "' continues a coupled run whose " +
                                 what + " = " + num(theirs) + ", this case's " + num(ours) +
                                 " (allowed: a checkpoint of this case)");
  };
  if (t.rows.size() < 3)
    throw std::invalid_argument("checkpoint '" + checkpoint + "': its " + state_table +
                                " is cut (the file is corrupt)");
  if (p[0] != static_cast<double>(N))
    throw mismatch("FEM surface has nodes", p[0], static_cast<double>(N));
  if (p[1] != static_cast<double>(n_))
    throw mismatch(coupling_section + "/ratio", p[1], static_cast<double>(n_));
  if (p[2] != dt_)
    throw mismatch("DEM time step [s]", p[2], dt_);
  std::vector<double> probe;
  pack(WindowRecord{}, probe);
  const std::size_t record_size = probe.size();
  probe.clear();
  summary_.pack(probe);
  const std::size_t expected = 7 + 6 + 5 * n3 + 6 * n3 + 2 * record_size + probe.size();
  if (t.rows.size() != expected)
    throw std::invalid_argument("checkpoint '" + checkpoint + "': its " + state_table + " has " +
                                std::to_string(t.rows.size()) + " values, this case needs " +
                                std::to_string(expected) + " (the file is corrupt)");
  p += 3;
  step0_ = static_cast<long long>(*p++);
  completed_ = static_cast<long long>(*p++);
  max_deflection_next_ = *p++;
  max_deformation_next_ = *p++;
  for (double& x : handed_)
    x = *p++;
  for (double& x : on_particles_)
    x = *p++;
  vertices.resize(N), vertex_velocities.resize(N);
  for (auto* v : {&x0_, &x1_, &vel_, &vertices, &vertex_velocities})
    read(p, *v);
  for (auto* v : {&window_load_, &previous_load_, &next_load_, &accepted_, &carry_, &H_})
    read(p, *v);
  current_ = unpack_record(p);
  record_ = unpack_record(p);
  summary_.unpack(p);
}

void CouplingObserver::read_window_sums(const std::string& checkpoint)
{
  // The total of every rank's part on rank 0 (integer sums, so the next reduction is the same at
  // any rank count), zeros elsewhere.
  const std::string sums_table = checkpoint_name + "_window_sums";
  const std::size_t n3 = 3 * X_.size();
  const dem::CheckpointTable sums = dem::read_checkpoint_table(checkpoint, sums_table, limbs);
  const std::size_t per_rank = n3 + 4;
  if (sums.rows.empty() || sums.rows.size() % (limbs * per_rank) != 0)
    throw std::invalid_argument("checkpoint '" + checkpoint + "': its " + sums_table + " has " +
                                std::to_string(sums.rows.size() / limbs) +
                                " values, not a multiple of " + std::to_string(per_rank) +
                                " (the file is corrupt or of another surface)");
  acc_.clear();
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  if (rank != 0)
    return;
  for (std::size_t b = 0; b < sums.rows.size(); b += limbs * per_rank)
  {
    const double* l = sums.rows.data() + b;
    for (std::size_t k = 0; k < n3; ++k, l += limbs)
      acc_.nodal()[k] += from_limbs(l);
    for (int d = 0; d < 3; ++d, l += limbs)
      acc_.total()[d] += from_limbs(l);
    acc_.contacts() += static_cast<long long>(from_limbs(l));
  }
}

void CouplingObserver::resume(dem::DemSolver& solver, std::size_t wall,
                              const std::string& checkpoint, const std::string& fem_checkpoint)
{
  check_wall_and_steps(solver, wall);
  dt_ = solver.parameters().time_step;
  comm_ = solver.comm();
  wall_ = wall;
  std::vector<dem::Vec3> vertices, vertex_velocities;
  read_state_table(checkpoint, vertices, vertex_velocities);
  const long long r = solver.step_count() - step0_;
  if (r < 0 || r >= n_)
    throw std::invalid_argument("checkpoint '" + checkpoint + "': the open coupling window " +
                                "starts at step " + std::to_string(step0_) + ", the DEM is at " +
                                std::to_string(solver.step_count()) + " (the file is corrupt)");
  // The FEM part is at the open window's end T_w+1 = t + (n - r) dt.
  fem_.read_checkpoint(fem_checkpoint);
  const double T_end = solver.time() + static_cast<double>(n_ - r) * dt_;
  if (std::abs(fem_.time() - T_end) > time_tolerance * static_cast<double>(n_) * dt_)
    throw std::invalid_argument("checkpoint '" + checkpoint + "': the FEM part's checkpoint is " +
                                "at t = " + num(fem_.time()) + " s, the coupling's open window " +
                                "ends at " + num(T_end) +
                                " s (the two files are not of the same stop)");
  read_window_sums(checkpoint);

  dem::Wall& w = solver.walls()[wall_];
  w.record_mesh_hits = true;
  w.set_vertices(vertices, vertex_velocities);
  vel_applied_to_ = nullptr; // the next step copies vel_ into the mesh
  update_motion();
  started_ = true;
  window_start_ = clock::now();
  solver.add_observer(*this);
}
} // namespace tuberflow::coupling
