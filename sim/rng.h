// sim/rng.h — PCG32 (O'Neill), the sim's only source of randomness. Internal to sim/.
#pragma once
#include <cstdint>

#include "sim.h"

namespace rad::sim {

inline Rng seedRng(std::uint64_t seed, std::uint64_t stream) {
  Rng rng{0u, (stream << 1u) | 1u};
  rng.state = rng.state * 6364136223846793005ull + rng.inc;
  rng.state += seed;
  rng.state = rng.state * 6364136223846793005ull + rng.inc;
  return rng;
}

inline std::uint32_t nextU32(Rng& rng) {
  const std::uint64_t old = rng.state;
  rng.state = old * 6364136223846793005ull + rng.inc;
  const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
  const auto rot = static_cast<std::uint32_t>(old >> 59u);
  return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

// Uniform in [0, 1): 24 random mantissa bits, so the conversion is exact.
inline float nextUnit(Rng& rng) { return static_cast<float>(nextU32(rng) >> 8u) * 0x1.0p-24f; }

// Uniform in [-1, 1).
inline float nextSigned(Rng& rng) { return nextUnit(rng) * 2.0f - 1.0f; }

}  // namespace rad::sim
