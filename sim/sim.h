// sim/sim.h — the deterministic Breakout simulation (docs/RULES.md, "The game"). Public interface of the `radiance_sim` target.
//
//   Constants ........ fixed numbers of the game; changing one changes the sim's semantics
//   Inputs ........... one Input per tick: a mask of buttons held or pressed during that tick
//   State ............ everything a tick depends on; plain data, no pointers, canonical byte layout
//   Stepping ......... makeInitialState(), step()
//   Hashing / IO ..... per-part and whole-state hashes, keyframe (de)serialization
//   Queries .......... counts the renderers and the benchmark read
//
// A tick depends only on the previous state and that tick's input: no wall clock, no unordered iteration, no libm
// transcendental functions, float32 built without contraction. The debris update is shared with the GPU
// (shade/debris.h).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "base/limits.h"
#include "shade/world.h"

namespace rad::sim {

// ---- Constants ---------------------------------------------------------------------------------------------------

// Bump whenever a rule, constant or order of operations changes what a tick computes. Traces record it; a trace
// recorded under another sim-semantics version is refused rather than replayed into a false desync.
inline constexpr std::uint32_t kSimSemanticsVersion = 1;

inline constexpr int kTicksPerSecond = limits::kTicksPerSecond;
inline constexpr int kMaxBalls = static_cast<int>(shade::MAX_BALLS);
inline constexpr int kBrickColumns = 10;
inline constexpr int kBrickRows = 8;
inline constexpr int kBrickSlots = kBrickColumns * kBrickRows;
inline constexpr int kLevelCount = 6;
inline constexpr int kDebrisPerBrick = 8;
inline constexpr std::uint32_t kMinDebrisCap = limits::kMinDebrisCap;
inline constexpr std::uint32_t kMaxDebrisCap = limits::kMaxDebrisCap;
inline constexpr std::uint32_t kDebrisCapStep = limits::kDebrisCapStep;
inline constexpr std::uint32_t kDefaultDebrisCap = limits::kDefaultDebrisCap;
static_assert(kMaxDebrisCap == shade::MAX_DEBRIS);

inline constexpr float kAutoplayGain = 0.2f;      // autoplay closes 20 % of the paddle-ball gap per tick
inline constexpr float kPaddleManualSpeed = 0.6f;  // units per tick while left/right is held
inline constexpr float kBallSpeed = 0.36f;         // units per tick
inline constexpr int kAutoLaunchTicks = 45;        // autoplay launches a held ball after this many ticks
inline constexpr int kRespawnTicks = 60;           // all balls lost: a new ball is held after this many ticks
inline constexpr int kLevelClearTicks = 90;        // level cleared: the next level loads after this many ticks
inline constexpr int kIdleLevelTicks = 1800;       // no brick hit for 30 s (an endgame hunt): the next level loads

static_assert(kBrickSlots == static_cast<int>(shade::BRICK_SLOTS));

// ---- Inputs ------------------------------------------------------------------------------------------------------

enum Button : std::uint16_t {
  kLeft = 1u << 0,
  kRight = 1u << 1,
  kLaunch = 1u << 2,
  kSpawnOne = 1u << 3,     // +1: split the highest active ball
  kSpawnDouble = 1u << 4,  // x2: duplicate every ball
  kSpawnRgb = 1u << 5,     // a red, a green and a blue ball
  kResetLevel = 1u << 6,
  kNextLevel = 1u << 7,
  kToggleAutoplay = 1u << 8,
  kToggleDebris = 1u << 9,
  kClearDebris = 1u << 10,
  kDebrisCapUp = 1u << 11,
  kDebrisCapDown = 1u << 12,
};
inline constexpr std::uint16_t kKnownButtons = (1u << 13) - 1u;

struct Input {
  std::uint16_t buttons = 0;
  bool operator==(const Input&) const = default;
};


// ---- State -------------------------------------------------------------------------------------------------------

using Particle = shade::Particle;
using Brick = shade::Brick;

enum BallState : std::uint32_t { kBallInactive = 0, kBallFlying = 1, kBallHeld = 2 };

struct Ball {
  float x, y, vx, vy;
  std::uint32_t state;   // BallState
  std::uint32_t colour;  // RGBA8, little-endian packed
};

struct Paddle {
  float x, y, halfWidth, halfHeight;
};

struct Rng {
  std::uint64_t state, inc;
};

struct RngState {
  Rng game;    // launches, splits, paddle nudges
  Rng debris;  // debris spawning only
};

struct Game {
  std::uint32_t tick;
  std::uint32_t level;  // 0..kLevelCount-1
  std::uint32_t autoplay;
  std::uint32_t debrisEnabled;
  std::uint32_t debrisCap;
  std::uint32_t heldTicks;     // how long a held ball has waited (autoplay launch)
  std::uint32_t respawnTicks;  // how long the field has been without a ball
  std::uint32_t clearedTicks;  // how long the level has been cleared
  std::uint32_t idleTicks;     // how long since a ball last hit a brick
  std::uint32_t bricksDestroyed;
  std::uint32_t levelsCleared;
};

struct State {
  Game game;
  Paddle paddle;
  std::array<Ball, kMaxBalls> balls;
  std::array<Brick, kBrickSlots> bricks;
  std::vector<Particle> debris;  // dense: every entry is active; size() <= debrisCap
  RngState rng;
};

// ---- Stepping ----------------------------------------------------------------------------------------------------

struct StartOptions {
  std::uint64_t seed = 1;
  std::uint32_t level = 0;
  std::uint32_t debrisCap = kDefaultDebrisCap;
  bool autoplay = false;
};

State makeInitialState(const StartOptions& options);

// What a tick did to the debris, for a GPU physics kernel that must mirror it: the particles that survived this
// tick's buttons (the first debrisKept entries, stepped in place) and the paddle position the debris update used.
// Entries from debrisKept to the end were spawned after the update and start moving next tick.
struct TickReport {
  std::uint32_t debrisKept;
  float debrisPaddleX;
};
TickReport step(State& state, Input input);

// ---- Hashing / IO ------------------------------------------------------------------------------------------------

enum class Part : int { Game, Paddle, Balls, Bricks, Debris, Rng };
inline constexpr int kPartCount = 6;
std::string_view partName(Part part);

struct StateHash {
  std::uint64_t whole;
  std::array<std::uint64_t, kPartCount> parts;
};

// XXH3-64 of each part's canonical bytes; `whole` hashes the six part hashes.
StateHash hashState(const State& state);
// The debris part's hash from particles held anywhere (a GPU buffer, say): equal to hashState(s).parts[Debris] for
// the same particles.
std::uint64_t hashDebris(std::span<const Particle> debris);

// Canonical bytes of the whole state (the parts in Part order). Keyframes store exactly this.
std::vector<std::uint8_t> serializeState(const State& state);
// Refuses bytes that are not exactly a canonical state with every field in range (nullopt).
std::optional<State> deserializeState(std::span<const std::uint8_t> bytes);

// ---- Queries -----------------------------------------------------------------------------------------------------

int ballsInPlay(const State& state);  // flying or held
int bricksLeft(const State& state);
int debrisCount(const State& state);

}  // namespace rad::sim
