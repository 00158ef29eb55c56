#pragma once
// Remembered results of pure, expensive set-up functions (restitution maps, the mean tuber's
// mass properties) for the life of the process: a sweep or a validation loop builds hundreds of
// cases in one process and would otherwise solve the same thing for each. Thread-safe; a key
// whose solve throws is not remembered.
#include <map>
#include <mutex>

namespace tuberflow::dem
{
template <class Key, class Value>
class Memo
{
public:
  /// The value for `key`, from `solve()` the first time.
  template <class Solve>
  Value get(const Key& key, Solve&& solve)
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = known_.find(key); it != known_.end())
      return it->second;
    return known_.emplace(key, solve()).first->second;
  }

private:
  std::mutex mutex_;
  std::map<Key, Value> known_;
};
} // namespace tuberflow::dem
