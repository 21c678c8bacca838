// shade/exact.h — correctly rounded float32 division and square root from integer arithmetic alone. Common C++/GLSL
// subset (see prelude.h).
//
// GPUs are allowed a few ulp of error in division and square root; strict mode needs the IEEE-754 result. These
// routines take the device's own (inexact) reciprocal or inverse square root as an estimate, then make it exact with
// integer residuals: no loop, and no branch beyond the special-case tests on the inputs' class. Inputs and results are
// normal numbers or zero (the strict-mode policy: no subnormal ever arises); a result below the normal range flushes to
// zero, one above it saturates to infinity (as the bit-by-bit loops this replaces did). Tests compare them with the
// CPU's instructions over 10^8 inputs, also with the estimates deliberately skewed by tens of ulp, and run them in a
// GPU kernel.
//
// Proof sketch (the bounds the tests also exercise). Every float operation below may be off by one ulp (any rounding
// direction: the proof does not need round-to-nearest), the estimates by K ulp. Measured with the C++ skew hook, the
// division first fails between 80 and 100 ulp of skew and the square root at 32: the bounds below are not loose.
//
// Division a/b. ma, mb are the 24-bit mantissas (hidden bit set); when ma < mb, ma is doubled (and the exponent
// lowered), so mb <= ma < 2 mb. With N = ma * 2^23 and D = mb the wanted mantissa is round(N / D), and
// 2^23 <= N / D < 2^24.
//   1. Estimate: Q0 = uint((float(ma) * rcp(float(mb))) * 2^23). float(ma) and float(mb) are exact (ma < 2^25 is even
//      when it exceeds 2^24); rcp is off by a relative 2^-23 K at most, the product by a further 2^-23; the scaling
//      by 2^23 is exact, and the float lies in [2^23, 2^24 + ...) where its ulp is 1 or 2, so the conversion loses
//      less than 1 (only when below 2^23). Hence |Q0 - N/D| < 2^24 (K + 1.01) 2^-23 + 1 < 2K + 3.1 =: E.
//   2. Residual: R0 = N - Q0 D exactly, |R0| <= E D < E 2^24. For K <= 62, E < 128 and |R0| < 2^31, so R0 is
//      the low 32-bit word of N - Q0 D read as a signed int: the high words never matter (arithmetic mod 2^32).
//   3. Correction: c = int(float(R0) * rcp(D)) (truncation). float(R0) * rcp(D) is R0/D to a relative
//      (K + 2.01) 2^-23, i.e. within 128 * 65 * 2^-23 < 0.001 of R0/D since |R0/D| <= E < 128; truncating loses
//      less than 1. So Q1 = Q0 + c satisfies |Q1 - N/D| < 1.001, and R1 = N - Q1 D (again the low word) has
//      |R1| < 1.001 D < 2^25.
//   4. Final +-1: round(N/D) lies in {Q1 - 1, Q1, Q1 + 1} because |N/D - Q1| < 1.5. N/D - Q1 = R1/D, so the result is
//      Q1 + 1 when 2 R1 > D, Q1 - 1 when 2 R1 < -D, else Q1. Ties (2 R1 = +-D, i.e. N/D = Q1 +- 1/2) cannot occur:
//      2N = ma 2^24 = (2 Q1 +- 1) D with an odd factor would need 2^24 to divide D < 2^24.
//   The result Q lies in [2^23, 2^24]; Q = 2^24 (N/D rounding up to the next binade) carries into the exponent, which
//   the assembly does by adding Q onto the exponent field (see packRounded).
//
// Square root x. m is the 24-bit mantissa, doubled when the unbiased exponent e is odd (so e is even and
// 2^23 <= m < 2^25); with N = m * 2^23 (in [2^46, 2^48)) the wanted mantissa is round(sqrt(N)) in [2^23, 2^24), and
// sqrt(x) = sqrt(N) * 2^(e/2 - 23).
//   1. Estimate: y = float(m) * 2^23 is exact; S0 = uint(y * rsqrt(y)): |S0 - sqrt(N)| < 2K + 3.1 =: E as above.
//   2. Residual: R0 = N - S0^2 = (sqrt(N) - S0)(sqrt(N) + S0), |R0| <= E (2^25 + E). For K <= 30, E < 63.1 and
//      |R0| < 63.1 * 2^25 + 2^12 < 2^31: the low word read as a signed int is exact.
//   3. Correction: with d = sqrt(N) - S0, R0 / (2 sqrt(N)) = d - d^2 / (2 sqrt(N)), within 64^2 / 2^24 < 0.0003 of d.
//      c = int(float(R0) * (rsqrt(y) * 0.5)) computes R0 / (2 sqrt(N)) to a relative (K + 3.01) 2^-23 (rsqrt(y) is
//      1/sqrt(N) itself, y = N exactly), within 64 * 34 * 2^-23 < 0.0003 of it, and truncation loses less than 1. So
//      S1 = S0 + c has |S1 - sqrt(N)| < 1.001 and R1 = N - S1^2 has |R1| < 1.001 * (2^25 + 1.001) < 2^26.
//   4. Final +-1: round(sqrt(N)) is in {S1 - 1, S1, S1 + 1}. sqrt(N) > S1 + 1/2 iff N > S1^2 + S1 + 1/4 iff (integers)
//      R1 > S1; sqrt(N) < S1 - 1/2 iff N < S1^2 - S1 + 1/4 iff R1 <= -S1. Ties would need N = S1^2 +- S1 + 1/4, not an
//      integer. N <= 2^48 - 2^24 so sqrt(N) < 2^24 - 1/2: no carry, but the shared assembly would handle one.
#ifndef RADIANCE_SHADE_EXACT_H
#define RADIANCE_SHADE_EXACT_H
#include "prelude.h"

