// A small seeded random generator with a fixed algorithm (SplitMix64), so a seed gives the
// same bodies on every platform and standard library (std:: distributions do not).
#pragma once

#include <cstdint>

namespace bodyskel {

// Mixes a 64-bit value into a well-spread one; also used to derive sub-seeds.
inline uint64_t mix_seed(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Independent stream number `stream` of `seed`.
inline uint64_t sub_seed(uint64_t seed, uint64_t stream) { return mix_seed(seed ^ mix_seed(stream + 0x51ed2701u)); }

class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ull;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 24 random bits (exact in float).
  float unit() { return float(next() >> 40) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * unit(); }
  // Uniform integer in [0, n).
  uint32_t below(uint32_t n) { return uint32_t((next() >> 32) * n >> 32); }
  bool chance(float p) { return unit() < p; }
  // Approximately normal (mean 0, sd 1): sum of four uniforms, bounded by +-3.46.
  float normal() { return (unit() + unit() + unit() + unit() - 2.0f) * 1.7320508f; }

 private:
  uint64_t state_;
};

}  // namespace bodyskel
