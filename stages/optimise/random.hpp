#pragma once
// The one random generator of an optimiser run.
//
// std::mt19937_64's output sequence is fixed by the C++ standard, but the distributions
// (std::uniform_int_distribution and friends) are not: libstdc++ and libc++ map the same bits
// to different numbers. Every draw of an optimiser therefore goes through the small mappings
// below, so that a seed gives the same run on every standard library and platform.

#include <cstdint>
#include <random>
#include <stdexcept>

namespace pipegrasp::optimise {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// A uniformly distributed integer in [0, n), n ≥ 1. Unbiased: raw draws below
  /// 2⁶⁴ mod n are rejected, so every residue has the same number of preimages.
  std::uint64_t below(std::uint64_t n) {
    if (n == 0) throw std::invalid_argument("Random::below(0)");
    const std::uint64_t threshold = (0 - n) % n;  // = 2⁶⁴ mod n
    for (;;) {
      const std::uint64_t x = engine_();
      if (x >= threshold) return x % n;
    }
  }

  /// A uniformly distributed integer in [lo, hi] (inclusive); requires lo ≤ hi.
  int between(int lo, int hi) {
    if (hi < lo) throw std::invalid_argument("Random::between: empty range");
    const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1u;
    return static_cast<int>(static_cast<std::int64_t>(lo) + static_cast<std::int64_t>(below(span)));
  }

  /// A uniformly distributed double in [0, 1), with 53 random bits.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// True with probability p (p ≤ 0: never; p ≥ 1: always).
  bool chance(double p) { return unit() < p; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace pipegrasp::optimise
