// A fixed, seeded pseudo-random generator (SplitMix64) and a lattice hash built on it, so the
// generated scenes are byte-identical on every run: no clock, no std::random_device, and no
// standard distribution whose output differs between library implementations.
#pragma once

#include <cstdint>

namespace scenes {

// SplitMix64's output function: a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    return mix64(state_);
  }
  // Uniform in [0, 1): the top 24 bits, so every value is exactly representable as a float.
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n).
  int below(int n) { return static_cast<int>((next() >> 33) % static_cast<std::uint64_t>(n)); }

 private:
  std::uint64_t state_;
};

// A value in [0, 1) for integer lattice coordinates (procedural textures).
inline float lattice_hash(int x, int y, std::uint64_t seed) {
  const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) |
                            static_cast<std::uint32_t>(y);
  return static_cast<float>(mix64(key ^ mix64(seed)) >> 40) * (1.0f / 16777216.0f);
}

}  // namespace scenes
