#pragma once
// What one step's frame gave to whoever computed it first, for others that
// would compute the same (a wrapper and the agent it wraps both describe the
// frame's keypoints). An entry's key names how it was computed, so equal keys
// mean equal values; a memo lives for one step's observation only.
#include <any>
#include <cstddef>
#include <map>
#include <string>
#include <utility>

namespace navbench {

class FrameMemo {
 public:
  /// The value stored under `key`, or null (none, or one of another type).
  template <typename T>
  const T* find(const std::string& key) const {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : std::any_cast<T>(&it->second);
  }
  template <typename T>
  T* find(const std::string& key) {
    const auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : std::any_cast<T>(&it->second);
  }
  template <typename T>
  T& put(const std::string& key, T value) {
    std::any& slot = entries_[key];
    slot = std::move(value);
    return *std::any_cast<T>(&slot);
  }
  size_t size() const { return entries_.size(); }

 private:
  std::map<std::string, std::any> entries_;
};

}  // namespace navbench
