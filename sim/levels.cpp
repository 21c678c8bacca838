// sim/levels.cpp — six arrangements with different complexity curves: a full wall that thins evenly, a pyramid that
// empties from the top, a checkerboard of hard bricks, a diamond, columns with an armoured roof and a fortress whose
// core survives longest. '.' is an empty slot, '1'..'3' a brick with that many hit points.
#include "levels.h"

namespace rad::sim {
namespace {

struct Level {
  const char* rows[kBrickRows];             // top row first
  std::uint32_t palette[kBrickRows];        // one neon colour per row
};

constexpr Level kLevels[kLevelCount] = {
    {{"1111111111", "1111111111", "1111111111", "1111111111", "1111111111", "1111111111", "1111111111", "1111111111"},
     {packRgba(255, 40, 90), packRgba(255, 110, 30), packRgba(255, 220, 40), packRgba(80, 255, 90),
      packRgba(30, 230, 255), packRgba(60, 110, 255), packRgba(170, 70, 255), packRgba(255, 60, 220)}},
    {{"....22....", "...2112...", "...1111...", "..111111..", "..111111..", ".11111111.", ".11111111.", "1111111111"},
     {packRgba(255, 255, 255), packRgba(255, 80, 200), packRgba(255, 80, 200), packRgba(200, 90, 255),
      packRgba(200, 90, 255), packRgba(90, 120, 255), packRgba(90, 120, 255), packRgba(40, 220, 255)}},
    {{"2.2.2.2.2.", ".1.1.1.1.1", "2.2.2.2.2.", ".1.1.1.1.1", "2.2.2.2.2.", ".1.1.1.1.1", "2.2.2.2.2.", ".1.1.1.1.1"},
     {packRgba(255, 50, 50), packRgba(255, 230, 230), packRgba(255, 50, 50), packRgba(255, 230, 230),
      packRgba(255, 50, 50), packRgba(255, 230, 230), packRgba(255, 50, 50), packRgba(255, 230, 230)}},
    {{"....11....", "...1221...", "..122221..", ".12233221.", ".12233221.", "..122221..", "...1221...", "....11...."},
     {packRgba(40, 255, 180), packRgba(40, 255, 180), packRgba(40, 200, 255), packRgba(255, 200, 40),
      packRgba(255, 200, 40), packRgba(40, 200, 255), packRgba(40, 255, 180), packRgba(40, 255, 180)}},
    {{"3333333333", "1.1.11.1.1", "1.1.11.1.1", "1.1.11.1.1", "1.1.11.1.1", "1.1.11.1.1", "1.1.11.1.1", "2.2.22.2.2"},
     {packRgba(230, 230, 255), packRgba(255, 120, 40), packRgba(255, 150, 40), packRgba(255, 180, 40),
      packRgba(255, 210, 40), packRgba(255, 240, 40), packRgba(220, 255, 40), packRgba(120, 255, 60)}},
    {{"3333333333", "3........3", "3.111111.3", "3.122221.3", "3.122221.3", "3.111111.3", "3........3", "3333333333"},
     {packRgba(120, 140, 255), packRgba(120, 140, 255), packRgba(255, 70, 120), packRgba(255, 170, 60),
      packRgba(255, 170, 60), packRgba(255, 70, 120), packRgba(120, 140, 255), packRgba(120, 140, 255)}},
};

// Brick grid: 10 columns 3.8 units apart centred on x = 0; rows 1.6 units apart, the top row at y = 13.
constexpr float kColumnSpacing = 3.8f;
constexpr float kLeftColumnX = -17.1f;
constexpr float kRowSpacing = 1.6f;
constexpr float kTopRowY = 13.0f;

}  // namespace

void fillBricks(std::array<Brick, kBrickSlots>& bricks, std::uint32_t level) {
  const Level& layout = kLevels[level % kLevelCount];
  for (int row = 0; row < kBrickRows; ++row) {
    for (int column = 0; column < kBrickColumns; ++column) {
      Brick& brick = bricks[static_cast<std::size_t>(row * kBrickColumns + column)];
      const char cell = layout.rows[row][column];
      brick.x = kLeftColumnX + kColumnSpacing * static_cast<float>(column);
      brick.y = kTopRowY - kRowSpacing * static_cast<float>(row);
      brick.hits = (cell >= '1' && cell <= '3') ? static_cast<std::uint32_t>(cell - '0') : 0u;
      brick.colour = layout.palette[row];
    }
  }
}

}  // namespace rad::sim
