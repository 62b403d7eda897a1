// SplitMix64: a tiny, fast, fully specified pseudo-random generator, so that packings are identical on
// every platform and standard library (std::uniform_real_distribution is implementation-defined).
#ifndef MUDCRACK_SAMPLE_RNG_H_
#define MUDCRACK_SAMPLE_RNG_H_

#include <cstdint>

namespace mudcrack {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

 private:
  uint64_t state_;
};

}  // namespace mudcrack

#endif  // MUDCRACK_SAMPLE_RNG_H_
