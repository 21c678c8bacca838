// tests/sim_test.cpp — the rules of docs/RULES.md ("The game"), checked with the spec's own numbers rather than the sim's constants.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "shade/debris.h"
#include "sim/sim.h"

namespace rad::sim {
namespace {

State emptyField(bool autoplay) {
  State s = makeInitialState({.seed = 5, .level = 0, .debrisCap = 80, .autoplay = autoplay});
  for (Ball& b : s.balls) b = Ball{};
  return s;
}

Ball flying(float x, float y, float vx, float vy) { return Ball{x, y, vx, vy, kBallFlying, 0xffffffffu}; }

Particle particle(glm::vec3 pos, glm::vec4 vel, float rotation) {
  return Particle{glm::vec4(pos, 1.0f), vel, glm::vec4(1.0f, 0.5f, 0.25f, rotation)};
}

// ---- Autoplay ----------------------------------------------------------------------------------------------------

TEST(Autoplay, MovesPaddleTwentyPercentTowardLowestDescendingBall) {
  State s = emptyField(true);
  s.paddle.x = -3.0f;
  s.balls[0] = flying(6.0f, -2.0f, 0.1f, -0.3f);   // descending, lowest: the target
  s.balls[1] = flying(-9.0f, 4.0f, 0.1f, -0.3f);   // descending, higher
  s.balls[2] = flying(12.0f, -8.0f, 0.1f, 0.3f);   // lower but rising: ignored
  step(s, Input{});
  EXPECT_EQ(s.paddle.x, -3.0f + (6.0f - -3.0f) * 0.2f);
}

TEST(Autoplay, StaysPutWithoutDescendingBall) {
  State s = emptyField(true);
  s.paddle.x = 2.5f;
  s.balls[0] = flying(-6.0f, -2.0f, 0.1f, 0.3f);
  step(s, Input{});
  EXPECT_EQ(s.paddle.x, 2.5f);
}

TEST(Autoplay, ManualButtonsIgnoredWhileOn) {
  State s = emptyField(true);
  step(s, Input{kLeft});
  EXPECT_EQ(s.paddle.x, 0.0f);
  State m = emptyField(false);
  step(m, Input{kLeft});
  EXPECT_LT(m.paddle.x, 0.0f);
}

// ---- Debris physics ----------------------------------------------------------------------------------------------

TEST(Debris, FreeFlightFollowsExplicitEulerExactly) {
  const glm::vec4 v{0.1f, 0.2f, 0.05f, 0.3f};
  const Particle p = shade::stepDebris(particle({1.0f, 2.0f, 0.5f}, v, 1.0f), 100.0f);
  const float vy = 0.2f - 0.015f;
  EXPECT_EQ(p.pos.x, 1.0f + 0.1f);
  EXPECT_EQ(p.pos.y, 2.0f + vy);
  EXPECT_EQ(p.pos.z, 0.5f + 0.05f);
  EXPECT_EQ(p.color.w, 1.0f + 0.3f);
  EXPECT_EQ(p.vel.x, 0.1f * 0.98f);
  EXPECT_EQ(p.vel.y, vy * 0.98f);
  EXPECT_EQ(p.vel.z, 0.05f * 0.98f);
  EXPECT_EQ(p.vel.w, 0.3f * 0.98f);
  EXPECT_EQ(p.pos.w, 1.0f);
  EXPECT_EQ(p.color.x, 1.0f);
}

TEST(Debris, SideWallsClampAndBounceWithSixTenths) {
  Particle right = shade::stepDebris(particle({19.4f, 0.0f, 0.0f}, {0.5f, 0.0f, 0.0f, 0.0f}, 0.0f), 100.0f);
  EXPECT_EQ(right.pos.x, 19.5f);
  EXPECT_EQ(right.vel.x, (0.5f * 0.98f) * -0.6f);
  Particle left = shade::stepDebris(particle({-19.4f, 0.0f, 0.0f}, {-0.5f, 0.0f, 0.0f, 0.0f}, 0.0f), 100.0f);
  EXPECT_EQ(left.pos.x, -19.5f);
  EXPECT_EQ(left.vel.x, (-0.5f * 0.98f) * -0.6f);
}

TEST(Debris, FloorClampsBouncesWithFourTenthsAndFrictionEightTenths) {
  const Particle p = shade::stepDebris(particle({5.0f, -14.4f, 0.0f}, {0.2f, -0.5f, 0.0f, 0.0f}, 0.0f), 100.0f);
  const float vy = (-0.5f - 0.015f) * 0.98f;
  EXPECT_EQ(p.pos.y, -14.5f);
  EXPECT_EQ(p.vel.y, -vy * 0.4f);
  EXPECT_EQ(p.vel.x, (0.2f * 0.98f) * 0.8f);
}

TEST(Debris, InactiveParticlesAreSkipped) {
  Particle p = particle({1.0f, 2.0f, 0.0f}, {0.1f, 0.1f, 0.1f, 0.1f}, 0.0f);
  p.pos.w = 0.4f;
  const Particle q = shade::stepDebris(p, 0.0f);
  EXPECT_EQ(q.pos.x, 1.0f);
  EXPECT_EQ(q.vel.y, 0.1f);
}

TEST(Debris, LandsOnPaddleWithSixTenths) {
  // Just above the paddle's top face (y = -12 + 0.4 + particle half size 0.3), falling.
  const Particle p = shade::stepDebris(particle({0.5f, -11.25f, 0.0f}, {0.0f, -0.2f, 0.0f, 0.0f}, 0.0f), 0.0f);
  EXPECT_EQ(p.pos.y, -11.3f);
  EXPECT_EQ(p.vel.y, ((-0.2f - 0.015f) * 0.98f) * -0.6f);
}

TEST(Debris, NeverProducesSubnormals) {
  // A long run with many particles resting and sliding: every stored float stays 0 or normal, because no GPU we
  // target lets a shader choose its denormal mode.
  State s = makeInitialState({.seed = 11, .level = 0, .debrisCap = 8192, .autoplay = true});
  for (int i = 0; i < 6000; ++i) {
    step(s, Input{static_cast<std::uint16_t>(i % 400 == 50 ? kSpawnRgb : 0)});
    for (const Particle& p : s.debris) {
      for (float f : {p.pos.x, p.pos.y, p.pos.z, p.vel.x, p.vel.y, p.vel.z, p.vel.w, p.color.w}) {
        ASSERT_NE(std::fpclassify(f), FP_SUBNORMAL) << "tick " << s.game.tick;
      }
    }
  }
  EXPECT_GT(debrisCount(s), 0);
}

// ---- Spawning and the game flow ----------------------------------------------------------------------------------

TEST(Spawning, SplitDoubleAndRgbAddTheRightNumberOfBalls) {
  State s = emptyField(false);
  s.balls[0] = flying(0.0f, 0.0f, 0.1f, 0.3f);
  step(s, Input{kSpawnOne});
  EXPECT_EQ(ballsInPlay(s), 2);
  step(s, Input{kSpawnDouble});
  EXPECT_EQ(ballsInPlay(s), 4);
  step(s, Input{kSpawnRgb});
  EXPECT_EQ(ballsInPlay(s), 7);
  step(s, Input{kSpawnDouble});
  EXPECT_EQ(ballsInPlay(s), 12);  // capped at MAX_BALLS
  step(s, Input{kSpawnRgb});
  EXPECT_EQ(ballsInPlay(s), 12);
}

TEST(Spawning, RgbBallsAreRedGreenBlue) {
  State s = emptyField(false);
  step(s, Input{kSpawnRgb});
  ASSERT_EQ(ballsInPlay(s), 3);
  auto channel = [](std::uint32_t c, int i) { return (c >> (8 * i)) & 0xffu; };
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t c = s.balls[static_cast<std::size_t>(k)].colour;
    EXPECT_EQ(channel(c, k), 255u);             // its own channel is full
    EXPECT_LT(channel(c, (k + 1) % 3), 128u);   // the others are low
  }
}

TEST(Debris, EightParticlesPerDestroyedBrickWhileUnderTheCap) {
  State s = makeInitialState({.seed = 3, .level = 0, .debrisCap = 12, .autoplay = false});
  for (Ball& b : s.balls) b = Ball{};
  // Aim a ball straight up into the one-hit brick directly above it.
  const Brick& target = s.bricks[75];
  s.balls[0] = flying(target.x, target.y - 0.6f - 0.7f - 0.1f, 0.0f, 0.3f);
  step(s, Input{});
  EXPECT_EQ(s.bricks[75].hits, 0u);
  EXPECT_EQ(debrisCount(s), 8);
  s.balls[0] = flying(s.bricks[74].x, target.y - 1.35f, 0.0f, 0.3f);
  step(s, Input{});
  EXPECT_EQ(debrisCount(s), 12);  // only 4 more fit under the cap
}

TEST(Debris, CapMovesInStepsOf32WithinEightTo8192) {
  State s = makeInitialState({.seed = 3, .level = 0, .debrisCap = 8, .autoplay = false});
  step(s, Input{kDebrisCapDown});
  EXPECT_EQ(s.game.debrisCap, 8u);
  step(s, Input{kDebrisCapUp});
  EXPECT_EQ(s.game.debrisCap, 40u);
  State t = makeInitialState({.seed = 3, .level = 0, .debrisCap = 8192, .autoplay = false});
  step(t, Input{kDebrisCapUp});
  EXPECT_EQ(t.game.debrisCap, 8192u);
  step(t, Input{kDebrisCapDown});
  EXPECT_EQ(t.game.debrisCap, 8160u);
}

TEST(GameFlow, LevelsHaveDistinctArrangements) {
  std::vector<std::vector<std::uint32_t>> layouts;
  for (std::uint32_t level = 0; level < kLevelCount; ++level) {
    const State s = makeInitialState({.seed = 1, .level = level, .debrisCap = 80, .autoplay = false});
    std::vector<std::uint32_t> hits;
    for (const Brick& b : s.bricks) hits.push_back(b.hits);
    EXPECT_GT(bricksLeft(s), 0);
    for (const auto& other : layouts) EXPECT_NE(hits, other) << "level " << level;
    layouts.push_back(hits);
  }
}

TEST(GameFlow, AutoplayNeverStallsOverLongRuns) {
  // Over ten minutes of game time the field is never without progress for long: bricks fall or levels turn over.
  State s = makeInitialState({.seed = 21, .level = 0, .debrisCap = 80, .autoplay = true});
  std::uint32_t lastDestroyed = 0, lastProgressTick = 0;
  std::set<std::uint32_t> levelsSeen;
  for (int i = 0; i < 36000; ++i) {
    step(s, Input{});
    levelsSeen.insert(s.game.level);
    if (s.game.bricksDestroyed != lastDestroyed) {
      lastDestroyed = s.game.bricksDestroyed;
      lastProgressTick = s.game.tick;
    }
    ASSERT_LT(s.game.tick - lastProgressTick, 60u * 60u) << "no brick destroyed for a minute";
    for (const Ball& b : s.balls) {
      if (b.state == kBallInactive) continue;
      ASSERT_LE(std::fabs(b.x), 20.0f);
      ASSERT_LE(b.y, 16.0f);
    }
  }
  EXPECT_GE(levelsSeen.size(), 3u);
}

TEST(Determinism, SameSeedSameHashesDifferentSeedDifferent) {
  auto run = [](std::uint64_t seed) {
    State s = makeInitialState({.seed = seed, .level = 0, .debrisCap = 640, .autoplay = true});
    for (int i = 0; i < 1200; ++i) step(s, Input{});
    return hashState(s).whole;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(Determinism, DebrisCapNeverChangesHowTheGamePlaysOut) {
  State a = makeInitialState({.seed = 17, .level = 0, .debrisCap = 8, .autoplay = true});
  State b = makeInitialState({.seed = 17, .level = 0, .debrisCap = 640, .autoplay = true});
  for (int i = 0; i < 2400; ++i) {
    const Input in{static_cast<std::uint16_t>(i == 700 ? kSpawnRgb : 0)};
    step(a, in);
    step(b, in);
    const StateHash ha = hashState(a), hb = hashState(b);
    ASSERT_EQ(ha.parts[int(Part::Balls)], hb.parts[int(Part::Balls)]) << "tick " << i;
    ASSERT_EQ(ha.parts[int(Part::Bricks)], hb.parts[int(Part::Bricks)]) << "tick " << i;
    ASSERT_EQ(ha.parts[int(Part::Paddle)], hb.parts[int(Part::Paddle)]) << "tick " << i;
  }
  EXPECT_GT(debrisCount(b), debrisCount(a));
}

TEST(StateIo, SerializeRoundTripsAndRejectsDamage) {
  State s = makeInitialState({.seed = 9, .level = 2, .debrisCap = 640, .autoplay = true});
  for (int i = 0; i < 900; ++i) step(s, Input{});
  const std::vector<std::uint8_t> bytes = serializeState(s);
  const auto back = deserializeState(bytes);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(hashState(*back).whole, hashState(s).whole);
  EXPECT_EQ(serializeState(*back), bytes);
  std::vector<std::uint8_t> shorter(bytes.begin(), bytes.end() - 1);
  EXPECT_FALSE(deserializeState(shorter).has_value());
  std::vector<std::uint8_t> badLevel = bytes;
  badLevel[4] = 77;  // Game::level
  EXPECT_FALSE(deserializeState(badLevel).has_value());
}

TEST(StateHash, EveryPartChangesItsOwnHash) {
  const State base = makeInitialState({.seed = 9, .level = 0, .debrisCap = 80, .autoplay = true});
  const StateHash h0 = hashState(base);
  auto changed = [&](auto mutate) {
    State s = base;
    mutate(s);
    const StateHash h = hashState(s);
    std::vector<Part> parts;
    for (int p = 0; p < kPartCount; ++p) if (h.parts[p] != h0.parts[p]) parts.push_back(Part(p));
    EXPECT_NE(h.whole, h0.whole);
    return parts;
  };
  EXPECT_EQ(changed([](State& s) { s.game.level = 3; }), std::vector<Part>{Part::Game});
  EXPECT_EQ(changed([](State& s) { s.paddle.x = 1.0f; }), std::vector<Part>{Part::Paddle});
  EXPECT_EQ(changed([](State& s) { s.balls[3].x = 1.0f; }), std::vector<Part>{Part::Balls});
  EXPECT_EQ(changed([](State& s) { s.bricks[7].hits = 9; }), std::vector<Part>{Part::Bricks});
  EXPECT_EQ(changed([](State& s) { s.debris.push_back(Particle{}); }), std::vector<Part>{Part::Debris});
  EXPECT_EQ(changed([](State& s) { s.rng.game.state ^= 1u; }), std::vector<Part>{Part::Rng});
}


// ---- Hard sim cases: contacts and gaps stay inside the arena, finite, and never inside a live brick ---------------

// Every active ball and particle finite and inside the arena, and no ball centre inside a live brick.
void expectSound(const State& s, const char* what) {
  for (const Ball& b : s.balls) {
    if (b.state == kBallInactive) continue;
    ASSERT_TRUE(std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.vx) && std::isfinite(b.vy)) << what;
    ASSERT_LE(std::fabs(b.x), shade::ARENA_HALF_WIDTH - shade::BALL_RADIUS) << what << " tick " << s.game.tick;
    ASSERT_LE(b.y, shade::ARENA_CEILING_Y - shade::BALL_RADIUS) << what << " tick " << s.game.tick;
    for (const Brick& brick : s.bricks) {
      if (brick.hits == 0u) continue;
      ASSERT_FALSE(std::fabs(b.x - brick.x) < shade::BRICK_HALF_X && std::fabs(b.y - brick.y) < shade::BRICK_HALF_Y)
          << what << ": a ball centre is inside a brick at tick " << s.game.tick;
    }
  }
  for (const Particle& p : s.debris) {
    ASSERT_TRUE(std::isfinite(p.pos.x) && std::isfinite(p.pos.y) && std::isfinite(p.pos.z)) << what;
    ASSERT_LE(std::fabs(p.pos.x), shade::ARENA_HALF_WIDTH) << what;
    ASSERT_GE(p.pos.y, shade::ARENA_FLOOR_Y) << what;
    ASSERT_LE(std::fabs(p.pos.z), shade::ARENA_HALF_DEPTH) << what;
  }
}

void runSound(State s, int ticks, const char* what) {
  for (int i = 0; i < ticks; ++i) {
    step(s, Input{});
    expectSound(s, what);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

State withOneBall(Ball b) {
  State s = makeInitialState({.seed = 5, .level = 0, .debrisCap = 8192, .autoplay = true});
  for (Ball& other : s.balls) other = Ball{};
  s.balls[0] = b;
  return s;
}

TEST(HardSim, BallExactlyOnABrickCorner) {
  const State start = makeInitialState({.seed = 5, .level = 0, .debrisCap = 8192, .autoplay = true});
  const Brick& brick = start.bricks[70];  // bottom row
  ASSERT_GT(brick.hits, 0u);
  const float cx = brick.x + shade::BRICK_HALF_X, cy = brick.y - shade::BRICK_HALF_Y;  // the bottom-right corner
  const float diagonal = shade::BALL_RADIUS * 0.70710677f;
  const float v = kBallSpeed * 0.70710677f;
  // Touching the corner from below-right, heading into it; centred exactly on it; sliding along the face into it.
  runSound(withOneBall({cx + diagonal, cy - diagonal, -v, v, kBallFlying, 0xffffffffu}), 900, "touching the corner");
  runSound(withOneBall({cx, cy, -v, v, kBallFlying, 0xffffffffu}), 900, "centred on the corner");
  runSound(withOneBall({cx + 3.0f, cy - shade::BALL_RADIUS + 1e-6f, -kBallSpeed, 0.0f, kBallFlying, 0xffffffffu}), 900,
           "grazing the bottom face into the corner");
}

TEST(HardSim, BallAtSpeedThroughAThinGap) {
  const State start = makeInitialState({.seed = 5, .level = 0, .debrisCap = 8192, .autoplay = true});
  // Two neighbours in the bottom row; the gap between them is narrower than the ball.
  const Brick& left = start.bricks[70];
  const Brick& right = start.bricks[71];
  ASSERT_EQ(left.y, right.y);
  const float gap = (right.x - left.x) - 2.0f * shade::BRICK_HALF_X;
  ASSERT_LT(gap, 2.0f * shade::BALL_RADIUS);
  const float x = (left.x + right.x) / 2.0f;
  for (float speed : {kBallSpeed, 2.0f * kBallSpeed}) {  // twice the game's speed too
    runSound(withOneBall({x, left.y - 3.0f, 0.0f, speed, kBallFlying, 0xffffffffu}), 900, "straight into the gap");
    runSound(withOneBall({x, left.y - 3.0f, 0.05f, speed, kBallFlying, 0xffffffffu}), 900, "into the gap at an angle");
  }
}

TEST(HardSim, CrowdStaysSoundForALongRun) {
  // Twelve balls over and over, an 8192 cap, every level: thousands of particles and contacts at once.
  State s = makeInitialState({.seed = 21, .level = 1, .debrisCap = 8192, .autoplay = true});
  for (int t = 0; t < 6000; ++t) {
    std::uint16_t buttons = 0;
    if (t % 600 == 60) buttons = kSpawnRgb;
    if (t % 600 == 90 || t % 600 == 120) buttons = kSpawnDouble;
    step(s, Input{buttons});
    expectSound(s, "crowd");
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(s.debris.size(), 1000u);
}

}  // namespace
}  // namespace rad::sim
