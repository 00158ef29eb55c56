#include "coupling/fixed_point.h"

#include <algorithm>
#include <cstring>
#include <limits>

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
} // namespace tuberflow::coupling
