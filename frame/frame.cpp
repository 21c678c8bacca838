// frame/frame.cpp — what both renderers share: option checks, frame sets, sizes, scene packing, frame hashes.
#include "frame/frame.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include <fmt/format.h>
#include <xxhash.h>

#include <charconv>

#include "base/check.h"
#include "base/text.h"
#include "shade/shapes.h"

namespace rad::frame {
namespace {

bool parseU32(std::string_view s, std::uint32_t& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty();
}

}  // namespace

std::string_view accuracyName(Accuracy a) { return a == Accuracy::Strict ? "strict" : "fast"; }
std::uint32_t savingsFor(bool fullWorkload) { return fullWorkload ? kNoSavings : shade::SAVE_ALL; }
std::string_view effectsName(std::uint32_t savings) { return savings == kNoSavings ? "all" : "needed"; }
std::uint32_t savingsOf(std::string_view effects) { return savingsFor(effects == effectsName(kNoSavings)); }
std::vector<std::string> accuracyNames() {
  return {std::string(accuracyName(Accuracy::Strict)), std::string(accuracyName(Accuracy::Fast))};
}
std::vector<std::string> effectsNames() {
  return {std::string(effectsName(shade::SAVE_ALL)), std::string(effectsName(kNoSavings))};
}

std::string_view passName(Pass p) {
  static constexpr std::string_view kNames[kPassCount] = {"physics", "shapes", "render", "bloom_down", "blur_x",
                                                          "blur_y", "composite"};
  return kNames[static_cast<std::size_t>(p)];
}

std::map<std::string, double> byPassName(const PassTimes& ms) {
  std::map<std::string, double> named;
  for (std::size_t k = 0; k < kPassCount; ++k) named.emplace(passName(static_cast<Pass>(k)), ms[k]);
  return named;
}

std::string_view stageName(std::uint32_t stage) {
  static constexpr std::string_view kNames[shade::PROFILE_STAGES] = {
      "primary", "normals", "key_light", "ball_light_1", "ball_light_2", "ball_light_3", "ball_light_4", "halos"};
  CHECK(stage < shade::PROFILE_STAGES, "no such render stage");
  return kNames[stage];
}

std::string_view counterName(std::uint32_t counter) {
  static constexpr std::string_view kNames[shade::PROFILE_COUNTERS] = {"rays", "scene_evals", "bricks", "debris",
                                                                       "balls", "cull_groups", "grid_words"};
  CHECK(counter < shade::PROFILE_COUNTERS, "no such counter");
  return kNames[counter];
}

bool stageExists(std::uint32_t stage, std::uint32_t lights) {
  return stage < shade::STAGE_BALL_LIGHT || stage == shade::STAGE_HALOS || stage - shade::STAGE_BALL_LIGHT < lights;
}

Status checkOptions(const RenderOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > kMaxWidth || o.height > kMaxHeight) {
    return badInput(fmt::format("size {}x{} is outside 1x1..{}x{}", o.width, o.height, kMaxWidth, kMaxHeight));
  }
  if (o.steps && (*o.steps < 1 || *o.steps > shade::MAX_RAY_STEPS)) {
    return badInput(fmt::format("steps {} is outside 1..{}", *o.steps, shade::MAX_RAY_STEPS));
  }
  if (o.shadowSteps < 1 || o.shadowSteps > shade::MAX_SHADOW_STEPS) {
    return badInput(fmt::format("shadow steps {} is outside 1..{}", o.shadowSteps, shade::MAX_SHADOW_STEPS));
  }
  if (!(o.hitEpsilon >= limits::kMinHitEpsilon && o.hitEpsilon <= limits::kMaxHitEpsilon)) {
    return badInput(fmt::format("hit epsilon {} is outside {}..{}", o.hitEpsilon, limits::kMinHitEpsilon,
                                limits::kMaxHitEpsilon));
  }
  if (o.profileRepeats < 1 || o.profileRepeats > limits::kMaxProfileRepeats) {
    return badInput(fmt::format("profile repeats {} is outside 1..{}", o.profileRepeats, limits::kMaxProfileRepeats));
  }
  return success();
}

