// tests/exact_test.cpp — the integer-only division and square root of shade/exact.h against the CPU's IEEE-754
// instructions: the GPU's strict mode is only as exact as these.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>

#include "shade/exact.h"

namespace rad::shade {
namespace {

float randomNormal(std::mt19937& rng, unsigned minExp, unsigned maxExp) {
  const auto e = static_cast<std::uint32_t>(minExp + rng() % (maxExp - minExp + 1));
  const auto bits = static_cast<std::uint32_t>(rng()) & 0x807FFFFFu;
  return std::bit_cast<float>(bits | (e << 23));
}

TEST(ExactMath, DivisionMatchesIeeeBitForBit) {
  std::mt19937 rng(7u);
  int checked = 0;
  for (int i = 0; i < 2000000; ++i) {
    const float a = randomNormal(rng, 1, 254), b = randomNormal(rng, 1, 254);
    const float q = a / b;
    if (std::fpclassify(q) != FP_NORMAL) continue;  // outside strict mode's domain
    ASSERT_EQ(std::bit_cast<std::uint32_t>(exactDiv(a, b)), std::bit_cast<std::uint32_t>(q)) << a << " / " << b;
    ++checked;
  }
  EXPECT_GT(checked, 1000000);
  // Ties, exact quotients, equal mantissas, signs and zero numerators.
  for (auto [a, b] : {std::pair{1.0f, 3.0f}, {6.0f, 3.0f}, {1.0f, 1.0f}, {-7.5f, 2.5f}, {0.0f, 5.0f}, {-0.0f, 5.0f},
                      {16777215.0f, 16777216.0f}, {1.0f, 0x1.fffffep0f}, {0x1.fffffep0f, 1.0f}}) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(exactDiv(a, b)), std::bit_cast<std::uint32_t>(a / b)) << a << " / " << b;
  }
}

TEST(ExactMath, SquareRootMatchesIeeeBitForBit) {
  std::mt19937 rng(8u);
  for (int i = 0; i < 2000000; ++i) {
    const float x = std::fabs(randomNormal(rng, 1, 254));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(exactSqrt(x)), std::bit_cast<std::uint32_t>(std::sqrt(x))) << x;
  }
  for (float x : {0.0f, -0.0f, 1.0f, 2.0f, 4.0f, 0x1.fffffep127f, 0x1p-126f, 0x1.000002p0f, 144.0f, 1.44f}) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(exactSqrt(x)), std::bit_cast<std::uint32_t>(std::sqrt(x))) << x;
  }
}

}  // namespace
}  // namespace rad::shade
