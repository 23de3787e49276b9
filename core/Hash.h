#pragma once
// FNV-1a 64-bit hashing: stable across platforms and runs, for seeds derived
// from names and for fingerprints of datasets and files (not cryptographic).
#include <cstdint>
#include <string_view>

namespace navbench {

constexpr uint64_t kFnvOffset = 14695981039346656037ull;  // 0xcbf29ce484222325
constexpr uint64_t kFnvPrime = 1099511628211ull;

/// Continues an FNV-1a hash `h` over the bytes of `data`.
inline uint64_t fnv1a(std::string_view data, uint64_t h = kFnvOffset) {
  for (unsigned char c : data) {
    h ^= c;
    h *= kFnvPrime;
  }
  return h;
}

/// Incremental FNV-1a over a sequence of fields; each field is followed by a
/// separator byte so ("ab", "c") and ("a", "bc") hash differently.
class Fnv1a {
 public:
  Fnv1a& add(std::string_view field) {
    h_ = fnv1a(field, h_);
    h_ ^= 0xff;
    h_ *= kFnvPrime;
    return *this;
  }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = kFnvOffset;
};

}  // namespace navbench
