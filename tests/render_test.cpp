// tests/render_test.cpp — the CPU reference under stress: shipped traces and purpose-built hard cases must give finite
// HDR pixels, no floating-point exceptions at all (so no NaN, infinity or subnormal ever arises), the same bits for
// 1, 2 and 8 threads and with every saving off, unit normals at every hit and marches that stay inside their budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "render_cpu/render_cpu.h"
#include "frame/frame.h"
#include "test_paths.h"

namespace rad {
namespace {

using render_cpu::CpuFrame;
using frame::PackedScene;
using frame::RenderOptions;
using replay::RenderSettings;

RenderOptions sized(std::uint32_t w, std::uint32_t h) {
  RenderOptions o;
  o.width = w;
  o.height = h;
  o.diagnostics = true;
  return o;
}

std::string flagNames(unsigned f) {
  std::string s;
  if (f & render_cpu::kInvalid) s += "invalid(NaN) ";
  if (f & render_cpu::kDivideByZero) s += "divide-by-zero ";
  if (f & render_cpu::kOverflow) s += "overflow ";
  if (f & render_cpu::kUnderflow) s += "underflow(subnormal) ";
  if (f & render_cpu::kDenormalOperand) s += "denormal-operand ";
  return s;
}

// Renders with 1, 2 and 8 threads and checks every stability property of the frame.
void expectStable(const PackedScene& scene, RenderOptions options, const std::string& what) {
  SCOPED_TRACE(what);
  options.threads = 1;
  const CpuFrame one = render_cpu::renderScene(scene, options);
  const frame::Frame& f = one.frame;
  EXPECT_EQ(one.floatFlags, 0u) << flagNames(one.floatFlags);
  ASSERT_EQ(f.hdr.size(), std::size_t{f.width} * f.height * 3);
  for (float v : f.hdr) {
    ASSERT_TRUE(std::isfinite(v)) << "non-finite HDR value";
    ASSERT_GE(v, 0.0f);
    ASSERT_LT(std::fpclassify(v) == FP_SUBNORMAL, 1) << "subnormal HDR value";
  }
  for (float d : f.depth) ASSERT_TRUE(std::isfinite(d));
  // Every saving off (`--effects all`: no culling, every pass) must give the same bits.
  {
    PackedScene full = scene;
    full.data.frame.savings = 0u;
    const CpuFrame reference = render_cpu::renderScene(full, options);
    EXPECT_EQ(reference.frame.hdr, f.hdr) << "the savings changed the HDR image";
    EXPECT_EQ(reference.frame.display, f.display) << "the savings changed the display image";
    EXPECT_EQ(reference.frame.steps, f.steps);
  }
  for (unsigned threads : {2u, 8u}) {
    options.threads = threads;
    const CpuFrame other = render_cpu::renderScene(scene, options);
    EXPECT_EQ(other.frame.hdr, f.hdr) << threads << " threads changed the HDR image";
    EXPECT_EQ(other.frame.display, f.display) << threads << " threads changed the display image";
    EXPECT_EQ(other.frame.evals, f.evals);
  }
  // Normals: unit length wherever a camera ray hits (a sample of pixels on big frames).
  const unsigned stride = f.width * f.height > 4000 ? 7u : 1u;
  for (unsigned y = 0; y < f.height; y += stride) {
    for (unsigned x = 0; x < f.width; x += stride) {
      const render_cpu::PixelProbe p = render_cpu::probePixel(scene, x, y);
      EXPECT_LE(p.steps, f.maxSteps);
      if (!p.hit) continue;
      const double len = std::sqrt(double(p.normal[0]) * p.normal[0] + double(p.normal[1]) * p.normal[1] +
                                   double(p.normal[2]) * p.normal[2]);
      ASSERT_NEAR(len, 1.0, 1e-5) << "pixel " << x << "," << y;
    }
  }
}

PackedScene sceneAt(const replay::Trace& t, std::uint32_t tick, const RenderOptions& o) {
  auto s = replay::stateAt(t, tick);
  EXPECT_TRUE(s.ok());
  return frame::packScene(*s, replay::renderSettingsAt(t, tick), o);
}

sim::State fieldState() { return sim::makeInitialState({.seed = 3, .level = 0, .debrisCap = 8192, .autoplay = false}); }

// ---- Shipped traces ----------------------------------------------------------------------------------------------

TEST(Stability, ShippedTracesAtOddSizes) {
  struct Case {
    const char* trace;
    std::uint32_t tick, w, h;
  };
  for (const Case& c : {Case{"bench_1.rtrace", 1200, 64, 36}, Case{"bench_2.rtrace", 2100, 97, 41},
                        Case{"bench_3.rtrace", 1700, 40, 40}, Case{"bench_4.rtrace", 2400, 53, 30},
                        Case{"bench_warmup.rtrace", 400, 30, 17}, Case{"test_manual.rtrace", 450, 31, 19},
                        Case{"hard/twelve_balls.rtrace", 200, 48, 27}, Case{"hard/wall_hug.rtrace", 101, 48, 27},
                        Case{"hard/cap_churn.rtrace", 305, 48, 27}}) {
    const replay::Trace t = test::loadTrace(c.trace);
    const RenderOptions o = sized(c.w, c.h);
    expectStable(sceneAt(t, c.tick, o), o, std::string(c.trace) + " tick " + std::to_string(c.tick));
  }
}

// ---- Sizes and budgets -------------------------------------------------------------------------------------------

TEST(Stability, TinyAndOddSizes) {
  const replay::Trace t = test::loadTrace("bench_2.rtrace");
  for (auto [w, h] : {std::pair{1u, 1u}, {2u, 2u}, {3u, 7u}, {200u, 9u}, {9u, 200u}, {17u, 1u}}) {
    const RenderOptions o = sized(w, h);
    expectStable(sceneAt(t, 2000, o), o, std::to_string(w) + "x" + std::to_string(h));
  }
}

// The budget binds: at 1 step every primary ray stops after exactly one step (none can decide in zero); at 16 the
// frame's longest marches are cut at exactly 16; at 1024 they run on past 16 and end on their own, below the budget.
TEST(Stability, StepBudgetsOneAnd1024) {
  const replay::Trace t = test::loadTrace("bench_1.rtrace");
  for (std::uint32_t steps : {1u, 16u, 1024u}) {
    RenderOptions o = sized(40, 24);
    o.steps = steps;
    o.diagnostics = true;
    const PackedScene scene = sceneAt(t, 900, o);
    expectStable(scene, o, "steps " + std::to_string(steps));
    o.threads = 1;
    const frame::Frame f = render_cpu::renderScene(scene, o).frame;
    ASSERT_EQ(f.steps.size(), std::size_t{40} * 24);
    const std::uint16_t most = *std::max_element(f.steps.begin(), f.steps.end());
    const std::uint16_t least = *std::min_element(f.steps.begin(), f.steps.end());
    if (steps == 1) {
      EXPECT_EQ(least, 1u);
      EXPECT_EQ(most, 1u);
    } else if (steps == 16) {
      EXPECT_EQ(most, 16u) << "no march was cut at its budget";
    } else {
      EXPECT_GT(most, 16u) << "the marches did not run past a smaller budget";
      EXPECT_LT(most, 1024u);
    }
  }
  RenderOptions o = sized(40, 24);
  o.shadowSteps = 1;
  expectStable(sceneAt(t, 900, o), o, "shadow steps 1");
}

TEST(Stability, BrightnessAndGlowExtremes) {
  const replay::Trace t = test::loadTrace("hard/twelve_balls.rtrace");
  auto s = replay::stateAt(t, 250);
  ASSERT_TRUE(s.ok());
  for (auto [brightness, glow] : {std::pair{0.0f, 0.0f}, {10.0f, 10.0f}, {0.0f, 10.0f}, {10.0f, 0.0f}}) {
    RenderSettings settings;
    settings.brightness = brightness;
    settings.glow = glow;
    const RenderOptions o = sized(48, 27);
    expectStable(frame::packScene(*s, settings, o), o,
                 "brightness " + std::to_string(brightness) + " glow " + std::to_string(glow));
  }
}

// ---- Contact and crowd cases (states placed exactly where the game can only get close) ----------------------------

TEST(Stability, BallsTouchingWallBrickAndPaddle) {
  sim::State s = fieldState();
  const sim::Brick& brick = s.bricks[75];
  s.balls[0] = sim::Ball{20.0f - 0.7f, 0.0f, 0.1f, 0.3f, sim::kBallFlying, 0xff4080ffu};                  // right wall
  s.balls[1] = sim::Ball{brick.x, brick.y - 0.6f - 0.7f, 0.0f, 0.3f, sim::kBallFlying, 0xff40ff80u};      // brick bottom
  s.balls[2] = sim::Ball{s.paddle.x, s.paddle.y + 0.4f + 0.7f, 0.0f, 0.0f, sim::kBallHeld, 0xffffffffu};  // paddle top
  s.balls[3] = sim::Ball{-20.0f + 0.7f, 16.0f - 0.7f, -0.1f, 0.3f, sim::kBallFlying, 0xff8040ffu};        // corner
  const RenderOptions o = sized(64, 36);
  expectStable(frame::packScene(s, RenderSettings{}, o), o, "contacts");
}

TEST(Stability, DebrisPiledInACorner) {
  sim::State s = fieldState();
  // Ten layers of cubes stacked in the bottom-left corner, touching each other, the wall and the floor.
  for (int layer = 0; layer < 10; ++layer) {
    for (int i = 0; i < 60; ++i) {
      sim::Particle p;
      p.pos = {-19.5f + 0.6f * static_cast<float>(i % 6), -14.5f + 0.6f * static_cast<float>(layer),
               -2.7f + 0.6f * static_cast<float>(i / 6), 1.0f};
      p.vel = {0.0f, 0.0f, 0.0f, 0.0f};
      p.color = {1.0f, 0.3f, 0.1f, 0.1f * static_cast<float>(i)};
      s.debris.push_back(p);
    }
  }
  const RenderOptions o = sized(40, 24);
  expectStable(frame::packScene(s, RenderSettings{}, o), o, "pile");
}

TEST(Stability, MaximumDebris8192) {
  sim::State s = fieldState();
  for (int i = 0; i < 8192; ++i) {
    sim::Particle p;
    p.pos = {-19.5f + 39.0f * static_cast<float>(i % 97) / 96.0f, -14.5f + 0.25f * static_cast<float>(i % 13),
             -2.7f + 5.4f * static_cast<float>(i % 11) / 10.0f, 1.0f};
    p.vel = {0.0f, 0.0f, 0.0f, 0.0f};
    p.color = {0.2f, 0.9f, 1.0f, 0.37f * static_cast<float>(i)};
    s.debris.push_back(p);
  }
  const RenderOptions o = sized(12, 7);
  const PackedScene scene = frame::packScene(s, RenderSettings{}, o);
  EXPECT_EQ(scene.counts.debris, 8192u);
  expectStable(scene, o, "8192 debris");
}

TEST(Stability, EmptyFieldAndEscapingRays) {
  sim::State s = fieldState();
  for (sim::Brick& b : s.bricks) b.hits = 0;
  for (sim::Ball& b : s.balls) b = sim::Ball{};
  const RenderOptions o = sized(48, 27);
  const PackedScene scene = frame::packScene(s, RenderSettings{}, o);
  EXPECT_EQ(scene.counts.bricks + scene.counts.balls + scene.counts.debris, 0u);
  expectStable(scene, o, "empty field");
  // Rays leaving the arena must escape within their budget, whatever their direction.
  const float origin[3] = {0.0f, 0.0f, 48.0f};
  for (const auto& d : {std::array<float, 3>{0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f}, {0.6f, 0.8f, 0.0f}, {-1.0f, 0.0f, 0.0f}}) {
    const render_cpu::PixelProbe p = render_cpu::probeRay(scene, origin, d.data(), 1024);
    EXPECT_FALSE(p.hit);
    EXPECT_GT(p.t, 100.0f);
    EXPECT_LE(p.steps, 1024u);
  }
}

TEST(Stability, GrazingRaysAlongFloorAndWalls) {
  const replay::Trace t = test::loadTrace("bench_1.rtrace");
  const RenderOptions o = sized(40, 24);
  const PackedScene scene = sceneAt(t, 600, o);
  // Rays skimming just above the floor and just inside a wall: they crawl, and must stay finite and in budget.
  const float floorOrigin[3] = {-30.0f, -14.49f, 2.9f};
  const float floorDir[3] = {1.0f, 0.0f, 0.0f};
  const float wallOrigin[3] = {19.999f, -14.0f, 2.5f};
  const float wallDir[3] = {0.0f, 1.0f, 0.0f};
  for (const float* o3 : {floorOrigin, wallOrigin}) {
    const float* d3 = o3 == floorOrigin ? floorDir : wallDir;
    // A smaller budget walks the same path and stops at exactly min(budget, the steps the ray needs on its own); a
    // ray that finishes within the budget ends where it ends with any larger one.
    const render_cpu::PixelProbe wide = render_cpu::probeRay(scene, o3, d3, 1024);
    EXPECT_TRUE(std::isfinite(wide.t));
    EXPECT_LT(wide.steps, 1024u) << "a grazing ray never finished";
    for (unsigned budget : {1u, 8u, 72u}) {
      const render_cpu::PixelProbe p = render_cpu::probeRay(scene, o3, d3, budget);
      EXPECT_EQ(p.steps, std::min(budget, wide.steps)) << "budget " << budget;
      EXPECT_TRUE(std::isfinite(p.t));
      if (wide.steps <= budget) {
        EXPECT_EQ(p.t, wide.t);
        EXPECT_EQ(p.hit, wide.hit);
      } else {
        EXPECT_LT(p.t, wide.t) << "a cut march must not have travelled as far";
      }
    }
  }
}

// ---- Properties of the distance field -----------------------------------------------------------------------------
//
// Sphere tracing is only safe if the scene distance never claims more free space than there is. Sampled over a busy
// frame (bricks, balls, debris, walls) and the crowd (1024 debris many deep, every brick gone): the field is
// 1-Lipschitz (it never changes faster than the distance between two points), every point inside the free ball it
// claims is outside all geometry, and away from the creases where the nearest object changes its gradient has length 1.

struct FieldCase {
  const char* trace;
  std::uint32_t tick;
};
const FieldCase kFieldCases[] = {{"bench_2.rtrace", 2000}, {"hard/crowd.rtrace", 5000}, {"hard/twelve_balls.rtrace", 250}};

struct Sampler {
  std::uint64_t state;
  float unit() {  // [0, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(state >> 40) / 16777216.0f;
  }
  std::array<float, 3> inArena() {  // the field and a margin around it, in front of the back panel
    return {-21.0f + 42.0f * unit(), -15.0f + 32.0f * unit(), -3.0f + 9.0f * unit()};
  }
  std::array<float, 3> inBall(const std::array<float, 3>& c, float r) {
    for (;;) {
      const float x = 2.0f * unit() - 1.0f, y = 2.0f * unit() - 1.0f, z = 2.0f * unit() - 1.0f;
      if (x * x + y * y + z * z <= 1.0f) return {c[0] + r * x, c[1] + r * y, c[2] + r * z};
    }
  }
};

// Runs `body(scene, sampler)` for every field case, with a sampler seeded per case and per test.
template <typename Body>
void forEachField(std::uint64_t salt, Body&& body) {
  for (const FieldCase& c : kFieldCases) {
    SCOPED_TRACE(c.trace);
    const replay::Trace t = test::loadTrace(c.trace);
    const PackedScene scene = sceneAt(t, c.tick, sized(8, 8));
    Sampler rng{salt + c.tick};
    body(scene, rng);
  }
}

double distance(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  const double x = double(a[0]) - b[0], y = double(a[1]) - b[1], z = double(a[2]) - b[2];
  return std::sqrt(x * x + y * y + z * z);
}

TEST(DistanceField, IsOneLipschitz) {
  forEachField(0x5DF0u, [](const PackedScene& scene, Sampler& rng) {
    for (int i = 0; i < 20000; ++i) {
      const std::array<float, 3> p = rng.inArena();
      const std::array<float, 3> q = rng.inBall(p, 2.0f);
      const double dp = render_cpu::sceneDistance(scene, p.data()), dq = render_cpu::sceneDistance(scene, q.data());
      ASSERT_LE(std::fabs(dp - dq), distance(p, q) * (1.0 + 1e-4) + 1e-5)
          << "at (" << p[0] << ", " << p[1] << ", " << p[2] << ") and (" << q[0] << ", " << q[1] << ", " << q[2] << ")";
    }
  });
}

TEST(DistanceField, NeverOverestimatesTheFreeSpace) {
  forEachField(0xF4EEu, [](const PackedScene& scene, Sampler& rng) {
    int outside = 0;
    for (int i = 0; i < 2000; ++i) {
      const std::array<float, 3> p = rng.inArena();
      const float d = render_cpu::sceneDistance(scene, p.data());
      if (d <= 0.0f) continue;
      ++outside;
      for (int k = 0; k < 32; ++k) {
        const std::array<float, 3> q = rng.inBall(p, d * 0.999f);
        ASSERT_GT(render_cpu::sceneDistance(scene, q.data()), -1e-5f)
            << "a point " << distance(p, q) << " from (" << p[0] << ", " << p[1] << ", " << p[2]
            << ") is inside geometry although the field claims " << d << " of free space";
      }
    }
    EXPECT_GT(outside, 1000);
  });
}

TEST(DistanceField, GradientHasUnitLengthAwayFromCreases) {
  forEachField(0x6EADu, [](const PackedScene& scene, Sampler& rng) {
    int tested = 0, unit = 0;
    const float h = 1e-3f;
    for (int i = 0; i < 5000; ++i) {
      const std::array<float, 3> p = rng.inArena();
      if (render_cpu::sceneDistance(scene, p.data()) < 0.01f) continue;  // outside geometry, clear of surfaces
      double g2 = 0.0;
      for (int axis = 0; axis < 3; ++axis) {
        std::array<float, 3> a = p, b = p;
        a[axis] += h;
        b[axis] -= h;
        const double g = (double(render_cpu::sceneDistance(scene, a.data())) - render_cpu::sceneDistance(scene, b.data())) /
                         (double(a[axis]) - b[axis]);
        g2 += g * g;
      }
      ++tested;
      unit += std::fabs(std::sqrt(g2) - 1.0) < 0.02 ? 1 : 0;
    }
    ASSERT_GT(tested, 1000);
    EXPECT_GE(unit, tested * 97 / 100) << unit << " of " << tested << " gradients have unit length";
  });
}

// ---- Counted work (the profile's counts) ---------------------------------------------------------------------------

std::uint64_t stageSum(const frame::Profile& p, std::uint32_t counter, bool withNormals) {
  std::uint64_t sum = 0;
  for (std::uint32_t s = 0; s < shade::PROFILE_STAGES; ++s) {
    if (withNormals || s != shade::STAGE_NORMALS) sum += p.work[s][counter];
  }
  return sum;
}

// The counts must add up to the frame's own rays and scene evaluations, must not depend on the thread count, and
// without culling must be the brute-force products: every scene evaluation tests every live brick, every debris and
// (where the balls are part of the scene: the primary march and the normals) every ball. With the savings a frame does
// the same primary and normal evaluations (its image is the same) and tests fewer objects; its shadow rays evaluate
// fewer steps (those proven clear, and none once a ray has left the scene for good), the key light's far fewer.
TEST(Profile, CountsAddUpAndTheFullWorkloadTestsEveryObject) {
  const replay::Trace t = test::loadTrace("bench_1.rtrace");
  RenderOptions o = sized(40, 24);
  o.profile = true;
  const PackedScene needed = sceneAt(t, 1800, o);
  PackedScene all = needed;
  all.data.frame.savings = 0u;
  const shade::FrameParams& fp = needed.data.frame;
  std::uint64_t liveBricks = 0;
  for (const shade::Brick& b : needed.data.bricks) liveBricks += b.hits != 0 ? 1 : 0;
  ASSERT_EQ(fp.lightCount, 2u);
  ASSERT_GT(fp.debrisCount, 0u);
  ASSERT_GT(liveBricks, 0u);

  const CpuFrame full = render_cpu::renderScene(all, o);
  const CpuFrame saved = render_cpu::renderScene(needed, o);
  for (const CpuFrame* c : {&full, &saved}) {
    ASSERT_TRUE(c->frame.profile);
    EXPECT_EQ(stageSum(*c->frame.profile, shade::COUNT_RAYS, false), c->frame.rays);
    EXPECT_EQ(stageSum(*c->frame.profile, shade::COUNT_SCENE_EVALS, true), c->frame.evals);
  }
  o.threads = 1;
  EXPECT_EQ(render_cpu::renderScene(needed, o).frame.profile->work, saved.frame.profile->work) << "1 thread";

  const frame::Profile& p = *full.frame.profile;
  const std::uint64_t hits = p.work[shade::STAGE_NORMALS][shade::COUNT_RAYS];
  for (std::uint32_t s : {shade::STAGE_PRIMARY, shade::STAGE_NORMALS, shade::STAGE_BALL_LIGHT, shade::STAGE_BALL_LIGHT + 1}) {
    SCOPED_TRACE(frame::stageName(s));
    const frame::StageWork& w = p.work[s];
    const std::uint64_t evals = w[shade::COUNT_SCENE_EVALS];
    EXPECT_GT(evals, 0u);
    EXPECT_EQ(w[shade::COUNT_BRICKS], evals * liveBricks);
    EXPECT_EQ(w[shade::COUNT_DEBRIS], evals * fp.debrisCount);
    // Shadow rays leave the balls out (they are lights); a ball light's stage reads its ball once per lit surface.
    EXPECT_EQ(w[shade::COUNT_BALLS], s < shade::STAGE_KEY_LIGHT ? evals * fp.ballCount : hits);
    EXPECT_EQ(w[shade::COUNT_CULL_GROUPS] + w[shade::COUNT_GRID_WORDS], 0u) << "nothing culls without the savings";
  }
  EXPECT_EQ(p.work[shade::STAGE_HALOS][shade::COUNT_BALLS], std::uint64_t{o.width} * o.height * fp.ballCount);

  const frame::Profile& q = *saved.frame.profile;
  for (std::uint32_t s = 0; s < shade::PROFILE_STAGES; ++s) {
    SCOPED_TRACE(frame::stageName(s));
    if (s < shade::STAGE_KEY_LIGHT) {
      EXPECT_EQ(q.work[s][shade::COUNT_SCENE_EVALS], p.work[s][shade::COUNT_SCENE_EVALS]);
    } else {
      EXPECT_LE(q.work[s][shade::COUNT_SCENE_EVALS], p.work[s][shade::COUNT_SCENE_EVALS]);
    }
    EXPECT_EQ(q.work[s][shade::COUNT_RAYS], p.work[s][shade::COUNT_RAYS]);
    EXPECT_LE(q.work[s][shade::COUNT_DEBRIS], p.work[s][shade::COUNT_DEBRIS]);
    EXPECT_LE(q.work[s][shade::COUNT_BRICKS], p.work[s][shade::COUNT_BRICKS]);
  }
  EXPECT_LT(q.work[shade::STAGE_KEY_LIGHT][shade::COUNT_DEBRIS], p.work[shade::STAGE_KEY_LIGHT][shade::COUNT_DEBRIS]);
  EXPECT_LT(4 * q.work[shade::STAGE_KEY_LIGHT][shade::COUNT_SCENE_EVALS], p.work[shade::STAGE_KEY_LIGHT][shade::COUNT_SCENE_EVALS])
      << "the key light's shadow rays should leave the scene and stop";
  EXPECT_GT(q.work[shade::STAGE_PRIMARY][shade::COUNT_CULL_GROUPS], 0u);
}

// ---- The soft shadows' proofs (shade/march.h) -------------------------------------------------------------------------
//
// The shadow loop skips steps and stops rays on lower bounds of the distance; the images with and without the savings
// are compared elsewhere. Here the bounds themselves are checked where they are used, against the distances they
// bound, on scenes with the field full, a pile of debris touching the walls and the floor, and the field empty.
std::vector<PackedScene> boundScenes() {
  const replay::Trace t = test::loadTrace("bench_1.rtrace");
  const RenderOptions o = sized(32, 18);
  std::vector<PackedScene> scenes{sceneAt(t, 600, o), sceneAt(t, 1800, o)};
  sim::State pile = fieldState();
  for (int i = 0; i < 300; ++i) {
    sim::Particle p;
    p.pos = {19.5f - 0.6f * static_cast<float>(i % 10), -14.5f + 0.6f * static_cast<float>(i / 30),
             -2.7f + 0.6f * static_cast<float>((i / 10) % 3), 1.0f};
    p.color = {1.0f, 0.5f, 0.2f, 0.3f * static_cast<float>(i)};
    pile.debris.push_back(p);
  }
  scenes.push_back(frame::packScene(pile, RenderSettings{}, o));
  sim::State empty = fieldState();
  for (sim::Brick& b : empty.bricks) b.hits = 0;
  scenes.push_back(frame::packScene(empty, RenderSettings{}, o));
  // Debris where the game never puts any: a sparse curtain in front of the arena, in the key light's way (the opaque
  // box must grow to hold it; the debris grid is not built, so the groups bound them).
  sim::State curtain = fieldState();
  for (int i = 0; i < 64; ++i) {
    sim::Particle p;
    p.pos = {-18.0f + 2.5f * static_cast<float>(i % 16), 2.0f + 3.0f * static_cast<float>(i / 16), 7.0f, 1.0f};
    p.color = {0.3f, 1.0f, 0.4f, 0.2f * static_cast<float>(i)};
    curtain.debris.push_back(p);
  }
  scenes.push_back(frame::packScene(curtain, RenderSettings{}, o));
  return scenes;
}

TEST(ShadowBounds, EveryBoundIsBelowTheDistanceItBounds) {
  // A lattice over the arena and beyond it, offset so that points fall on no symmetry plane.
  constexpr float kTolerance = 1e-4f;  // rounding; the loop's margin is 1/64
  int checked = 0, farFromEverything = 0;
  for (const PackedScene& scene : boundScenes()) {
    for (float x = -27.3f; x <= 27.0f; x += 1.37f) {
      for (float y = -16.1f; y <= 22.0f; y += 1.29f) {
        for (float z = -5.3f; z <= 12.0f; z += 0.83f) {
          const float p[3] = {x, y, z};
          for (float cap : {0.5f, 2.0f, 40.0f}) {
            const render_cpu::BoundsProbe b = render_cpu::probeBounds(scene, p, cap);
            ASSERT_EQ(b.probeArena, b.arena) << x << "," << y << "," << z;
            ASSERT_LE(b.cavity, b.arena + kTolerance) << x << "," << y << "," << z;
            ASSERT_LE(b.probeObjects, b.objects + kTolerance) << x << "," << y << "," << z << " cap " << cap;
            // The capped distance is min(distance, cap) in the sense the loop needs: exact below the cap.
            const float full = std::min(b.arena, b.objects);
            if (full < cap) {
              ASSERT_EQ(b.capped, full) << x << "," << y << "," << z;
            } else {
              ASSERT_GE(b.capped, cap) << x << "," << y << "," << z;
            }
            farFromEverything += b.probeObjects > 3.0f ? 1 : 0;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(farFromEverything, checked / 10) << "the bounds should be useful, not only safe";
}

TEST(ShadowBounds, ASettledRayNeverComesWithinItsCapAgain) {
  // Shadow rays toward the key light and along other directions from surface points of each scene: wherever the
  // loop would stop, every later step's distance must be at least its cap, up to the march's escape distance.
  int settled = 0;
  for (const PackedScene& scene : boundScenes()) {
    const shade::FrameParams& f = scene.data.frame;
    for (unsigned py = 0; py < f.height; py += 2) {
      for (unsigned px = 0; px < f.width; px += 2) {
        const render_cpu::PixelProbe hit = render_cpu::probePixel(scene, px, py);
        if (!hit.hit) continue;
        const glm::vec3 surface = glm::vec3(hit.position[0], hit.position[1], hit.position[2]) +
                                  glm::vec3(hit.normal[0], hit.normal[1], hit.normal[2]) * 0.01f;
        // Toward the key light, steeply away, and rays that leave slowly on one axis or rise slowly off the floor
        // (slower than the cap grows: those must not settle).
        for (glm::vec3 dir : {glm::vec3(-8.0f, 30.0f, 36.0f) - surface, glm::vec3(0.3f, 1.0f, 0.2f), glm::vec3(-1.0f, 0.2f, 0.5f),
                              glm::vec3(0.02f, 0.05f, 1.0f), glm::vec3(1.0f, 0.04f, 0.03f), glm::vec3(0.1f, 1.0f, 0.06f)}) {
          dir = glm::normalize(dir);
          const float ro[3] = {surface.x, surface.y, surface.z};
          const float rd[3] = {dir.x, dir.y, dir.z};
          for (float res : {1.0f, 0.4f}) {
            for (float t = 0.05f; t < 60.0f; t += 0.5f) {
              if (!render_cpu::shadowSettledAt(scene, ro, rd, t, res)) continue;
              ++settled;
              for (float later = t; later < 100.0f; later += 0.25f) {
                const glm::vec3 q = surface + dir * later;
                const float p[3] = {q.x, q.y, q.z};
                const render_cpu::BoundsProbe b = render_cpu::probeBounds(scene, p, 1.0e30f);
                ASSERT_GE(std::min(b.arena, b.objects), render_cpu::shadowCapAt(res, later))
                    << "settled at t " << t << " but near something at " << later;
              }
              break;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(settled, 100) << "rays toward the key light should settle";
}

// ---- The frame set and sizes parsers -----------------------------------------------------------------------------

TEST(Frames, ParsesRangesAndRefusesNonsense) {
  auto f = frame::parseFrames("10:20:5", 100);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f->ticks, (std::vector<std::uint32_t>{10, 15, 20}));
  EXPECT_EQ(frame::parseFrames("7", 100)->ticks, std::vector<std::uint32_t>{7});
  for (const char* bad : {"", "a", "5:3", "1:2:0", "1:200", "1:2:3:4", "-1"}) {
    EXPECT_FALSE(frame::parseFrames(bad, 100).ok()) << bad;
  }
  auto huge = frame::parseFrames("0:10:4294967296", 100);
  ASSERT_FALSE(huge.ok());
  EXPECT_NE(huge.error().message.find("4294967296 is too large"), std::string::npos) << huge.error().message;
  EXPECT_EQ(frame::parseSize("480p")->width, 854u);
  EXPECT_EQ(frame::parseSize("4k")->height, 2160u);
  EXPECT_EQ(frame::parseSize("3x7")->height, 7u);
  EXPECT_EQ(frame::parseSize("1080P")->width, 1920u);  // sizes are typed by people: any case
  EXPECT_EQ(frame::parseSize("640X360")->height, 360u);
  for (const char* bad : {"0x5", "5x0", "4000x100", "x", "12", "axb"}) EXPECT_FALSE(frame::parseSize(bad).ok()) << bad;
}

// The heat map's colours as its comment states them: black where equal, magenta for NaN or infinity, red rising
// with log2 of the distance ((log2 u + 1) / 24 of the ramp: 1 ULP at 1/24, 2^11 at one half, 2^23 at the top),
// then green over red; blue marks every differing pixel.
TEST(Frames, UlpHeatmapColours) {
  const std::vector<std::uint8_t> rgb = frame::ulpHeatmap({0u, UINT32_MAX, 1u, 2048u, 1u << 23, 1u << 30});
  ASSERT_EQ(rgb.size(), 18u);
  const std::vector<std::uint8_t> expected = {
      0, 0, 0,          // equal
      255, 0, 255,      // NaN or infinity
      21, 0, 60,        // 1 ULP: 255 * 2/24
      255, 0, 60,       // 2^11: t = 1/2, red full, no green yet
      255, 255, 60,     // 2^23: t = 1
      255, 255, 60};    // beyond: clamped
  EXPECT_EQ(rgb, expected);
}

// A non-finite HDR value never matches (even the same NaN bits), and its display bytes are still compared: a pixel
// whose display differs only in a NaN channel counts as a display difference, so that no display pixel differing
// means equal display bytes (what a bug report's reader checks against the display hashes).
TEST(Frames, CompareCountsNonFiniteValuesAndTheirDisplayBytes) {
  frame::Frame ref, test;
  ref.width = test.width = 2;
  ref.height = test.height = 1;
  ref.hdr = {0.5f, 0.5f, 0.5f, 1.0f, 1.0f, 1.0f};
  ref.display = {128, 128, 128, 255, 255, 255};
  test = ref;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ref.hdr[1] = test.hdr[1] = nan;  // pixel 0: the same NaN in both, same display bytes
  test.hdr[3] = nan;               // pixel 1: a NaN where the reference is finite, and its display byte differs
  test.display[3] = 0;
  const frame::FrameDiff d = frame::compareFrames(ref, test);
  EXPECT_EQ(d.nonFinite, 2u);
  EXPECT_EQ(d.hdrDifferingPixels, 2u);
  EXPECT_EQ(d.displayDifferingPixels, 1u);
  EXPECT_EQ(d.displayMaxLevels, 255);
}

}  // namespace
}  // namespace rad
