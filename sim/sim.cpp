// sim/sim.cpp — one tick of Breakout.
//
//   Start ............ makeInitialState(), loadLevel()
//   Buttons .......... launch, spawning (+1, x2, RGB), reset, next level, toggles, debris cap
//   Paddle ........... manual movement and autoplay (docs/RULES.md, "The game", exactly)
//   Balls ............ movement, walls, paddle, bricks; destroyed bricks spawn debris
//   Game flow ........ the game goes on by itself: respawn after all balls are lost, next level after a clear
//
// Order inside a tick (part of the sim semantics): buttons, paddle, held balls, debris, balls, game flow, tick += 1.
// Game flow: a cleared level loads the next after 90 ticks; 30 s without a brick hit loads the next level; a field
// without balls gets a new held ball after 60 ticks (autoplay launches it after 45).
// Debris is stepped before balls move, so particles spawned this tick start moving on the next one.
#include <cmath>

#include "levels.h"
#include "rng.h"
#include "shade/debris.h"
#include "sim.h"

namespace rad::sim {
namespace {

constexpr std::uint32_t kDefaultBallColour = packRgba(255, 236, 200);
constexpr std::uint32_t kBallPalette[] = {
    packRgba(80, 240, 255), packRgba(255, 90, 230), packRgba(255, 220, 60),
    packRgba(120, 255, 110), packRgba(255, 140, 50), packRgba(170, 120, 255),
};
constexpr std::uint32_t kRed = packRgba(255, 50, 50);
constexpr std::uint32_t kGreen = packRgba(50, 255, 80);
constexpr std::uint32_t kBlue = packRgba(60, 110, 255);

// A rotation by about 16.3 degrees with an exact rational cosine and sine (7-24-25 triangle): keeps speed without trig.
constexpr float kSplitCos = 0.96f;
constexpr float kSplitSin = 0.28f;

constexpr float kMinVerticalSpeed = 0.1f;
constexpr float kBallLostY = shade::ARENA_FLOOR_Y - 1.0f;
constexpr float kMaxPaddleX = shade::ARENA_HALF_WIDTH - shade::PADDLE_HALF_WIDTH;

float clampf(float v, float lo, float hi) { return v < lo ? lo : (v > hi ? hi : v); }
float absf(float v) { return v < 0.0f ? -v : v; }

// ---- Start -------------------------------------------------------------------------------------------------------

int freeBallSlot(const State& s) {
  for (int i = 0; i < kMaxBalls; ++i) {
    if (s.balls[static_cast<std::size_t>(i)].state == kBallInactive) return i;
  }
  return -1;
}

void holdNewBall(State& s) {
  const int slot = freeBallSlot(s);
  if (slot < 0) return;
  Ball& b = s.balls[static_cast<std::size_t>(slot)];
  b = Ball{s.paddle.x, s.paddle.y + s.paddle.halfHeight + shade::BALL_RADIUS, 0.0f, 0.0f, kBallHeld, kDefaultBallColour};
  s.game.heldTicks = 0;
}

void loadLevel(State& s, std::uint32_t level) {
  s.game.level = level % kLevelCount;
  s.game.heldTicks = 0;
  s.game.respawnTicks = 0;
  s.game.clearedTicks = 0;
  s.game.idleTicks = 0;
  fillBricks(s.bricks, s.game.level);
  for (Ball& b : s.balls) b = Ball{};
  s.paddle.x = 0.0f;
  holdNewBall(s);
}

// ---- Buttons -----------------------------------------------------------------------------------------------------

void launchHeldBalls(State& s) {
  for (Ball& b : s.balls) {
    if (b.state != kBallHeld) continue;
    b.vx = nextSigned(s.rng.game) * 0.15f;
    b.vy = std::sqrt(kBallSpeed * kBallSpeed - b.vx * b.vx);  // sqrt is correctly rounded (IEEE 754)
    b.state = kBallFlying;
  }
  s.game.heldTicks = 0;
}

// A copy of `source` whose velocity is turned by the split angle, to a side the RNG picks.
Ball splitOff(State& s, const Ball& source, std::uint32_t colour) {
  const float sine = (nextU32(s.rng.game) & 1u) ? kSplitSin : -kSplitSin;
  Ball b = source;
  b.vx = source.vx * kSplitCos - source.vy * sine;
  b.vy = source.vx * sine + source.vy * kSplitCos;
  b.colour = colour;
  // Repeated splits could turn a ball nearly horizontal; keep it crossing the field.
  if (absf(b.vy) < kMinVerticalSpeed) b.vy = b.vy < 0.0f ? -kMinVerticalSpeed : kMinVerticalSpeed;
  return b;
}

std::uint32_t nextBallColour(const State& s) {
  return kBallPalette[static_cast<std::size_t>(ballsInPlay(s)) % std::size(kBallPalette)];
}

int highestFlyingBall(const State& s) {
  int best = -1;
  for (int i = 0; i < kMaxBalls; ++i) {
    const Ball& b = s.balls[static_cast<std::size_t>(i)];
    if (b.state == kBallFlying && (best < 0 || b.y > s.balls[static_cast<std::size_t>(best)].y)) best = i;
  }
  return best;
}

void spawnOne(State& s) {
  const int source = highestFlyingBall(s);
  const int slot = freeBallSlot(s);
  if (source < 0 || slot < 0) return;
  const Ball copy = splitOff(s, s.balls[static_cast<std::size_t>(source)], nextBallColour(s));
  s.balls[static_cast<std::size_t>(slot)] = copy;
}

void spawnDouble(State& s) {
  // Snapshot which balls fly now so the copies made here are not copied again.
  bool flying[kMaxBalls];
  for (int i = 0; i < kMaxBalls; ++i) flying[i] = s.balls[static_cast<std::size_t>(i)].state == kBallFlying;
  for (int i = 0; i < kMaxBalls; ++i) {
    if (!flying[i]) continue;
    const int slot = freeBallSlot(s);
    if (slot < 0) return;
    const Ball copy = splitOff(s, s.balls[static_cast<std::size_t>(i)], nextBallColour(s));
    s.balls[static_cast<std::size_t>(slot)] = copy;
  }
}

void spawnRgb(State& s) {
  const int source = highestFlyingBall(s);
  const float x = source >= 0 ? s.balls[static_cast<std::size_t>(source)].x : s.paddle.x;
  const float y = source >= 0 ? s.balls[static_cast<std::size_t>(source)].y
                              : s.paddle.y + s.paddle.halfHeight + shade::BALL_RADIUS;
  // Three directions fanned upwards; each has speed kBallSpeed exactly up to rounding (0.6-0.8 and 0-1 triangles).
  const float vx[3] = {-0.6f * kBallSpeed, 0.0f, 0.6f * kBallSpeed};
  const float vy[3] = {0.8f * kBallSpeed, kBallSpeed, 0.8f * kBallSpeed};
  const std::uint32_t colours[3] = {kRed, kGreen, kBlue};
  for (int k = 0; k < 3; ++k) {
    const int slot = freeBallSlot(s);
    if (slot < 0) return;
    s.balls[static_cast<std::size_t>(slot)] = Ball{x, y, vx[k], vy[k], kBallFlying, colours[k]};
  }
}

void setDebrisCap(State& s, std::uint32_t cap) {
  s.game.debrisCap = cap < kMinDebrisCap ? kMinDebrisCap : (cap > kMaxDebrisCap ? kMaxDebrisCap : cap);
  if (s.debris.size() > s.game.debrisCap) s.debris.resize(s.game.debrisCap);
}

void applyButtons(State& s, std::uint16_t buttons) {
  if (buttons & kResetLevel) {
    loadLevel(s, s.game.level);
    s.debris.clear();
  }
  if (buttons & kNextLevel) loadLevel(s, s.game.level + 1u);
  if (buttons & kToggleAutoplay) s.game.autoplay ^= 1u;
  if (buttons & kToggleDebris) {
    s.game.debrisEnabled ^= 1u;
    if (!s.game.debrisEnabled) s.debris.clear();
  }
  if (buttons & kClearDebris) s.debris.clear();
  if (buttons & kDebrisCapUp) setDebrisCap(s, s.game.debrisCap + kDebrisCapStep);
  if (buttons & kDebrisCapDown) setDebrisCap(s, s.game.debrisCap > kDebrisCapStep ? s.game.debrisCap - kDebrisCapStep : 0u);
  if (buttons & kLaunch) launchHeldBalls(s);
  if (buttons & kSpawnOne) spawnOne(s);
  if (buttons & kSpawnDouble) spawnDouble(s);
  if (buttons & kSpawnRgb) spawnRgb(s);
}

// ---- Paddle ------------------------------------------------------------------------------------------------------

// Autoplay, exactly as docs/RULES.md ("The game") states it: the lowest active ball whose y-velocity is negative; move toward its x by
// 20 % of the difference. No look-ahead. Ties go to the lower slot index.
void autoplayPaddle(State& s) {
  const Ball* target = nullptr;
  for (const Ball& b : s.balls) {
    if (b.state == kBallFlying && b.vy < 0.0f && (target == nullptr || b.y < target->y)) target = &b;
  }
  if (target != nullptr) s.paddle.x = s.paddle.x + (target->x - s.paddle.x) * kAutoplayGain;
}

void movePaddle(State& s, std::uint16_t buttons) {
  if (s.game.autoplay) {
    autoplayPaddle(s);
  } else {
    if (buttons & kLeft) s.paddle.x = s.paddle.x - kPaddleManualSpeed;
    if (buttons & kRight) s.paddle.x = s.paddle.x + kPaddleManualSpeed;
  }
  // The walls stop the paddle; this never binds for autoplay unless a ball hugs a wall.
  s.paddle.x = clampf(s.paddle.x, -kMaxPaddleX, kMaxPaddleX);
}

void updateHeldBalls(State& s) {
  bool anyHeld = false;
  for (Ball& b : s.balls) {
    if (b.state != kBallHeld) continue;
    anyHeld = true;
    b.x = s.paddle.x;
    b.y = s.paddle.y + s.paddle.halfHeight + shade::BALL_RADIUS;
  }
  if (!anyHeld) return;
  s.game.heldTicks += 1u;
  if (s.game.autoplay && s.game.heldTicks >= static_cast<std::uint32_t>(kAutoLaunchTicks)) launchHeldBalls(s);
}

// ---- Debris ------------------------------------------------------------------------------------------------------

void stepAllDebris(State& s) {
  const float paddleX = s.paddle.x;
  for (Particle& p : s.debris) p = shade::stepDebris(p, paddleX);
}

void spawnDebris(State& s, const Brick& brick, const Ball& ball) {
  if (!s.game.debrisEnabled) return;
  const float r = static_cast<float>(brick.colour & 0xffu) / 255.0f;
  const float g = static_cast<float>((brick.colour >> 8u) & 0xffu) / 255.0f;
  const float b = static_cast<float>((brick.colour >> 16u) & 0xffu) / 255.0f;
  for (int k = 0; k < kDebrisPerBrick && s.debris.size() < s.game.debrisCap; ++k) {
    Particle p;
    p.pos = {brick.x + nextSigned(s.rng.debris) * (shade::BRICK_HALF_X * 0.8f),
             brick.y + nextSigned(s.rng.debris) * (shade::BRICK_HALF_Y * 0.8f), nextSigned(s.rng.debris) * 0.6f, 1.0f};
    p.vel = {nextSigned(s.rng.debris) * 0.15f + ball.vx * 0.3f, nextUnit(s.rng.debris) * 0.2f + 0.05f, nextSigned(s.rng.debris) * 0.08f,
             nextSigned(s.rng.debris) * 0.25f};
    p.color = {r, g, b, nextUnit(s.rng.debris) * 6.2831855f};
    s.debris.push_back(p);
  }
}

// ---- Balls -------------------------------------------------------------------------------------------------------

// Circle (the ball in the z = 0 plane) against an axis-aligned box. On contact the ball is sent away along the axis
// of least penetration; returns whether it touched.
bool bounceOffBox(Ball& b, float cx, float cy, float hx, float hy) {
  const float nearX = clampf(b.x, cx - hx, cx + hx);
  const float nearY = clampf(b.y, cy - hy, cy + hy);
  const float dx = b.x - nearX;
  const float dy = b.y - nearY;
  const float r = shade::BALL_RADIUS;
  if (dx * dx + dy * dy >= r * r) return false;
  const float penX = hx + r - absf(b.x - cx);
  const float penY = hy + r - absf(b.y - cy);
  if (penX < penY) {
    b.vx = b.x < cx ? -absf(b.vx) : absf(b.vx);
  } else {
    b.vy = b.y < cy ? -absf(b.vy) : absf(b.vy);
  }
  return true;
}

void bounceOffPaddle(State& s, Ball& b) {
  const Paddle& paddle = s.paddle;
  if (b.vy >= 0.0f) return;
  const float nearX = clampf(b.x, paddle.x - paddle.halfWidth, paddle.x + paddle.halfWidth);
  const float nearY = clampf(b.y, paddle.y - paddle.halfHeight, paddle.y + paddle.halfHeight);
  const float dx = b.x - nearX;
  const float dy = b.y - nearY;
  const float r = shade::BALL_RADIUS;
  if (dx * dx + dy * dy >= r * r || b.y < paddle.y) return;
  // Where the ball lands on the paddle steers it, as in the original game. Autoplay centres the paddle under the
  // ball, so a seeded nudge keeps rallies from settling into a vertical loop through an emptied column.
  const float offset = clampf((b.x - paddle.x) / (paddle.halfWidth + r), -1.0f, 1.0f);
  b.vx = clampf(offset * 0.26f + nextSigned(s.rng.game) * 0.06f, -0.3f, 0.3f);
  b.vy = std::sqrt(kBallSpeed * kBallSpeed - b.vx * b.vx);
  b.y = paddle.y + paddle.halfHeight + r;
}

void bounceOffWalls(Ball& b) {
  const float limitX = shade::ARENA_HALF_WIDTH - shade::BALL_RADIUS;
  const float limitY = shade::ARENA_CEILING_Y - shade::BALL_RADIUS;
  if (b.x > limitX) {
    b.x = limitX;
    b.vx = -absf(b.vx);
  }
  if (b.x < -limitX) {
    b.x = -limitX;
    b.vx = absf(b.vx);
  }
  if (b.y > limitY) {
    b.y = limitY;
    b.vy = -absf(b.vy);
  }
}

void hitBricks(State& s, Ball& b) {
  for (Brick& brick : s.bricks) {
    if (brick.hits == 0u) continue;
    if (!bounceOffBox(b, brick.x, brick.y, shade::BRICK_HALF_X, shade::BRICK_HALF_Y)) continue;
    brick.hits -= 1u;
    s.game.idleTicks = 0;
    if (brick.hits == 0u) {
      s.game.bricksDestroyed += 1u;
      spawnDebris(s, brick, b);
    }
    return;  // one brick per ball per tick keeps seams from double-reflecting
  }
}

void moveBalls(State& s) {
  for (Ball& b : s.balls) {
    if (b.state != kBallFlying) continue;
    b.x = b.x + b.vx;
    b.y = b.y + b.vy;
    bounceOffWalls(b);
    bounceOffPaddle(s, b);
    hitBricks(s, b);
    if (b.y < kBallLostY) b = Ball{};
  }
}

// ---- Game flow ---------------------------------------------------------------------------------------------------

void advanceGameFlow(State& s) {
  // The last bricks of a level can take a wandering ball minutes to find; after 30 s without a hit the game moves on.
  s.game.idleTicks += 1u;
  if (s.game.idleTicks >= static_cast<std::uint32_t>(kIdleLevelTicks)) {
    loadLevel(s, s.game.level + 1u);
    return;
  }
  if (bricksLeft(s) == 0) {
    s.game.clearedTicks += 1u;
    if (s.game.clearedTicks >= static_cast<std::uint32_t>(kLevelClearTicks)) {
      s.game.levelsCleared += 1u;
      loadLevel(s, s.game.level + 1u);
    }
    return;
  }
  if (ballsInPlay(s) == 0) {
    s.game.respawnTicks += 1u;
    if (s.game.respawnTicks >= static_cast<std::uint32_t>(kRespawnTicks)) {
      s.game.respawnTicks = 0;
      holdNewBall(s);
    }
  }
}

}  // namespace

State makeInitialState(const StartOptions& options) {
  State s{};
  // Two streams: debris draws its own numbers, so the debris cap never changes how balls and bricks play out.
  s.rng.game = seedRng(options.seed, 0x52414449414e4345ull);    // "RADIANCE"
  s.rng.debris = seedRng(options.seed, 0x4445425249530000ull);  // "DEBRIS"
  s.paddle = Paddle{0.0f, shade::PADDLE_Y, shade::PADDLE_HALF_WIDTH, shade::PADDLE_HALF_HEIGHT};
  s.game.autoplay = options.autoplay ? 1u : 0u;
  s.game.debrisEnabled = 1u;
  s.debris.reserve(kMaxDebrisCap);
  setDebrisCap(s, options.debrisCap);
  loadLevel(s, options.level);
  return s;
}

TickReport step(State& s, Input input) {
  applyButtons(s, input.buttons);
  movePaddle(s, input.buttons);
  updateHeldBalls(s);
  const TickReport report{static_cast<std::uint32_t>(s.debris.size()), s.paddle.x};
  stepAllDebris(s);
  moveBalls(s);
  advanceGameFlow(s);
  s.game.tick += 1u;
  return report;
}

int ballsInPlay(const State& s) {
  int n = 0;
  for (const Ball& b : s.balls) n += b.state != kBallInactive ? 1 : 0;
  return n;
}

int bricksLeft(const State& s) {
  int n = 0;
  for (const Brick& b : s.bricks) n += b.hits > 0u ? 1 : 0;
  return n;
}

int debrisCount(const State& s) { return static_cast<int>(s.debris.size()); }


}  // namespace rad::sim
