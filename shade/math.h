// shade/math.h — the arithmetic that strict mode is built on. Common C++/GLSL subset (see prelude.h).
//
//   Exact helpers .... dot3, length3, normalize3, fract1: explicit left-to-right sums (GLSL's dot()/length() may fuse
//                      or reorder internally, so the shared code never calls them)
//   Division, sqrt ... sdiv, ssqrt: correctly rounded. C++ uses the IEEE instructions; the GPU's strict variant
//                      swaps in emulations (render_gpu), its fast variant the native approximations;
//                      sparingExactOps() says where they are emulations worth avoiding (see nearest.h).
//   Polynomials ...... sinCos: own polynomial instead of the library's sin/cos, identical on every device
//   Hashing .......... per-pixel jitter from an integer hash of the pixel and frame (no stateful RNG)
//   Denormals ........ ftz(): values that could feed a subnormal are flushed to 0 at the few places that need it;
//                      tests check with the CPU's floating-point exception flags that no subnormal ever arises.
//                      The fast render kernel defines ftz() as the identity (render_gpu/shaders/radiance.comp).
#ifndef RADIANCE_SHADE_MATH_H
#define RADIANCE_SHADE_MATH_H
#include "prelude.h"

SHADE_BEGIN

SHADE_CONST float TINY = 8.673617379884035e-19f;  // 2^-60: squares and products of two such values stay normal

SHADE_FN float flushBelowTiny(float x) {
  return (x < TINY && x > -TINY) ? 0.0f : x;
}
#ifdef __cplusplus
SHADE_FN float ftz(float x) { return flushBelowTiny(x); }
#else
// Defined by the kernel: flushBelowTiny, except in the fast render kernels, which leave subnormals to the device.
float ftz(float x);
#endif
SHADE_FN vec3 ftz3(vec3 v) {
  return vec3(ftz(v.x), ftz(v.y), ftz(v.z));
}

#ifdef __cplusplus
SHADE_FN float sdiv(float a, float b) { return a / b; }
SHADE_FN float ssqrt(float x) { return std::sqrt(x); }
// The CPU's IEEE instructions are cheaper than the bookkeeping that avoids them: it evaluates object by object.
SHADE_FN bool sparingExactOps() { return false; }
#else
// Defined by the kernel before this header is included: strict kernels bind them to correctly rounded emulations,
// fast kernels to native division and sqrt.
float sdiv(float a, float b);
float ssqrt(float x);
// True in strict kernels, where sdiv and ssqrt are correctly rounded (hence monotone) integer emulations: worth
// the exact shortcuts of nearest.h. False in fast kernels: native approximations, whose monotonicity nothing promises.
bool sparingExactOps();
#endif

SHADE_FN float dot3(vec3 a, vec3 b) {
  PRECISE float r = a.x * b.x + a.y * b.y + a.z * b.z;
  return r;
}

// length of a vector whose components were flushed with ftz3 (the caller's responsibility where it matters).
SHADE_FN float length3(vec3 v) {
  return ssqrt(dot3(v, v));
}

// Unit vector, or `fallback` when v is too short to normalise without producing an infinity.
SHADE_FN vec3 normalize3(vec3 v, vec3 fallback) {
  vec3 w = ftz3(v);
  float len = length3(w);
  if (len < 1.0e-12f) {
    return fallback;
  }
  PRECISE float inv = sdiv(1.0f, len);
  PRECISE vec3 r = w * inv;
  return r;
}

SHADE_FN float fract1(float x) {
  PRECISE float r = x - floor(x);
  return r;
}

SHADE_FN float clamp01(float x) {
  return min(max(x, 0.0f), 1.0f);
}

struct SinCos {
  float s;
  float c;
};

// sin and cos of any finite angle: reduce to [-pi, pi] with floor(), evaluate the half angle (|h| <= pi/2) with
// Taylor polynomials of degree 9 and 10, then double it. Error below 1e-5: plenty for tumbling debris, and the same
// bits on every device because only +, -, * and floor() are involved.
SHADE_FN SinCos sinCos(float angle) {
  PRECISE float turns = angle * 0.15915494f + 0.5f;
  PRECISE float h = (turns - floor(turns) - 0.5f) * 3.1415927f;  // half of the reduced angle
  // Below 2^-30 the polynomial's high terms would underflow into subnormals; sin(h) = h to 1e-18 there anyway.
  if (h < 9.313226e-10f && h > -9.313226e-10f) {
    h = 0.0f;
  }
  PRECISE float h2 = h * h;
  PRECISE float sh = h * (1.0f + h2 * (-0.16666667f + h2 * (0.008333333f + h2 * (-0.0001984127f + h2 * 2.7557319e-6f))));
  PRECISE float ch = 1.0f + h2 * (-0.5f + h2 * (0.041666668f + h2 * (-0.0013888889f + h2 * (2.4801587e-5f + h2 * -2.7557319e-7f))));
  PRECISE float s = 2.0f * sh * ch;
  PRECISE float c = 1.0f - 2.0f * sh * sh;
  SinCos r;
  r.s = ftz(s);
  r.c = ftz(c);
  return r;
}

// A 32-bit integer hash (PCG output permutation): jitter without a stateful RNG, identical on CPU and GPU.
SHADE_FN uint hashU32(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// Uniform in [0, 1) from the pixel and frame; exact conversion (24 bits).
SHADE_FN float pixelNoise(uint x, uint y, uint frame) {
  uint h = hashU32(x + hashU32(y + hashU32(frame)));
  return float(h >> 8u) * 5.9604645e-8f;
}

SHADE_END

#endif
