#pragma once
// Ghost exchange and migration over MPI. Migration moves owned particles (with their contact
// history and bond records) to the rank whose box contains them; ghost construction copies every owned
// particle within `cutoff` of another rank's box, or of this rank's box through a periodic
// boundary, as a ghost there; ghost updates refresh x, v, omega every step in the same order.
#include "dem/domain.h"
#include "dem/history.h"
#include "dem/particles.h"

#include <mpi.h>

#include <vector>

namespace tuberflow::dem
{
/// Exchanges variable-length buffers of doubles with every rank of comm (counts, then data);
/// out[r] goes to rank r, the result holds what arrived, in rank order; recv_counts per rank.
std::vector<double> exchange_buffers(const std::vector<std::vector<double>>& out, MPI_Comm comm,
                                     std::vector<int>& recv_counts);

class Halo
{
public:
  explicit Halo(MPI_Comm comm);

  /// Wraps periodic positions, drops particles that left the (non-periodic) box and sends every
  /// owned particle with its records to its owner rank. Returns the number dropped on this rank.
  /// Owned particles are sorted by gid afterwards; records sorted by (owner, key).
  /// `member_dest` (optional, per owned particle): destination rank of clump members (-1: drop),
  /// decided by their clump; members are never wrapped on their own.
  std::size_t migrate(ParticleStore& p, std::vector<HistoryRecords*> records, const Domain& domain,
                      const Decomposition& dec, const std::vector<int>& member_dest = {});

  /// Removes old ghosts and creates new ones (sorted by gid, image).
  void build_ghosts(ParticleStore& p, const Domain& domain, const Decomposition& dec, double cutoff);

  /// Refreshes ghost positions, velocities and angular velocities from their owners.
  void update_ghosts(ParticleStore& p);

  MPI_Comm comm() const { return comm_; }

private:
  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  struct Link
  {
    int rank;
    std::vector<std::uint32_t> send; ///< owned local indices to send, in order
    std::vector<std::uint32_t> recv; ///< ghost slots to fill, in order of arrival
  };
  std::vector<Link> links_; ///< one per peer rank with traffic (self for periodic images)
  std::vector<std::vector<double>> sendbuf_, recvbuf_;
  std::vector<MPI_Request> requests_;
};
} // namespace tuberflow::dem
