#pragma once
// A small seeded random number generator (SplitMix64) with uniform and Gaussian draws: the same
// sequence on every platform and standard library, so simulated runs repeat bit for bit.
#include <cmath>
#include <cstdint>

namespace dfg::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : s_(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniform_int(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(uniform() * (hi - lo + 1));
  }
  /// Standard normal (Box-Muller, both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform(), u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2 * 3.14159265358979323846 * u2);
    has_spare_ = true;
    return r * std::cos(2 * 3.14159265358979323846 * u2);
  }
  /// A derived, independent generator (for a separate stream of the same seed).
  Rng fork(std::uint64_t stream) { return Rng(next() ^ (stream * 0xD1B54A32D192ED03ull)); }

 private:
  std::uint64_t s_;
  double spare_ = 0;
  bool has_spare_ = false;
};

/// A 64-bit hash of a string (FNV-1a), for seeds derived from names.
inline std::uint64_t hash_name(const char* s) {
  std::uint64_t h = 1469598103934665603ull;
  for (; *s; ++s) h = (h ^ static_cast<unsigned char>(*s)) * 1099511628211ull;
  return h;
}

}  // namespace dfg::sim
