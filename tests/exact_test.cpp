// tests/exact_test.cpp — the integer-residual division and square root of shade/exact.h against the CPU's IEEE-754
// instructions: the GPU's strict mode is only as exact as these. About 3.4 * 10^8 inputs in the Release build (over
// 10^8 under the sanitizers, where the random counts are a tenth): random operands over the whole range and over
// [2^-60, 2^60], exact quotients, quotients next to a rounding midpoint, all-ones mantissas, every denominator mantissa
// against special numerators, every square-root mantissa for both exponent parities (exhaustive), perfect squares and
// their neighbours. The same runs again with the estimates skewed by tens of ulp (exactEstimateSkew), the tolerance
// the proof in exact.h claims.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "shade/exact.h"

#ifndef RADIANCE_SANITIZED
#define RADIANCE_SANITIZED 0
#endif

namespace rad::shade {
namespace {

// Random-input counts scale down under ASan/UBSan (clang -O1) to keep that job short; the exhaustive parts stay.
constexpr std::uint64_t kScale = RADIANCE_SANITIZED ? 1 : 10;

std::uint32_t bitsOf(float x) { return std::bit_cast<std::uint32_t>(x); }
float fromBits(std::uint32_t b) { return std::bit_cast<float>(b); }
float make(std::uint32_t sign, std::uint32_t biasedExp, std::uint32_t mantissa23) {
  return fromBits((sign << 31) | (biasedExp << 23) | (mantissa23 & 0x007FFFFFu));
}

struct Rng {  // splitmix64: fast enough that the routines, not the generator, dominate
  std::uint64_t s;
  std::uint32_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<std::uint32_t>((z ^ (z >> 31)) >> 32);
  }
  float normal(std::uint32_t minExp, std::uint32_t maxExp) {
    const std::uint32_t bits = next();
    return make(bits >> 31, minExp + next() % (maxExp - minExp + 1), bits);
  }
};

// Skews the C++ estimates for one scope.
struct Skew {
  Skew(int fixed, int spread) { exactEstimateSkew = {fixed, spread}; }
  ~Skew() { exactEstimateSkew = {0, 0}; }
  Skew(const Skew&) = delete;
  Skew& operator=(const Skew&) = delete;
};

// Counts checks and reports the first few mismatches (one ASSERT per input would dominate the run time).
struct Checker {
  std::uint64_t checked = 0, failed = 0;
  void div(float a, float b) {
    const float q = a / b;
    if (std::fpclassify(q) != FP_NORMAL) return;  // outside strict mode's domain (tested against the loop below)
    ++checked;
    const float e = exactDiv(a, b);
    if (bitsOf(e) != bitsOf(q) && ++failed <= 5) {
      ADD_FAILURE() << std::hexfloat << a << " / " << b << ": " << e << " != IEEE " << q;
    }
  }
  void sqrt(float x) {
    ++checked;
    const float r = std::sqrt(x), e = exactSqrt(x);
    if (bitsOf(e) != bitsOf(r) && ++failed <= 5) {
      ADD_FAILURE() << std::hexfloat << "sqrt(" << x << "): " << e << " != IEEE " << r;
    }
  }
};

// The hard division cases, shared by the plain and the skewed runs. Returns the number of inputs checked.
std::uint64_t midpoints = 0;

std::uint64_t divisionHardCases(Checker& c, Rng& rng, std::uint64_t randomCount) {
  const std::uint64_t before = c.checked;
  // Exponents over [2^-60, 2^60].
  for (std::uint64_t i = 0; i < randomCount; ++i) c.div(rng.normal(127 - 60, 127 + 60), rng.normal(127 - 60, 127 + 60));
  for (std::uint64_t i = 0; i < randomCount / 4; ++i) {
    // Exact quotients: 12-bit times 12-bit mantissas multiply exactly, so (q * b) / b == q.
    const float b = make(0, 100 + rng.next() % 56, rng.next() & 0x007FF000u);
    const float q = make(rng.next() >> 31, 100 + rng.next() % 56, rng.next() & 0x007FF000u);
    c.div(q * b, b);
    // Next to a rounding midpoint: N / D = Q + 1/2 + delta / (2 D) for small odd delta (the hardest inputs: a tie
    // missed by 1/(2D) of a unit), i.e. ma 2^24 = delta (mod D) with D = mb odd, so ma = delta / 2^24 (mod mb).
    const std::uint64_t mb = 0x00800001u | (rng.next() & 0x007FFFFEu);
    std::uint64_t inv = 1;  // 2^-24 mod mb
    for (int k = 0; k < 24; ++k) inv = inv * ((mb + 1) / 2) % mb;
    const std::uint32_t eb = 64 + rng.next() % 128;
    for (std::int64_t delta : {-5, -3, -1, 1, 3, 5}) {
      const std::uint64_t residue =
          static_cast<std::uint64_t>(delta < 0 ? static_cast<std::int64_t>(mb) + delta : delta);
      const std::uint64_t ma = residue * inv % mb + mb;  // the one solution in [mb, 2 mb)
      if (ma >= (1u << 24) && (ma & 1u) != 0) continue;  // a doubled mantissa must be even
      const auto want = static_cast<std::uint64_t>(static_cast<std::int64_t>(mb) + delta);  // in (0, 2 mb)
      if ((ma << 24) % (2 * mb) != want && ++c.failed <= 5) ADD_FAILURE() << "midpoint construction " << mb;
      const std::uint32_t stored = static_cast<std::uint32_t>(ma >= (1u << 24) ? ma / 2 : ma);
      const float num = make(rng.next() >> 31, eb, stored), den = make(0, eb, static_cast<std::uint32_t>(mb));
      c.div(num, den);
      ++midpoints;
    }
    // All-ones mantissas against random operands, both ways round.
    const float ones = make(rng.next() >> 31, 64 + rng.next() % 128, 0x007FFFFFu);
    const float x = rng.normal(64, 191);
    c.div(ones, x);
    c.div(x, ones);
    c.div(ones, make(0, 64 + rng.next() % 128, 0x007FFFFFu));
  }
  return c.checked - before;
}

// Every denominator mantissa (2^23 of them) against numerators with special mantissas: 1, 1 + ulp, 1.5, all ones.
std::uint64_t everyDenominator(Checker& c, std::uint32_t numeratorStride) {
  const std::uint64_t before = c.checked;
  const float numerators[] = {1.0f, 0x1.000002p0f, 1.5f, 0x1.fffffep0f, 0x1.555556p0f};
  for (std::uint32_t mb = 0; mb < (1u << 23); ++mb) {
    const float b = make(mb & 1u, 127 + (mb % 7), mb);
    for (std::uint32_t k = 0; k < 5; k += numeratorStride) c.div(numerators[k], b);
  }
  return c.checked - before;
}

// Every square-root mantissa for both exponent parities: all floats in [1, 4) (then shifted to other exponents).
std::uint64_t everySquareRoot(Checker& c) {
  const std::uint64_t before = c.checked;
  for (std::uint32_t b = bitsOf(1.0f); b < bitsOf(4.0f); ++b) {
    const int j = static_cast<int>((b * 2654435761u >> 8) % 127) - 63;  // an even shift keeps the exponent's parity
    c.sqrt(fromBits(b + (static_cast<std::uint32_t>(2 * j) << 23)));     // biased exponent 127/128 -> [1, 254]
  }
  return c.checked - before;
}

std::uint64_t squareRootHardCases(Checker& c, Rng& rng, std::uint64_t randomCount) {
  const std::uint64_t before = c.checked;
  for (std::uint64_t i = 0; i < randomCount; ++i) c.sqrt(std::fabs(rng.normal(1, 254)));
  // Perfect squares (k^2 < 2^24 is exact) and their neighbours, at every exponent parity.
  for (std::uint32_t k = 1; k < 4096; ++k) {
    const float sq = static_cast<float>(k * k);
    for (float x : {sq, std::nextafter(sq, 0.0f), std::nextafter(sq, 1e30f)}) {
      for (float scale : {1.0f, 2.0f, 0x1p-60f, 0x1p-61f, 0x1p60f, 0x1p61f}) c.sqrt(x * scale);
    }
  }
  // Squares of 24-bit mantissas, rounded to float: near-squares, whose roots sit next to a representable value.
  for (std::uint64_t i = 0; i < randomCount / 8; ++i) {
    const double s = static_cast<double>(0x00800000u | (rng.next() & 0x007FFFFFu));
    const float x = static_cast<float>(s * s);  // rounding leaves it within half an ulp of s^2
    c.sqrt(x);
    c.sqrt(std::nextafter(x, 0.0f));
    c.sqrt(std::nextafter(x, 1e30f));
    c.sqrt(static_cast<float>((s + 0.5) * (s + 0.5)));  // next to a rounding midpoint
  }
  return c.checked - before;
}

TEST(ExactMath, DivisionMatchesIeeeBitForBit) {
  Checker c;
  Rng rng{7};
  for (std::uint64_t i = 0; i < 2000000 * kScale; ++i) c.div(rng.normal(1, 254), rng.normal(1, 254));
  EXPECT_GT(c.checked, 1000000 * kScale);
  const std::uint64_t midpointsBefore = midpoints;
  divisionHardCases(c, rng, 2000000 * kScale);
  EXPECT_GT(midpoints - midpointsBefore, 1000000 * kScale);
  everyDenominator(c, RADIANCE_SANITIZED ? 4 : 1);
  // Ties, exact quotients, equal mantissas, signs and zero numerators.
  for (auto [a, b] : {std::pair{1.0f, 3.0f}, {6.0f, 3.0f}, {1.0f, 1.0f}, {-7.5f, 2.5f}, {0.0f, 5.0f}, {-0.0f, 5.0f},
                      {16777215.0f, 16777216.0f}, {1.0f, 0x1.fffffep0f}, {0x1.fffffep0f, 1.0f},
                      {0x1.fffffep0f, 0x1.000002p0f}, {0x1.fffffep127f, 0x1.fffffep0f}, {0x1p-126f, 0x1p-1f}}) {
    EXPECT_EQ(bitsOf(exactDiv(a, b)), bitsOf(a / b)) << a << " / " << b;
  }
  EXPECT_EQ(c.failed, 0u);
  std::printf("[ exact    ] division: %llu inputs bit-identical to IEEE\n", static_cast<unsigned long long>(c.checked));
}

TEST(ExactMath, SquareRootMatchesIeeeBitForBit) {
  Checker c;
  Rng rng{8};
  everySquareRoot(c);
  squareRootHardCases(c, rng, 2000000 * kScale);
  for (float x : {0.0f, -0.0f, 1.0f, 2.0f, 4.0f, 0x1.fffffep127f, 0x1p-126f, 0x1.000002p0f, 144.0f, 1.44f,
                  0x1.fffffep0f, 0x1.fffffep1f, 0x1.fffffcp1f}) {
    EXPECT_EQ(bitsOf(exactSqrt(x)), bitsOf(std::sqrt(x))) << x;
  }
  EXPECT_EQ(c.failed, 0u);
  std::printf("[ exact    ] square root: %llu inputs bit-identical to IEEE\n",
              static_cast<unsigned long long>(c.checked));
}

// The estimates skewed by up to 60 ulp (division; the proof allows 62) and 28 ulp (square root; 30 allowed, and the
// C++ 1/sqrt adds up to 1.5): the result must not change.
TEST(ExactMath, DivisionToleratesEstimatesSixtyUlpOff) {
  Checker c;
  Rng rng{9};
  for (auto [fixed, spread] : {std::pair{60, 0}, {-60, 0}, {0, 60}}) {
    Skew skew(fixed, spread);
    for (std::uint64_t i = 0; i < 500000 * kScale; ++i) c.div(rng.normal(1, 254), rng.normal(1, 254));
    divisionHardCases(c, rng, 300000 * kScale);
    everyDenominator(c, RADIANCE_SANITIZED ? 5 : 2);
  }
  EXPECT_EQ(c.failed, 0u);
  std::printf("[ exact    ] division, estimates skewed: %llu inputs bit-identical to IEEE\n",
              static_cast<unsigned long long>(c.checked));
}

TEST(ExactMath, SquareRootToleratesEstimatesTwentyEightUlpOff) {
  Checker c;
  Rng rng{10};
  for (auto [fixed, spread] : {std::pair{28, 0}, {-28, 0}, {0, 28}}) {
    Skew skew(fixed, spread);
    everySquareRoot(c);
    squareRootHardCases(c, rng, 300000 * kScale);
  }
  EXPECT_EQ(c.failed, 0u);
  std::printf("[ exact    ] square root, estimates skewed: %llu inputs bit-identical to IEEE\n",
              static_cast<unsigned long long>(c.checked));
}

// A skew past the tolerance must break the results, or the skewed tests above would prove nothing.
TEST(ExactMath, SkewPastTheToleranceIsDetected) {
  Rng rng{11};
  int divWrong = 0, sqrtWrong = 0;
  {
    Skew skew(4000, 0);
    for (int i = 0; i < 100000; ++i) {
      const float a = rng.normal(64, 191), b = rng.normal(64, 191), x = std::fabs(rng.normal(1, 254));
      divWrong += bitsOf(exactDiv(a, b)) != bitsOf(a / b) ? 1 : 0;
      sqrtWrong += bitsOf(exactSqrt(x)) != bitsOf(std::sqrt(x)) ? 1 : 0;
    }
  }
  EXPECT_GT(divWrong, 1000);
  EXPECT_GT(sqrtWrong, 1000);
  int right = 0;
  for (int i = 0; i < 1000; ++i) {  // and the hook resets
    const float a = rng.normal(64, 191), b = rng.normal(64, 191);
    right += bitsOf(exactDiv(a, b)) == bitsOf(a / b) ? 1 : 0;
  }
  EXPECT_EQ(right, 1000);
}

// The previous bit-by-bit implementation: the reference for what strict mode does outside IEEE's normal range (results
// below it flush to a signed zero, above it saturate to a signed infinity), which the rewrite keeps.
float loopDiv(float a, float b) {
  const std::uint32_t ua = bitsOf(a), ub = bitsOf(b), sign = (ua ^ ub) & 0x80000000u;
  const std::uint32_t ea = (ua >> 23) & 255u, eb = (ub >> 23) & 255u;
  if (ea == 0) return fromBits(sign);
  if (eb == 0 || ea == 255 || eb == 255) return a / b;
  std::uint32_t ma = (ua & 0x007FFFFFu) | 0x00800000u, mb = (ub & 0x007FFFFFu) | 0x00800000u;
  int exponent = static_cast<int>(ea) - static_cast<int>(eb);
  if (ma < mb) {
    ma <<= 1;
    --exponent;
  }
  std::uint32_t q = 0, r = ma;
  for (int i = 0; i < 25; ++i) {
    q <<= 1;
    if (r >= mb) {
      r -= mb;
      q |= 1;
    }
    r <<= 1;
  }
  std::uint32_t m = q >> 1;
  if ((q & 1) != 0 && (r != 0 || (m & 1) != 0)) ++m;
  if (m == 0x01000000u) {
    m = 0x00800000u;
    ++exponent;
  }
  if (exponent < -126) return fromBits(sign);
  if (exponent > 127) return fromBits(sign | 0x7F800000u);
  return fromBits(sign | (static_cast<std::uint32_t>(exponent + 127) << 23) | (m & 0x007FFFFFu));
}

TEST(ExactMath, OutsideTheNormalRangeBehavesLikeTheLoop) {
  Rng rng{12};
  int underflow = 0, overflow = 0;
  for (int i = 0; i < 2000000; ++i) {
    const float a = rng.normal(1, 254), b = rng.normal(1, 254);
    const float q = a / b;
    if (std::fpclassify(q) == FP_NORMAL) continue;
    (std::isinf(q) ? overflow : underflow)++;
    ASSERT_EQ(bitsOf(exactDiv(a, b)), bitsOf(loopDiv(a, b))) << std::hexfloat << a << " / " << b;
  }
  EXPECT_GT(underflow, 10000);
  EXPECT_GT(overflow, 10000);
  // The binade edges: quotients that round up into the normal range or up to infinity.
  for (auto [a, b] : {std::pair{0x1.fffffep-126f, 0x1.000002p1f}, {0x1.fffffep-127f, 0x1p0f},
                      {0x1p-126f, 0x1.fffffep0f},
                      {0x1.fffffep127f, 0x1p-1f}, {0x1.fffffep127f, 0x1.fffffcp-1f}, {0x1p127f, 0x1.000002p-1f},
                      {0x1.fffffep-100f, 0x1.fffffep26f}, {-0x1p-126f, 0x1.000002p0f}}) {
    EXPECT_EQ(bitsOf(exactDiv(a, b)), bitsOf(loopDiv(a, b))) << std::hexfloat << a << " / " << b;
  }
  // Zero numerators give signed zeros; zero denominators, infinities and NaN are left to the device's division.
  EXPECT_EQ(bitsOf(exactDiv(-0.0f, 3.0f)), bitsOf(-0.0f));
  EXPECT_EQ(bitsOf(exactDiv(0.0f, -3.0f)), bitsOf(-0.0f));
  EXPECT_EQ(bitsOf(exactDiv(0.0f, 0.0f)), bitsOf(0.0f));  // 0/0: the numerator's rule comes first, as before
  EXPECT_TRUE(std::isinf(exactDiv(1.0f, 0.0f)));
  EXPECT_TRUE(std::isinf(exactDiv(-INFINITY, 2.0f)));
  EXPECT_TRUE(std::isnan(exactDiv(NAN, 2.0f)));
  EXPECT_TRUE(std::isnan(exactSqrt(-1.0f)));
  EXPECT_TRUE(std::isinf(exactSqrt(INFINITY)));
  EXPECT_EQ(bitsOf(exactSqrt(-0.0f)), bitsOf(-0.0f));
}

}  // namespace
}  // namespace rad::shade
