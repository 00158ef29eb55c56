#pragma once
// Gathering a few values from every rank (ids of removed particles, recorded events, accepted
// pairs): the one MPI_Allgather + MPI_Allgatherv of the project.
#include <mpi.h>

#include <vector>

namespace tuberflow::dem
{
template <class T>
MPI_Datatype mpi_type();
template <>
inline MPI_Datatype mpi_type<double>() { return MPI_DOUBLE; }
template <>
inline MPI_Datatype mpi_type<long>() { return MPI_LONG; }
template <>
inline MPI_Datatype mpi_type<long long>() { return MPI_LONG_LONG; }

/// Collective: the values of all ranks, in rank order, on every rank.
template <class T>
std::vector<T> allgather(const std::vector<T>& local, MPI_Comm comm)
{
  int n_ranks = 1;
  MPI_Comm_size(comm, &n_ranks);
  const int n = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(n_ranks)), offsets(counts.size(), 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (std::size_t r = 1; r < counts.size(); ++r)
    offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<T> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(local.data(), n, mpi_type<T>(), all.data(), counts.data(), offsets.data(), mpi_type<T>(), comm);
  return all;
}
} // namespace tuberflow::dem
