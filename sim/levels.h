// sim/levels.h — the six brick arrangements. Internal to sim/.
#pragma once
#include <cstdint>

#include "sim.h"

namespace rad::sim {

// Fills every brick slot for `level` (0..kLevelCount-1): position, hit points (0 = empty slot) and colour.
void fillBricks(std::array<Brick, kBrickSlots>& bricks, std::uint32_t level);

// Packs 8-bit colour channels little-endian into one word (R in the low byte).
constexpr std::uint32_t packRgba(std::uint32_t r, std::uint32_t g, std::uint32_t b, std::uint32_t a = 255u) {
  return r | (g << 8u) | (b << 16u) | (a << 24u);
}

}  // namespace rad::sim
