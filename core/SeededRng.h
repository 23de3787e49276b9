#pragma once
// A tiny seeded random source whose output is identical on every platform:
// std::mt19937_64 is specified bit-exactly by the standard, and the mappings
// below (unlike std::uniform_*_distribution) are our own, so the same seed
// gives byte-identical homes and textures everywhere.
#include <cmath>
#include <cstdint>
#include <random>

namespace navbench {

/// splitmix64 finaliser: turns (seed, salt) pairs into well-mixed sub-seeds.
/// The one seed mixer of navbench (scenes, episodes and the evaluator use it).
inline uint64_t mixSeed(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Explicitly seeded generator with portable uniform mappings.
class SeededRng {
 public:
  explicit SeededRng(uint64_t seed) : engine_(mixSeed(seed)) {}

  /// Raw 64 bits.
  uint64_t next() { return engine_(); }
  /// Uniform in [0, 1), 53 bits of precision.
  double unit() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in [lo, hi).
  float uniform(float lo, float hi) { return lo + static_cast<float>(unit()) * (hi - lo); }
  /// Uniform integer in [lo, hi] (inclusive); lo <= hi.
  int range(int lo, int hi) {
    const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
    return lo + static_cast<int>(engine_() % span);
  }
  /// True with probability p.
  bool chance(double p) { return unit() < p; }
  /// A fresh sub-seed (for independent streams: one texture, one room).
  uint64_t fork() { return mixSeed(engine_()); }
  /// Standard normal sample (Box-Muller on our own uniforms, so it is the same
  /// on every platform, unlike std::normal_distribution). Two draws a call.
  double normal() {
    const double u1 = 1.0 - unit();  // (0, 1]: log is finite
    const double u2 = unit();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::mt19937_64 engine_;
};

/// Uniform double in [0, 1) from the raw 64-bit engine output (53 bits), the
/// same on every platform.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

/// Uniform integer in [0, n) from the raw engine output (n > 0), the same on
/// every platform (Lemire's multiply-shift: bias < n / 2^64).
inline uint64_t uniformIndex(std::mt19937_64& rng, uint64_t n) {
  return static_cast<uint64_t>((static_cast<unsigned __int128>(rng()) * n) >> 64);
}

}  // namespace navbench
