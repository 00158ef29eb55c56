#pragma once
// Output: particle snapshots in HDF5 with an XDMF index (ParaView: open particles.xdmf),
// checkpoint/restart in HDF5, and file helpers that never leave half-written files (write to
// NAME.part, rename when complete).
#include "dem/solver.h"

#include <mpi.h>

#include <string>
#include <vector>

namespace tuberflow::dem
{
/// Collective: writes the owned particles of all ranks to `filename` (parallel HDF5).
void write_snapshot(const DemSolver& s, const std::string& filename);

/// Rank 0 keeps the list of snapshots and rewrites the XDMF temporal collection atomically.
class XdmfIndex
{
public:
  explicit XdmfIndex(std::string filename) : filename_(std::move(filename)) {}
  void add(double time, const std::string& h5_basename, long n_particles);
  void write() const;

private:
  struct Entry
  {
    double time;
    std::string file;
    long n;
  };
  std::string filename_;
  std::vector<Entry> entries_;
};

/// State of the layers above the DEM that a continuation needs besides the solver's (a sensor's
/// recorded events, a tracker's list): `cols` values per row, every rank contributing its own rows
/// (all in the same order of tables on every rank). Stored as dataset "state/<name>".
struct CheckpointTable
{
  std::string name;
  int cols = 1;
  std::vector<double> rows; ///< row-major, rows.size() a multiple of cols (ids < 2^53 fit)
};

/// Collective: the complete restartable state (particles incl. forces, contact histories, step,
/// removed counts per sink) and the tables of `extra`.
void write_checkpoint(const DemSolver& s, const std::string& filename,
                      const std::vector<CheckpointTable>& extra = {});

/// Every rank: all rows (those of every rank that wrote it, in rank order) of the table `name`
/// of a checkpoint. Throws std::invalid_argument if the file or the table is missing, or the table
/// has not `cols` columns.
CheckpointTable read_checkpoint_table(const std::string& filename, const std::string& name, int cols);

/// Collective: reads a checkpoint into a constructed (not yet set up) solver. Throws
/// std::invalid_argument if the file is missing or its history layout does not match the model.
void read_checkpoint(DemSolver& s, const std::string& filename);

/// How a checkpoint becomes the initial state of a different machine (import), e.g. the Paper 2
/// agglomerate, generated in its trough, placed at a separator's inlet.
struct ImportOptions
{
  Vec3 shift;                    ///< added to every position (spheres and clump centres) [m]
  Vec3 velocity;                 ///< added to every velocity (spheres and clumps) [m/s]
  bool reset_time = true;        ///< start at step 0 (t = 0) with no removed particles counted
  bool drop_wall_history = true; ///< the walls differ: no wall contact state carries over
  bool check_time_step = false;  ///< require the checkpoint's time step (a continuation does)
};

/// Collective: read_checkpoint with `options` applied. Particle and clump states, pair histories
/// (contacts and bonds, translation invariant) and the bond counters (formed, broken per class)
/// are kept. The shifted particles must lie inside the solver's domain (std::invalid_argument
/// otherwise, naming the first one outside).
void read_checkpoint(DemSolver& s, const std::string& filename, const ImportOptions& options);

/// Particle state of a checkpoint, sorted by global id (for comparisons).
struct StateTable
{
  std::vector<long long> gid;
  std::vector<double> x, v, w; ///< 3 per particle
  long long step = 0;
};
StateTable read_state(const std::string& checkpoint_file);

/// Renames `filename + ".part"` to `filename` (POSIX rename is atomic).
void commit_file(const std::string& filename);
} // namespace tuberflow::dem
