#pragma once
// Ghost exchange and migration over MPI. Migration moves owned particles (with their contact
// history and bond records) to the rank whose box contains them; ghost construction copies every owned
// particle within `cutoff` of another rank's box, or of this rank's box through a periodic
// boundary, as a ghost there; ghost updates refresh x, v, omega every step in the same order.
// All traffic is point to point between geometric neighbours (no all-to-all collective): see
// sparse_exchange() and neighbours().
#include "dem/domain.h"
#include "dem/history.h"
#include "dem/particles.h"

#include <mpi.h>

#include <cstdint>
#include <utility>
#include <vector>

namespace tuberflow::dem
{
/// Exchanges variable-length buffers of doubles: out[r] goes to rank r (empty: nothing is sent),
/// the result holds what arrived, in rank order; recv_counts per rank. Only ranks with data
/// exchange messages (sparse_exchange below); a closing barrier separates consecutive calls.
std::vector<double> exchange_buffers(const std::vector<std::vector<double>>& out, MPI_Comm comm,
                                     std::vector<int>& recv_counts);

/// Point-to-point traffic of a rank (what the scaling model needs; see tests/benchmarks).
struct HaloTraffic
{
  std::int64_t rebuild_messages = 0; ///< messages sent by migrations and ghost builds
  std::int64_t rebuild_bytes = 0;    ///< payload bytes of those
  std::int64_t update_messages = 0;  ///< messages sent by ghost updates (every step)
  std::int64_t update_bytes = 0;     ///< payload bytes of those
  std::int64_t migrated = 0;         ///< owned particles sent to another rank
};

/// Sparse data exchange without any all-to-all (the NBX protocol of Hoefler, Siebert & Lumsdaine,
/// "Scalable communication protocols for dynamic sparse data exchange", PPoPP 2010): synchronous
/// sends to the ranks that have data, receives of whatever arrives, and a non-blocking barrier
/// entered once this rank's sends are matched; when the barrier completes every message has been
/// received. Messages per rank: its destinations + the barrier's O(log P). `tag` must differ
/// between two consecutive calls on one communicator (a fast rank's next message must not be
/// taken for this call's). Returns the arrivals as (source rank, data), sorted by source; adds the
/// sends to `traffic` (messages, bytes) if given.
std::vector<std::pair<int, std::vector<double>>>
sparse_exchange(const std::vector<std::pair<int, std::vector<double>>>& out, MPI_Comm comm, int tag,
                std::int64_t* messages = nullptr, std::int64_t* bytes = nullptr);

class Halo
{
public:
  explicit Halo(MPI_Comm comm);

  /// Wraps periodic positions, drops particles that left the (non-periodic) box and sends every
  /// owned particle with its records to its owner rank. Returns the number dropped on this rank.
  /// Owned particles are sorted by gid afterwards; records sorted by (owner, key).
  /// `member_dest` (optional, per owned particle): destination rank of clump members (-1: drop),
  /// decided by their clump; members are never wrapped on their own. `dropped_ids` (optional):
  /// the global ids of the dropped particles are appended.
  std::size_t migrate(ParticleStore& p, std::vector<HistoryRecords*> records, const Domain& domain,
                      const Decomposition& dec, const std::vector<int>& member_dest = {},
                      std::vector<GlobalId>* dropped_ids = nullptr);

  /// Removes old ghosts and creates new ones (sorted by gid, image). Finds the geometric
  /// neighbours first (neighbours()), and talks to nobody else.
  void build_ghosts(ParticleStore& p, const Domain& domain, const Decomposition& dec, double cutoff);

  /// Refreshes ghost positions, velocities and angular velocities from their owners.
  void update_ghosts(ParticleStore& p);

  /// Sparse exchange among this halo's ranks (alternating tags, see sparse_exchange); out[r] to r.
  std::vector<double> exchange(const std::vector<std::vector<double>>& out, std::vector<int>& recv_counts);

  /// (rank, periodic image) whose box lies within `cutoff` of `extent` (a box holding all of
  /// `rank`'s owned particles) shifted by the image (image code (ix+1)*9 + (iy+1)*3 + (iz+1),
  /// 13: no shift), sorted by (image, rank); without (rank, 13). Only these can receive a ghost
  /// from `rank`.
  static std::vector<std::pair<int, int>> neighbours(const Domain& domain, const Decomposition& dec,
                                                     const Box& extent, int rank, double cutoff);

  MPI_Comm comm() const { return comm_; }
  const HaloTraffic& traffic() const { return traffic_; }
  /// Ranks this rank exchanges ghost updates with (sorted; may include itself for periodic images).
  std::vector<int> ghost_peers() const;

private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  int exchange_count_ = 0; ///< parity picks the tag of the next sparse exchange
  struct Link
  {
    int rank;
    std::vector<std::uint32_t> send; ///< owned local indices to send, in order
    std::vector<std::uint32_t> recv; ///< ghost slots to fill, in order of arrival
  };
  std::vector<Link> links_; ///< one per peer rank with traffic (self for periodic images)
  std::vector<int> near_ranks_; ///< distinct ranks of the last neighbours() (migration candidates)
  std::vector<std::vector<double>> sendbuf_, recvbuf_;
  std::vector<MPI_Request> requests_;
  HaloTraffic traffic_;
};
} // namespace tuberflow::dem
