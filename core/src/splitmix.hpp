// The random numbers of the core's seeded choices.
#pragma once

#include <cstdint>

namespace connect2d::detail {

// SplitMix64 (Steele, Lea and Flood): small and fully specified, so that every seeded choice is the
// same on every platform (std::shuffle and the standard distributions are not).
struct SplitMix64 {
  std::uint64_t state;

  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // In [0, bound), as the remainder.
  std::uint64_t below(std::uint64_t bound) { return next() % bound; }
  // In [0, 1), from 53 random bits.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

}  // namespace connect2d::detail
