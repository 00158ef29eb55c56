#pragma once
// Contact history in transit. Between rebuilds a contact's state lives next to the contact (in the
// pair list or in a wall's history list); at a rebuild every owned particle takes its contacts'
// states along as records keyed by (owner global id, partner key) so they survive reordering,
// migration to another rank and checkpoints. The key is the partner's global id for particle
// pairs and (wall index << 32 | element) for walls. A pair's state includes its parallel bond
// (dem/bonds.h) when bonds are enabled; wall contacts carry only the contact law's history.
#include "dem/particles.h"

#include <cstdint>
#include <vector>

namespace tuberflow::dem
{
struct HistoryRecords
{
  int width = 0;
  std::vector<GlobalId> owner;
  std::vector<std::int64_t> key;
  std::vector<double> data;

  std::size_t size() const { return owner.size(); }
  void clear() { owner.clear(), key.clear(), data.clear(); }
  void push_back(GlobalId o, std::int64_t k, const double* h)
  {
    owner.push_back(o), key.push_back(k);
    data.insert(data.end(), h, h + width);
  }
  /// Sorts by (owner, key) so that a particle's records are contiguous and findable.
  void sort();
  /// First record of `o` (records must be sorted), or size() if none.
  std::size_t find_owner(GlobalId o) const;
};

inline std::int64_t wall_key(int wall, std::int32_t element)
{
  return (static_cast<std::int64_t>(wall) << 32) | static_cast<std::uint32_t>(element);
}
} // namespace tuberflow::dem
