// sim/state_io.cpp — canonical bytes, hashes and keyframe decoding of a State.
//
// The canonical form is the raw little-endian memory of each part in Part order; the debris part is its particle
// count (u32) followed by the particles. All part structs are padding-free (checked below), so raw memory is canonical.
#include <bit>
#include <cmath>
#include <cstring>
#include <type_traits>

#include <xxhash.h>

#include "sim.h"

namespace rad::sim {
namespace {

static_assert(std::endian::native == std::endian::little, "canonical state bytes assume a little-endian host");
static_assert(sizeof(Game) == 11 * 4 && sizeof(Paddle) == 4 * 4 && sizeof(Ball) == 6 * 4 && sizeof(Rng) == 16 && sizeof(RngState) == 32,
              "state parts must be padding-free: their raw bytes are the canonical serialization");
static_assert(std::is_trivially_copyable_v<Ball> && std::is_trivially_copyable_v<Particle>);

constexpr std::size_t kFixedBytes =
    sizeof(Game) + sizeof(Paddle) + sizeof(Ball) * kMaxBalls + sizeof(Brick) * kBrickSlots + 4 + sizeof(RngState);

std::uint64_t hashBytes(const void* data, std::size_t size) { return XXH3_64bits(data, size); }

template <typename T>
void append(std::vector<std::uint8_t>& out, const T* data, std::size_t count) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(data);
  out.insert(out.end(), bytes, bytes + sizeof(T) * count);
}

// Reads fixed-size records from a byte span, remembering whether it ran short.
struct Reader {
  std::span<const std::uint8_t> bytes;
  std::size_t at = 0;
  bool shortRead = false;
  template <typename T>
  void read(T* out, std::size_t count) {
    const std::size_t n = sizeof(T) * count;
    if (bytes.size() - at < n) {
      shortRead = true;
      return;
    }
    std::memcpy(static_cast<void*>(out), bytes.data() + at, n);
    at += n;
  }
};

bool sane(float v) { return std::isfinite(v) && v > -1.0e6f && v < 1.0e6f; }
bool sane(const glm::vec4& v) { return sane(v.x) && sane(v.y) && sane(v.z) && sane(v.w); }

bool valid(const State& s) {
  const Game& g = s.game;
  if (g.level >= static_cast<std::uint32_t>(kLevelCount) || g.autoplay > 1u || g.debrisEnabled > 1u) return false;
  if (g.debrisCap < kMinDebrisCap || g.debrisCap > kMaxDebrisCap || s.debris.size() > g.debrisCap) return false;
  if (!sane(s.paddle.x) || !sane(s.paddle.y) || !sane(s.paddle.halfWidth) || !sane(s.paddle.halfHeight)) return false;
  for (const Ball& b : s.balls) {
    if (b.state > kBallHeld || !sane(b.x) || !sane(b.y) || !sane(b.vx) || !sane(b.vy)) return false;
  }
  for (const Brick& b : s.bricks) {
    if (b.hits > 255u || !sane(b.x) || !sane(b.y)) return false;
  }
  for (const Particle& p : s.debris) {
    if (!sane(p.pos) || !sane(p.vel) || !sane(p.color)) return false;
  }
  return (s.rng.game.inc & 1u) == 1u && (s.rng.debris.inc & 1u) == 1u;
}

}  // namespace

// The particle count goes in as the seed, so an empty list and a list of zero-filled particles differ.
std::uint64_t hashDebris(std::span<const Particle> debris) {
  return XXH3_64bits_withSeed(debris.data(), debris.size() * sizeof(Particle), debris.size());
}

std::string_view partName(Part part) {
  switch (part) {
    case Part::Game: return "game";
    case Part::Paddle: return "paddle";
    case Part::Balls: return "balls";
    case Part::Bricks: return "bricks";
    case Part::Debris: return "debris";
    case Part::Rng: return "rng";
  }
  return "?";
}

StateHash hashState(const State& s) {
  StateHash h{};
  h.parts[static_cast<int>(Part::Game)] = hashBytes(&s.game, sizeof s.game);
  h.parts[static_cast<int>(Part::Paddle)] = hashBytes(&s.paddle, sizeof s.paddle);
  h.parts[static_cast<int>(Part::Balls)] = hashBytes(s.balls.data(), sizeof s.balls);
  h.parts[static_cast<int>(Part::Bricks)] = hashBytes(s.bricks.data(), sizeof s.bricks);
  h.parts[static_cast<int>(Part::Debris)] = hashDebris(s.debris);
  h.parts[static_cast<int>(Part::Rng)] = hashBytes(&s.rng, sizeof s.rng);
  h.whole = hashBytes(h.parts.data(), sizeof h.parts);
  return h;
}

std::vector<std::uint8_t> serializeState(const State& s) {
  std::vector<std::uint8_t> out;
  out.reserve(kFixedBytes + s.debris.size() * sizeof(Particle));
  append(out, &s.game, 1);
  append(out, &s.paddle, 1);
  append(out, s.balls.data(), s.balls.size());
  append(out, s.bricks.data(), s.bricks.size());
  const auto count = static_cast<std::uint32_t>(s.debris.size());
  append(out, &count, 1);
  append(out, s.debris.data(), s.debris.size());
  append(out, &s.rng, 1);
  return out;
}

std::optional<State> deserializeState(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kFixedBytes) return std::nullopt;
  State s{};
  Reader r{bytes};
  r.read(&s.game, 1);
  r.read(&s.paddle, 1);
  r.read(s.balls.data(), s.balls.size());
  r.read(s.bricks.data(), s.bricks.size());
  std::uint32_t count = 0;
  r.read(&count, 1);
  // The count is checked against the bytes actually present before anything is allocated.
  if (r.shortRead || count > kMaxDebrisCap || (bytes.size() - kFixedBytes) != std::size_t{count} * sizeof(Particle)) {
    return std::nullopt;
  }
  s.debris.reserve(kMaxDebrisCap);
  s.debris.resize(count);
  r.read(s.debris.data(), count);
  r.read(&s.rng, 1);
  if (r.shortRead || r.at != bytes.size() || !valid(s)) return std::nullopt;
  return s;
}

}  // namespace rad::sim