Result<FrameSet> parseFrames(std::string_view spec, std::uint32_t lastTick) {
  std::uint32_t parts[3] = {0, 0, 1};
  int n = 0;
  std::size_t start = 0;
  while (n < 3) {
    const std::size_t colon = spec.find(':', start);
    const std::string_view field = spec.substr(start, colon == std::string_view::npos ? std::string_view::npos : colon - start);
    if (!parseU32(field, parts[n])) {
      // Digits alone that do not fit are a number too large, not a malformed range.
      const bool digits = !field.empty() && field.find_first_not_of("0123456789") == std::string_view::npos;
      if (digits) return badInput(fmt::format("bad frame range '{}': {} is too large", spec, field));
      return badInput(fmt::format("bad frame range '{}': expected A, A:B or A:B:STEP with whole numbers", spec));
    }
    ++n;
    if (colon == std::string_view::npos) break;
    start = colon + 1;
    if (n == 3) return badInput(fmt::format("bad frame range '{}': too many fields", spec));
  }
  if (n == 1) parts[1] = parts[0];
  const auto [first, last, step] = parts;
  if (step == 0) return badInput(fmt::format("bad frame range '{}': step must be at least 1", spec));
  if (first > last) return badInput(fmt::format("bad frame range '{}': {} comes after {}", spec, first, last));
  if (last > lastTick) return badInput(fmt::format("frame {} is past the end of the trace ({} ticks)", last, lastTick));
  FrameSet set;
  for (std::uint64_t t = first; t <= last; t += step) set.ticks.push_back(static_cast<std::uint32_t>(t));
  return set;
}

Result<Size> parseSize(std::string_view typed) {
  const std::string lower = lowercase(typed);  // "1080P" and "1920X1080" mean what they say
  const std::string_view spec = lower;
  struct Preset {
    const char* name;
    Size size;
  };
  static constexpr Preset kPresets[] = {{"480p", {limits::kDefaultWidth, limits::kDefaultHeight}}, {"720p", {1280, 720}}, {"1080p", {1920, 1080}},
                                        {"2.5k", {2560, 1440}}, {"1440p", {2560, 1440}}, {"4k", {3840, 2160}}};
  for (const Preset& p : kPresets) {
    if (spec == p.name) return p.size;
  }
  const std::size_t x = spec.find('x');
  Size s{};
  if (x == std::string_view::npos || !parseU32(spec.substr(0, x), s.width) || !parseU32(spec.substr(x + 1), s.height)) {
    return badInput(fmt::format("bad size '{}': expected WxH or one of 480p, 720p, 1080p, 2.5k, 4k", typed));
  }
  if (s.width < 1 || s.height < 1 || s.width > kMaxWidth || s.height > kMaxHeight) {
    return badInput(fmt::format("size {}x{} is outside 1x1..{}x{}", s.width, s.height, kMaxWidth, kMaxHeight));
  }
  return s;
}

std::uint64_t hashHdr(const Frame& f) { return XXH3_64bits(f.hdr.data(), f.hdr.size() * sizeof(float)); }
std::uint64_t hashDisplay(const Frame& f) { return XXH3_64bits(f.display.data(), f.display.size()); }

shade::DebrisShape debrisShape(const sim::Particle& p) { return shade::shapeOfParticle(p); }

