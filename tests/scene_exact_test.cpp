// tests/scene_exact_test.cpp — the shortcuts that let the strict GPU kernels take fewer exact roots and divisions
// (shade/nearest.h: rootCanMatter, groupNearest, quotientBound) against the plain evaluation they stand for. Each shortcut claims "same bits as doing the work"; these tests do the work and compare, over random inputs
// and over the inputs built to break them (keys one ulp apart, so that two roots round to one distance; bounds hit
// exactly; distances near zero and below -r).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "shade/contract.h"
#include "shade/nearest.h"

namespace rad::shade {
namespace {

float nextUp(float x, int ulps) {
  std::uint32_t b = std::bit_cast<std::uint32_t>(x);
  return std::bit_cast<float>(x >= 0.0f ? b + static_cast<std::uint32_t>(ulps) : b - static_cast<std::uint32_t>(ulps));
}

// A distance to fold against: anything from deep inside (-1) to far away, with some exactly zero.
float randomBest(std::mt19937& rng) {
  std::uniform_int_distribution<int> pick(0, 5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  switch (pick(rng)) {
    case 0: return 0.0f;
    case 1: return -unit(rng);
    case 2: return std::ldexp(unit(rng), -std::uniform_int_distribution<int>(0, 40)(rng));
    default: return std::ldexp(unit(rng), std::uniform_int_distribution<int>(-8, 8)(rng));
  }
}

float randomRounding(std::mt19937& rng) {
  static const float kRadii[] = {0.0f, 0.12f, 0.2f, 0.35f, 1.0e-3f};  // cubes, bricks, the paddle, balls
  return kRadii[std::uniform_int_distribution<int>(0, 4)(rng)];
}

// The plain fold over eight objects in order, as the fast kernels and the full workload evaluate them.
SceneHit foldInOrder(SceneHit h, const float keys[8], float r, uint material, uint first) {
  for (uint j = 0; j < 8; ++j) {
    if (keys[j] >= NO_KEY) continue;
    const float d = distanceOfKey(keys[j], r);
    if (d < h.d) {
      h = makeHit(d, material, first + j);
    }
  }
  return h;
}

TEST(SceneExact, DistanceOfKeyIsTheBoxDistanceBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-4.0f, 4.0f);
  for (int i = 0; i < 200000; ++i) {
    const vec3 p(coord(rng), coord(rng), coord(rng));
    const vec3 half(std::abs(coord(rng)) + 0.3f, std::abs(coord(rng)) + 0.3f, std::abs(coord(rng)) + 0.3f);
    const float r = randomRounding(rng);
    const BoxParts parts = roundBoxParts(p, half, r);
    const float expected = boxDistance(parts) - r;
    ASSERT_EQ(std::bit_cast<std::uint32_t>(distanceOfKey(boxKey(parts), r)), std::bit_cast<std::uint32_t>(expected))
        << "p " << p.x << " " << p.y << " " << p.z;
  }
}

TEST(SceneExact, RootBoundNeverSkipsARootThatMatters) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uint64_t skipped = 0, checked = 0;
  for (int i = 0; i < 400000; ++i) {
    const float best = randomBest(rng);
    const float r = randomRounding(rng);
    const float bound = rootBound(best, r);
    // Keys at the bound and a few ulps either side, plus random keys around the distance that ties best.
    const float reach = std::max(best + r, 1.0e-30f);
    std::vector<float> keys = {bound, nextUp(bound, 1), nextUp(bound, 2), reach * reach, nextUp(reach * reach, 1),
                               reach * reach * (0.5f + unit(rng)), unit(rng) * 4.0f};
    if (bound > 0.0f) keys.push_back(nextUp(bound, -1));
    for (float k : keys) {
      if (!(k > 0.0f) || !std::isfinite(k)) continue;
      ++checked;
      if (rootCanMatter(k, best, r)) continue;  // what the strict kernels test: the rest is skipped
      ++skipped;
      const float d = distanceOfKey(k, r);
      ASSERT_GE(d, best) << "skipped a root that brings the distance below best: k " << k << " best " << best
                         << " r " << r;
      if (r == 0.0f) {
        ASSERT_GT(d, best) << "skipped a cube that ties best: k " << k << " best " << best;
      }
    }
  }
  // The bound must also be useful: most keys beyond the tie point are skipped (a bound of +inf would pass the
  // safety check above and save nothing).
  EXPECT_GT(skipped, checked / 3) << skipped << " of " << checked;
}

TEST(SceneExact, GroupNearestEqualsTheFoldInOrderTiesIncluded) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<int> coin(0, 3);
  std::uint64_t tiesResolved = 0, replaced = 0;
  for (int i = 0; i < 400000; ++i) {
    const float r = randomRounding(rng);
    // A base key, and the others a few ulps above it (roots that round alike), equal to it, far, gone or inside.
    const float base = std::ldexp(0.5f + unit(rng), std::uniform_int_distribution<int>(-30, 6)(rng));
    float keys[8];
    for (float& k : keys) {
      switch (coin(rng)) {
        case 0: k = nextUp(base, std::uniform_int_distribution<int>(0, 4)(rng)); break;
        case 1: k = base * (1.0f + unit(rng)); break;
        case 2: k = unit(rng) < 0.5f ? NO_KEY : -unit(rng) * 0.1f; break;
        default: k = nextUp(base, std::uniform_int_distribution<int>(1, 2)(rng)); break;
      }
    }
    const float before = coin(rng) == 0 ? 3.0e38f : distanceOfKey(base, r) + (unit(rng) - 0.3f) * 1.0e-3f;
    const SceneHit h = makeHit(before, MAT_WALL, 0u);
    const SceneHit expected = foldInOrder(h, keys, r, MAT_BRICK, 16u);
    const SceneHit got = groupNearest(h, keys[0], keys[1], keys[2], keys[3], keys[4], keys[5], keys[6], keys[7], r,
                                      MAT_BRICK, 16u);
    ASSERT_EQ(std::bit_cast<std::uint32_t>(got.d), std::bit_cast<std::uint32_t>(expected.d)) << "case " << i;
    ASSERT_EQ(got.material, expected.material) << "case " << i;
    ASSERT_EQ(got.index, expected.index) << "case " << i;
    if (expected.material != MAT_BRICK) continue;
    ++replaced;
    // Did an earlier, larger key win because its root rounded to the same distance? That is the tie path.
    uint firstMin = 0;
    for (uint j = 1; j < 8; ++j) firstMin = keys[j] < keys[firstMin] ? j : firstMin;
    if (expected.index != 16u + firstMin) ++tiesResolved;
  }
  EXPECT_GT(replaced, 100000u);
  EXPECT_GT(tiesResolved, 1000u) << "the inputs never exercised a tie between different keys";
}

TEST(SceneExact, ShadowDivisionIsSkippedOnlyWhenItCannotLowerTheTerm) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uint64_t skipped = 0;
  for (int i = 0; i < 1000000; ++i) {
    const float res = 0.001f + unit(rng) * 0.999f;
    const float t = 0.05f + unit(rng) * 30.0f;
    const float exact = res * t;
    const float a = unit(rng) < 0.5f ? nextUp(exact, std::uniform_int_distribution<int>(-8, 64)(rng))
                                     : (unit(rng) * 2.0f - 0.5f) * exact * 2.0f;
    if (a < quotientBound(t, res)) continue;  // quotientMayLower in strict kernels
    ++skipped;
    ASSERT_GE(a / t, res) << "a " << a << " t " << t << " res " << res;
  }
  EXPECT_GT(skipped, 100000u);
}

}  // namespace
}  // namespace rad::shade