SHADE_BEGIN

#ifdef __cplusplus
// Test hook (C++ only; the GPU uses its own inexact instructions): skews every estimate the routines take by
// `fixedUlps` plus a pseudo-random amount in [-spreadUlps, spreadUlps] chosen from the input's bits, so the tests prove
// the tolerance the proof above claims. Zero in the product (only tests include this header in C++).
struct ExactEstimateSkew {
  int fixedUlps;
  int spreadUlps;
};
inline ExactEstimateSkew exactEstimateSkew = {0, 0};

SHADE_FN float exactSkewed(float estimate, float input) {
  if (exactEstimateSkew.fixedUlps == 0 && exactEstimateSkew.spreadUlps == 0) {
    return estimate;
  }
  int spread = exactEstimateSkew.spreadUlps;
  uint h = floatBitsToUint(input) * 2654435761u;
  h = h ^ (h >> 15u);
  int skew = exactEstimateSkew.fixedUlps + (spread > 0 ? int(h % uint(2 * spread + 1)) - spread : 0);
  return uintBitsToFloat(uint(int(floatBitsToUint(estimate)) + skew));
}
// The C++ stand-ins for the device's estimates: within 1 ulp, like a GPU's (then skewed on request).
SHADE_FN float exactRcpEstimate(float x) { return exactSkewed(1.0f / x, x); }
SHADE_FN float exactRsqrtEstimate(float x) { return exactSkewed(1.0f / std::sqrt(x), x); }
#else
// The device's own estimates: GLSL allows 2.5 ulp for 1/x and 2 ulp for inversesqrt, far inside the tolerance.
SHADE_FN float exactRcpEstimate(float x) {
  PRECISE float r = 1.0f / x;
  return r;
}
SHADE_FN float exactRsqrtEstimate(float x) {
  PRECISE float r = inversesqrt(x);
  return r;
}
#endif