namespace {

// The box around the centres of each group's live members; lo.w = 1 marks a group with none.
std::vector<shade::CullBounds> cullBounds(const PackedScene& scene) {
  const float inf = std::numeric_limits<float>::infinity();
  const shade::CullBounds empty{glm::vec4(inf, inf, inf, 1.0f), glm::vec4(-inf, -inf, -inf, 0.0f)};
  const std::size_t debrisGroups = (scene.debris.size() + 7) / 8;
  std::vector<shade::CullBounds> out(shade::BRICK_GROUPS + debrisGroups, empty);
  const auto include = [](shade::CullBounds& g, float x, float y, float z) {
    g.lo = glm::vec4(std::min(g.lo.x, x), std::min(g.lo.y, y), std::min(g.lo.z, z), 0.0f);
    g.hi = glm::vec4(std::max(g.hi.x, x), std::max(g.hi.y, y), std::max(g.hi.z, z), 0.0f);
  };
  for (std::uint32_t i = 0; i < shade::BRICK_SLOTS; ++i) {
    const shade::Brick& b = scene.data.bricks[i];
    if (b.hits != 0u) include(out[i / 8], b.x, b.y, 0.0f);
  }
  for (std::size_t i = 0; i < scene.debris.size(); ++i) {
    const glm::vec4& c = scene.debris[i].center;
    include(out[shade::BRICK_GROUPS + i / 8], c.x, c.y, c.z);
  }
  return out;
}

// The box that holds every opaque object but the floor plane (FrameParams.opaqueLo/Hi): the arena's walls, the paddle,
// the live bricks and each debris cube's circumsphere. Soft shadows stop once they leave it for good (march.h). It holds
// them up to rounding (the walls' float extents stick out by a few 1e-7), which the shaders' CULL_MARGIN covers.
void boundOpaque(PackedScene& scene) {
  glm::vec3 lo = shade::arenaWallsLo(), hi = shade::arenaWallsHi();
  const auto include = [&](glm::vec3 centre, glm::vec3 half) {
    lo = glm::min(lo, centre - half);
    hi = glm::max(hi, centre + half);
  };
  const shade::FrameParams& f = scene.data.frame;
  include(glm::vec3(f.paddle.x, f.paddle.y, 0.0f), glm::vec3(f.paddle.z, f.paddle.w, shade::PADDLE_HALF_DEPTH));
  for (const shade::Brick& b : scene.data.bricks) {
    if (b.hits != 0u) include(glm::vec3(b.x, b.y, 0.0f), glm::vec3(shade::BRICK_HALF_X, shade::BRICK_HALF_Y, shade::BRICK_HALF_Z));
  }
  for (const shade::DebrisShape& d : scene.debris) {
    include(glm::vec3(d.center), glm::vec3(shade::DEBRIS_BOUND_RADIUS));
  }
  scene.data.frame.opaqueLo = glm::vec4(lo, 0.0f);
  scene.data.frame.opaqueHi = glm::vec4(hi, 0.0f);
}

// The box of every live brick's centre: the union of the brick groups' boxes (FrameParams.bricksLo/Hi).
void boundBricks(PackedScene& scene) {
  shade::CullBounds all = scene.cull[0];
  for (std::uint32_t g = 1; g < shade::BRICK_GROUPS; ++g) {
    const shade::CullBounds& b = scene.cull[g];
    all.lo = glm::vec4(glm::min(glm::vec3(all.lo), glm::vec3(b.lo)), std::min(all.lo.w, b.lo.w));
    all.hi = glm::vec4(glm::max(glm::vec3(all.hi), glm::vec3(b.hi)), 0.0f);
  }
  scene.data.frame.bricksLo = all.lo;
  scene.data.frame.bricksHi = all.hi;
}

// Each cell's debris floor (shade::GRID_FLOOR_BASE), given each entry's cell: the distance from the cell's column to
// the nearest debris circumsphere. Debris more than kReach cells away along x or y are at least kReach cells off, which is where every
// floor starts, so each entry need only lower the floors of the (2 kReach + 1)^2 cells around its own. Border cells
// extend to infinity outward, so that every point, in the grid or beyond it, lies in the column of its clamped cell.
// The floor's own rounding (a few ULPs) is far inside the shader's CULL_MARGIN.
std::vector<float> debrisFloors(const PackedScene& scene, const std::vector<std::uint32_t>& cellOf) {
  constexpr int kReach = 3;
  constexpr float kFar = 1e30f;
  const int w = static_cast<int>(shade::GRID_W), h = static_cast<int>(shade::GRID_H);
  const auto edge = [](int cell, int cells, float origin, bool upper) {
    if (upper ? cell == cells - 1 : cell == 0) return upper ? kFar : -kFar;
    return origin + shade::GRID_CELL * static_cast<float>(upper ? cell + 1 : cell);
  };
  std::vector<float> nearest2(shade::GRID_CELLS, kFar);
  for (std::size_t i = 0; i < scene.debris.size(); ++i) {
    const shade::DebrisShape& s = scene.debris[i];
    const int cx = static_cast<int>(cellOf[i] % shade::GRID_W), cy = static_cast<int>(cellOf[i] / shade::GRID_W);
    for (int y = std::max(cy - kReach, 0); y <= std::min(cy + kReach, h - 1); ++y) {
      const float dy = std::max(std::max(edge(y, h, shade::GRID_MIN_Y, false) - s.center.y,
                                         s.center.y - edge(y, h, shade::GRID_MIN_Y, true)), 0.0f);
      for (int x = std::max(cx - kReach, 0); x <= std::min(cx + kReach, w - 1); ++x) {
        const float dx = std::max(std::max(edge(x, w, shade::GRID_MIN_X, false) - s.center.x,
                                           s.center.x - edge(x, w, shade::GRID_MIN_X, true)), 0.0f);
        float& n2 = nearest2[static_cast<std::size_t>(y * w + x)];
        n2 = std::min(n2, dx * dx + dy * dy);
      }
    }
  }
  const float beyondReach = static_cast<float>(kReach) * shade::GRID_CELL;
  std::vector<float> floors(shade::GRID_CELLS);
  for (std::uint32_t c = 0; c < shade::GRID_CELLS; ++c) {
    floors[c] = std::min(std::sqrt(nearest2[c]), beyondReach) - shade::DEBRIS_BOUND_RADIUS;
  }
  return floors;
}

// Debris entries by cell (a counting sort: ascending index within each cell). Word 0 stays 0 (groups only) when an
// entry's centre lies outside the grid, where the cell bound would not hold.
std::vector<std::uint32_t> debrisGrid(const PackedScene& scene) {
  std::vector<std::uint32_t> grid(shade::GRID_INDEX_BASE + scene.debris.size(), 0u);
  std::vector<std::uint32_t> cellOf(scene.debris.size());
  const float maxX = shade::GRID_MIN_X + shade::GRID_CELL * static_cast<float>(shade::GRID_W);
  const float maxY = shade::GRID_MIN_Y + shade::GRID_CELL * static_cast<float>(shade::GRID_H);
  for (std::size_t i = 0; i < scene.debris.size(); ++i) {
    const glm::vec4& c = scene.debris[i].center;
    if (!(c.x >= shade::GRID_MIN_X && c.x < maxX && c.y >= shade::GRID_MIN_Y && c.y < maxY)) return grid;
    cellOf[i] = shade::gridCell(c.y, shade::GRID_MIN_Y, shade::GRID_H) * shade::GRID_W +
                shade::gridCell(c.x, shade::GRID_MIN_X, shade::GRID_W);
    ++grid[2 + cellOf[i]];  // counts, shifted one cell up
  }
  for (std::uint32_t c = 0; c < shade::GRID_CELLS; ++c) grid[2 + c] += grid[1 + c];  // starts of cells 1..
  std::vector<std::uint32_t> next(grid.begin() + 1, grid.begin() + 1 + shade::GRID_CELLS);
  for (std::size_t i = 0; i < scene.debris.size(); ++i) {
    grid[shade::GRID_INDEX_BASE + next[cellOf[i]]++] = static_cast<std::uint32_t>(i);
  }
  const std::vector<float> floors = debrisFloors(scene, cellOf);
  std::memcpy(&grid[shade::GRID_FLOOR_BASE], floors.data(), sizeof(float) * shade::GRID_CELLS);
  grid[0] = 1u;
  return grid;
}

}  // namespace

