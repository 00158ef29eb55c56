#include "coupling/fixed_point.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace tuberflow::coupling
{
namespace
{
/// inout[k] += in[k] as 128-bit two's complement integers. MPI's buffers need not be 16-byte
/// aligned, hence the copies.
void sum_fixed128(void* in, void* inout, int* len, MPI_Datatype*)
{
  auto* a = static_cast<const unsigned char*>(in);
  auto* b = static_cast<unsigned char*>(inout);
  for (int k = 0; k < *len; ++k)
  {
    unsigned __int128 x, y;
    std::memcpy(&x, a + 16 * k, 16);
    std::memcpy(&y, b + 16 * k, 16);
    y += x;
    std::memcpy(b + 16 * k, &y, 16);
  }
}
} // namespace

FixedSum::FixedSum()
{
  static_assert(sizeof(fixed128) == 16, "fixed128 must be 16 bytes");
  MPI_Type_contiguous(2, MPI_INT64_T, &type_);
  MPI_Type_commit(&type_);
  MPI_Op_create(&sum_fixed128, /*commute=*/1, &op_);
}

FixedSum::~FixedSum()
{
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized)
    return;
  MPI_Op_free(&op_);
  MPI_Type_free(&type_);
}

void FixedSum::allreduce(fixed128* data, std::size_t count, MPI_Comm comm) const
{
  constexpr std::size_t chunk = std::numeric_limits<int>::max() / 2;
  for (std::size_t begin = 0; begin < count; begin += chunk)
  {
    const int n = static_cast<int>(std::min(chunk, count - begin));
    MPI_Allreduce(MPI_IN_PLACE, data + begin, n, type_, op_, comm);
  }
}
void FixedSum::allreduce_sparse(std::vector<fixed128>& data, MPI_Comm comm)
{
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  if (ranks == 1)
    return;
  if (data.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error("FixedSum::allreduce_sparse: more than 2^31 values");
  index_.clear(), value_.clear();
  for (std::size_t k = 0; k < data.size(); ++k)
    if (data[k] != 0)
      index_.push_back(static_cast<std::int32_t>(k)), value_.push_back(data[k]);
  const int mine = static_cast<int>(index_.size());
  counts_.resize(ranks), displs_.resize(ranks), byte_counts_.resize(ranks), byte_displs_.resize(ranks);
  MPI_Allgather(&mine, 1, MPI_INT, counts_.data(), 1, MPI_INT, comm);
  long long total = 0;
  for (int r = 0; r < ranks; ++r)
  {
    displs_[r] = static_cast<int>(total);
    total += counts_[r];
  }
  if (16 * total > std::numeric_limits<int>::max())
    throw std::length_error("FixedSum::allreduce_sparse: too many nonzero values");
  for (int r = 0; r < ranks; ++r)
    byte_counts_[r] = 16 * counts_[r], byte_displs_[r] = 16 * displs_[r];
  all_index_.resize(static_cast<std::size_t>(total));
  all_value_.resize(static_cast<std::size_t>(total));
  MPI_Allgatherv(index_.data(), mine, MPI_INT32_T, all_index_.data(), counts_.data(),
                 displs_.data(), MPI_INT32_T, comm);
  MPI_Allgatherv(value_.data(), 16 * mine, MPI_BYTE, all_value_.data(), byte_counts_.data(),
                 byte_displs_.data(), MPI_BYTE, comm);
  std::fill(data.begin(), data.end(), fixed128(0));
  for (std::size_t e = 0; e < all_index_.size(); ++e)
    data[static_cast<std::size_t>(all_index_[e])] += all_value_[e];
}
} // namespace tuberflow::coupling