// Packs a rounded mantissa q in [2^23, 2^24] (2^24: rounding carried into the next binade) with sign and unbiased
// exponent. Adding q onto the field (exponent + 126) adds its hidden bit as one more exponent step, and q = 2^24 as
// two with a zero mantissa: the carry is ordinary integer addition. Results below the normal range flush to a signed
// zero, results above it saturate to a signed infinity (as the loop version did).
SHADE_FN float packRounded(uint sign, int exponent, uint q) {
  int e = exponent + int(q >> 24u);
  uint bits = sign | ((uint(exponent + 126) << 23u) + q);
  bits = e < -126 ? sign : bits;
  bits = e > 127 ? (sign | 0x7F800000u) : bits;
  return uintBitsToFloat(bits);
}

SHADE_FN float exactDiv(float a, float b) {
  uint ua = floatBitsToUint(a);
  uint ub = floatBitsToUint(b);
  uint sign = (ua ^ ub) & 0x80000000u;
  uint ea = (ua >> 23u) & 255u;
  uint eb = (ub >> 23u) & 255u;
  if (ea == 0u) {
    return uintBitsToFloat(sign);  // 0 / b (subnormal inputs never arise)
  }
  if (eb == 0u || ea == 255u || eb == 255u) {
    return a / b;  // division by zero, infinities, NaN: outside strict mode's domain, left to the device
  }
  uint ma = (ua & 0x007FFFFFu) | 0x00800000u;
  uint mb = (ub & 0x007FFFFFu) | 0x00800000u;
  uint low = ma < mb ? 1u : 0u;  // double ma so that mb <= ma < 2 mb: the quotient lies in [1, 2)
  ma = ma << low;
  int exponent = int(ea) - int(eb) - int(low);
  uint n = ma << 23u;  // low word of N = ma * 2^23
  PRECISE float r = exactRcpEstimate(float(mb));
  PRECISE float qf = (float(ma) * r) * 8388608.0f;
  uint q = uint(qf);                                // Q0, within E of N / D
  int rem = int(n - q * mb);                        // R0 = N - Q0 D, exact (|R0| < 2^31)
  PRECISE float cf = float(rem) * r;
  q = uint(int(q) + int(cf));                       // Q1, within 1.001 of N / D
  rem = int(n - q * mb);                            // R1 = N - Q1 D, |R1| < 2^25
  int d = int(mb);
  q = uint(int(q) + int(2 * rem > d) - int(2 * rem < -d));  // round to nearest (no ties)
  return packRounded(sign, exponent, q);
}

SHADE_FN float exactSqrt(float x) {
  uint ux = floatBitsToUint(x);
  uint ex = (ux >> 23u) & 255u;
  if (ex == 0u || ux >= 0x7F800000u) {
    return ex == 0u ? x : sqrt(x);  // +-0 (and subnormals, which never arise); negatives, infinity, NaN: the device
  }
  int e = int(ex) - 127;
  uint odd = uint(e & 1);  // make the exponent even by doubling m when it is odd: 2^23 <= m < 2^25
  uint m = ((ux & 0x007FFFFFu) | 0x00800000u) << odd;
  e = e - int(odd);
  uint n = m << 23u;  // low word of N = m * 2^23
  PRECISE float y = float(m) * 8388608.0f;
  PRECISE float rs = exactRsqrtEstimate(y);
  PRECISE float sf = y * rs;
  uint s = uint(sf);                                // S0, within E of sqrt(N)
  int rem = int(n - s * s);                         // R0 = N - S0^2, exact (|R0| < 2^31)
  PRECISE float halfRs = rs * 0.5f;
  PRECISE float cf = float(rem) * halfRs;
  s = uint(int(s) + int(cf));                       // S1, within 1.001 of sqrt(N)
  rem = int(n - s * s);                             // R1 = N - S1^2, |R1| < 2^26
  int si = int(s);
  s = uint(si + int(rem > si) - int(rem <= -si));   // round to nearest (no ties)
  return packRounded(0u, e / 2, s);
}

SHADE_END

#endif