PackedScene packScene(const sim::State& state, const RenderSettings& settings, const RenderOptions& options) {
  PackedScene scene{};
  shade::FrameParams& f = scene.data.frame;
  f.width = options.width;
  f.height = options.height;
  f.maxSteps = options.steps.value_or(settings.steps);
  f.frameIndex = state.game.tick;
  f.shadowSteps = options.shadowSteps;
  f.brightness = settings.brightness;
  f.glow = settings.glow;
  f.hitEpsilon = options.hitEpsilon;
  f.bloomStrength = 0.5f * settings.glow;
  f.savings = options.savings;
  f.paddle = glm::vec4(state.paddle.x, state.paddle.y, state.paddle.halfWidth, state.paddle.halfHeight);

  // Active balls, in slot order; the first MAX_BALL_LIGHTS of them light the scene.
  std::uint32_t balls = 0;
  for (const sim::Ball& b : state.balls) {
    if (b.state == sim::kBallInactive) continue;
    shade::SceneBall& sb = scene.data.balls[balls++];
    sb.pos = glm::vec4(b.x, b.y, 0.0f, shade::BALL_RADIUS);
    sb.colour = glm::vec4(shade::unpackColour(b.colour), 1.0f);
  }
  f.ballCount = balls;
  f.lightCount = std::min(balls, shade::MAX_BALL_LIGHTS);

  std::uint32_t bricks = 0;
  for (std::size_t i = 0; i < state.bricks.size(); ++i) {
    scene.data.bricks[i] = state.bricks[i];
    bricks += state.bricks[i].hits > 0 ? 1u : 0u;
  }
  scene.debris.reserve(state.debris.size());
  for (const sim::Particle& p : state.debris) {
    if (p.pos.w >= 0.5f) scene.debris.push_back(debrisShape(p));
  }
  f.debrisCount = static_cast<std::uint32_t>(scene.debris.size());
  scene.cull = cullBounds(scene);
  scene.grid = debrisGrid(scene);
  boundOpaque(scene);
  boundBricks(scene);
  scene.counts = SceneCounts{bricks, balls, f.debrisCount, f.lightCount};
  return scene;
}

Result<Advance> TraceFrames::advance(const TickHook& onTick) {
  if (next_ == frames_.ticks.size()) return Advance::End;
  const std::uint32_t tick = frames_.ticks[next_++];
  if (next_ == 1) {
    auto start = replay::stateAt(trace_, tick);
    if (!start) return start.error();
    state_ = std::move(*start);
    return Advance::Jump;
  }
  while (state_.game.tick < tick) {
    const sim::TickReport report = sim::step(state_, trace_.inputs[state_.game.tick]);
    if (onTick) {
      if (auto s = onTick(state_, report); !s) return s.error();
    }
  }
  return Advance::Continue;
}

RenderSettings TraceFrames::settings() const { return replay::renderSettingsAt(trace_, state_.game.tick); }

}  // namespace rad::frame
