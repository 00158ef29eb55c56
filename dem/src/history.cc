#include "dem/history.h"

#include <algorithm>
#include <numeric>

namespace tuberflow::dem
{
namespace
{
/// a[k] = a[idx[k]] through one temporary of a's size.
template <class T>
void gather(std::vector<T>& a, const std::vector<std::size_t>& idx, std::size_t width)
{
  std::vector<T> tmp(a.size());
  for (std::size_t k = 0; k < idx.size(); ++k)
    std::copy_n(a.begin() + idx[k] * width, width, tmp.begin() + k * width);
  a.swap(tmp);
}
} // namespace

void HistoryRecords::sort()
{
  const auto before = [&](std::size_t i, std::size_t j)
  { return owner[i] != owner[j] ? owner[i] < owner[j] : key[i] < key[j]; };
  // Already strictly ordered (the common case: records collected in canonical order, or a rank
  // without arrivals): a sort would give the same sequence; skip its copies.
  bool ordered = true;
  for (std::size_t i = 1; i < size() && ordered; ++i)
    ordered = before(i - 1, i);
  if (ordered)
    return;
  std::vector<std::size_t> idx(size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), before);
  // one array at a time: the peak is the index and one array, not a second set of records
  gather(owner, idx, 1);
  gather(key, idx, 1);
  gather(data, idx, static_cast<std::size_t>(width));
}

std::size_t HistoryRecords::find_owner(GlobalId o) const
{
  const auto it = std::lower_bound(owner.begin(), owner.end(), o);
  return it != owner.end() && *it == o ? static_cast<std::size_t>(it - owner.begin()) : size();
}
} // namespace tuberflow::dem
