// shade/exact.h — correctly rounded float32 division and square root from integer arithmetic alone. Common C++/GLSL
// subset (see prelude.h).
//
// GPUs are allowed a few ulp of error in division and square root; strict mode needs the IEEE-754 result. These
// routines compute it bit by bit on the mantissas (restoring long division, digit-by-digit square root) and round to
// nearest-even, so they give the same bits as an IEEE CPU instruction on every device. Inputs and results are normal
// numbers or zero (the strict-mode policy: no subnormal ever arises); a result below the normal range flushes to zero,
// one above it saturates to infinity. Tests compare them with the CPU's instructions over millions of inputs.
#ifndef RADIANCE_SHADE_EXACT_H
#define RADIANCE_SHADE_EXACT_H
#include "prelude.h"

SHADE_BEGIN

// Packs sign, unbiased exponent and a 24-bit mantissa (hidden bit set) into a float, flushing out-of-range results.
SHADE_FN float packFloat(uint sign, int exponent, uint mantissa) {
  if (exponent < -126) {
    return uintBitsToFloat(sign);
  }
  if (exponent > 127) {
    return uintBitsToFloat(sign | 0x7F800000u);
  }
  return uintBitsToFloat(sign | (uint(exponent + 127) << 23u) | (mantissa & 0x007FFFFFu));
}

// Rounds a 25-bit result (24 mantissa bits and a guard bit) with its sticky bit to nearest-even.
struct Rounded {
  uint mantissa;  // 24 bits, hidden bit set
  int carry;      // 1 when rounding overflowed into the next binade
};

SHADE_FN Rounded roundNearestEven(uint q25, bool sticky) {
  uint mantissa = q25 >> 1u;
  bool guard = (q25 & 1u) != 0u;
  if (guard && (sticky || (mantissa & 1u) != 0u)) {
    mantissa = mantissa + 1u;
  }
  Rounded r;
  r.carry = 0;
  if (mantissa == 0x01000000u) {
    mantissa = 0x00800000u;
    r.carry = 1;
  }
  r.mantissa = mantissa;
  return r;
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
  int exponent = int(ea) - int(eb);
  if (ma < mb) {
    ma = ma << 1u;  // now mb <= ma < 2 mb, so the quotient lies in [1, 2)
    exponent = exponent - 1;
  }
  uint q = 0u;
  uint r = ma;
  for (int i = 0; i < 25; i++) {
    q = q << 1u;
    if (r >= mb) {
      r = r - mb;
      q = q | 1u;
    }
    r = r << 1u;
  }
  Rounded rounded = roundNearestEven(q, r != 0u);
  return packFloat(sign, exponent + rounded.carry, rounded.mantissa);
}

SHADE_FN float exactSqrt(float x) {
  uint ux = floatBitsToUint(x);
  uint ex = (ux >> 23u) & 255u;
  if (ex == 0u || ux >= 0x7F800000u) {
    return ex == 0u ? x : sqrt(x);  // +-0 (and subnormals, which never arise); negatives, infinity, NaN: the device
  }
  // x = m * 2^(e - 23) with m the 24-bit mantissa. Make the exponent even by doubling m when it is odd; then
  // sqrt(x) = sqrt(m * 2^25) * 2^((e - 48) / 2), and sqrt(m * 2^25) has exactly 25 bits (24 + guard).
  int e = int(ex) - 127;
  uint m = (ux & 0x007FFFFFu) | 0x00800000u;
  if ((e & 1) != 0) {
    m = m << 1u;
    e = e - 1;
  }
  // Digit-by-digit square root of the 50-bit radicand m * 2^25, two bits at a time from the top: pair i holds m's bits
  // 24 - 2i and 23 - 2i (the low bit of the last pair that touches m, and all later pairs, are zeros).
  uint q = 0u;
  uint r = 0u;
  for (int i = 0; i < 25; i++) {
    int shift = 23 - 2 * i;
    uint pair = 0u;
    if (shift >= 0) {
      pair = (m >> uint(shift)) & 3u;
    } else if (shift == -1) {
      pair = (m << 1u) & 3u;
    }
    r = (r << 2u) | pair;
    uint t = (q << 2u) | 1u;
    if (r >= t) {
      r = r - t;
      q = (q << 1u) | 1u;
    } else {
      q = q << 1u;
    }
  }
  Rounded rounded = roundNearestEven(q, r != 0u);
  return packFloat(0u, e / 2 + rounded.carry, rounded.mantissa);
}

SHADE_END

#endif
