// SplitMix64 (Steele, Lea, Flood 2014): one 64-bit mixing step, the counter-based generator under
// the synthetic dataset's seeds (synth/random.cc) and the bootstrap's resamples
// (eval/bootstrap.cc).
#pragma once

#include <cstdint>

namespace posebench {

inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace posebench
