#include "dem/history.h"

#include <algorithm>
#include <numeric>

namespace tuberflow::dem
{
void HistoryRecords::sort()
{
  std::vector<std::size_t> idx(size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) {
    return owner[i] != owner[j] ? owner[i] < owner[j] : key[i] < key[j];
  });
  HistoryRecords s;
  s.width = width;
  s.owner.reserve(size()), s.key.reserve(size()), s.data.reserve(data.size());
  for (std::size_t i : idx)
    s.push_back(owner[i], key[i], data.data() + i * width);
  *this = std::move(s);
}

std::size_t HistoryRecords::find_owner(GlobalId o) const
{
  const auto it = std::lower_bound(owner.begin(), owner.end(), o);
  return it != owner.end() && *it == o ? static_cast<std::size_t>(it - owner.begin()) : size();
}
} // namespace tuberflow::dem
