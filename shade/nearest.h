// shade/nearest.h — the fold of distances into the nearest object, and the exact shortcuts that keep its bits while
// taking fewer correctly rounded roots and divisions (strict mode's costliest operations). Common C++/GLSL subset
// (see prelude.h). Needs no accessor: tests/scene_exact_test.cpp checks every shortcut against the plain evaluation.
//
//   The fold ......... SceneHit, makeHit: the nearest so far; ties keep the earlier object
//   Box parts ........ boxParts, roundBoxParts, boxDistance: a box's distance with its root kept apart
//   Exact roots ...... rootBound, rootMayMatter: when a root cannot bring a distance below the nearest
//   Groups ........... boxKey, distanceOfKey, groupNearest: one root for eight objects
//   Divisions ........ quotientMayLower: when the soft-shadow division cannot lower the shadow term
#ifndef RADIANCE_SHADE_NEAREST_H
#define RADIANCE_SHADE_NEAREST_H
#include "math.h"

SHADE_BEGIN

struct SceneHit {
  float d;
  uint material;
  uint index;  // brick slot, debris entry or ball entry; 0 otherwise
};

SHADE_FN SceneHit makeHit(float d, uint material, uint index) {
  SceneHit h;
  h.d = d;
  h.material = material;
  h.index = index;
  return h;
}

// ---- Box parts ---------------------------------------------------------------------------------------------------

// The exact distance to an axis-aligned box of half extents b centred at the origin, in two parts: the squared length
// of the part of p outside the box (zero inside) and the distance inside (zero outside; at most one of the two is
// non-zero). The distance is boxDistance(parts) = ssqrt(outside2) + inside; keeping the parts apart lets a caller
// decide from outside2 alone whether the root can matter (rootMayMatter). A rounded box of radius r is the box of
// half extents b - r, less r.
struct BoxParts {
  float outside2;
  float inside;
};

SHADE_FN BoxParts boxParts(vec3 p, vec3 b) {
  PRECISE vec3 q = abs(p) - b;
  vec3 outside = ftz3(max(q, vec3(0.0f)));
  BoxParts parts;
  parts.outside2 = dot3(outside, outside);
  parts.inside = min(max(q.x, max(q.y, q.z)), 0.0f);
  return parts;
}

// A box of half extents b rounded by r: the box of half extents b - r, less r (see boxDistance). The shrink happens
// here, on parameters, on purpose: glslang folds constant expressions in double precision, so `1.7f - 0.12f` written
// at the call site would become round(1.7 - 0.12) instead of the float subtraction that C++ (and this function, folded
// later by the driver in float32) computes, one ulp apart.
SHADE_FN BoxParts roundBoxParts(vec3 p, vec3 b, float r) {
  return boxParts(p, b - vec3(r));
}

SHADE_FN float boxDistance(BoxParts parts) {
  PRECISE float d = ssqrt(parts.outside2) + parts.inside;
  return d;
}

// ---- Exact roots ----------------------------------------------------------------------------------------------------
//
// In strict mode every square root is an integer emulation, the costliest operation of a step, and most of them are
// wasted: an object farther than the nearest one so far changes nothing. Every distance here has the form
// fl(fl(sqrt(k)) + inside) - r with r >= 0, and inside == 0 whenever k > 0. rootBound(best, r) returns K with
//
//     k > 0 and k >= K   implies   fl(fl(sqrt(k)) - r) >= best, and > best when r == 0,
//
// so the caller may skip the root (and the object) without changing the fold "replace when nearer", nor the debris
// grid's "or equal with a lower index" (r == 0 there). Proof, with u = 2^-24 (every operation rounds to nearest):
//   * k > 0 means some outside component is at least 2^-60 (ftz3), so k >= 2^-120 and fl(sqrt(k)) >= 2^-60.
//   * If fl(best + r) <= 2^-61, then best + r <= 2^-61 (1 + u) < 2^-60 <= fl(sqrt(k)): the claim holds for every k > 0
//     (K = 0). Otherwise A = fl(fl(best + r) (1 + 2^-20)) >= (best + r)(1 - u)^2 (1 + 2^-20) > (best + r)(1 + 2^-21),
//     and K = fl(fl(A A)(1 + 2^-20)) >= A^2 (1 - u)^2 (1 + 2^-20) > A^2 (A > 2^-61, so A A stays normal; an overflow
//     to infinity just skips nothing). Then k >= K > A^2 gives sqrt(k) > A, so fl(sqrt(k)) >= A (A is a float and
//     rounding is monotone), and fl(sqrt(k)) - r > (best + r)(1 + 2^-21) - r > best when best + r > 0: the rounded
//     difference is at least best, and with r == 0 it is fl(sqrt(k)) itself, strictly above best.
// Only where sparingExactOps() (strict GPU kernels): fast kernels keep the plain evaluation (their native square root
// promises no monotonicity), so their images do not change, and the CPU reference evaluates object by object (its
// roots are single instructions), so the GPU's shortcuts are checked against the plain fold bit for bit. The skipped objects are still evaluated up to their squared distance:
// the full workload tests every object, it only declines to round roots nobody needs.
SHADE_CONST float ROOT_BOUND_MARGIN = 1.00000095367431640625f;  // 1 + 2^-20
SHADE_CONST float ROOT_BOUND_FLOOR = 4.336808689942018e-19f;     // 2^-61

SHADE_FN float rootBound(float best, float r) {
  PRECISE float reach = best + r;
  if (reach <= ROOT_BOUND_FLOOR) {
    return 0.0f;
  }
  PRECISE float a = reach * ROOT_BOUND_MARGIN;
  PRECISE float k = (a * a) * ROOT_BOUND_MARGIN;
  return k;
}

// Whether the root of k (a squared outside length, or a non-positive key that needs no root) can bring a distance
// below best; see rootBound. rootMayMatter is the same test where the kernel takes the shortcut at all.
SHADE_FN bool rootCanMatter(float k, float best, float r) {
  return k <= 0.0f || k < rootBound(best, r);
}

SHADE_FN bool rootMayMatter(float k, float best, float r) {
  return !sparingExactOps() || rootCanMatter(k, best, r);
}

// ---- Groups ---------------------------------------------------------------------------------------------------------
//
// A group of objects that share r (eight bricks, eight debris cubes, the four walls) needs one root, not one each.
// Give each object the sort key k = outside2 when outside, else its (non-positive) inside distance: its distance is
// distanceOfKey(k, r) = fl(fl(ssqrt(max(k, 0)) + min(k, 0)) - r), the boxDistance-less-r of its parts bit for bit,
// and that rises with k because a correctly rounded root and a rounded subtraction are monotone. So the smallest
// distance is the distance of the smallest key. The fold "replace when nearer" keeps the *first* object at that
// distance, and a root may round two different keys to one distance: the earlier objects whose keys could tie
// (below a rootBound just above the minimum) are re-checked exactly, one root each, and that is almost never any.
// Strict GPU kernels only (sparingExactOps); the CPU and fast kernels fold object by object.
SHADE_CONST float NO_KEY = 3.0e38f;                 // an object that cannot be the nearest: gone, or culled
SHADE_CONST float TIE_STEP = 2.384185791015625e-7f;  // 2^-22: at least two ulps of any distance (see groupNearest)
SHADE_CONST float TIE_FLOOR = 8.673617379884035e-19f;  // 2^-60: keeps TIE_STEP's product normal

SHADE_FN float boxKey(BoxParts parts) {
  return parts.outside2 > 0.0f ? parts.outside2 : parts.inside;
}

SHADE_FN float distanceOfKey(float key, float r) {
  PRECISE float d = (ssqrt(max(key, 0.0f)) + min(key, 0.0f)) - r;
  return d;
}

SHADE_FN bool mayTie(float key, float tieBound) {
  return key <= 0.0f || key < tieBound;
}

// The nearest of up to eight objects (keys k0..k7, NO_KEY for none) folded into h: the winner j has index first + j.
// Ties: `above` exceeds d (by at least an ulp: |d| 2^-22 is two ulps or more, and 2^-82 when d is near zero), so a
// positive key at or over rootBound(above, r) has a distance of at least above, never d; non-positive keys cost no
// root and are always re-checked.
// Key j of eight: the tie loop below indexes them at run time, and local arrays indexed so cost lavapipe a trip to
// memory per lane, so the keys travel as eight values.
SHADE_FN float keyOf(uint j, float k0, float k1, float k2, float k3, float k4, float k5, float k6, float k7) {
  float low = j < 2u ? (j == 0u ? k0 : k1) : (j == 2u ? k2 : k3);
  float high = j < 6u ? (j == 4u ? k4 : k5) : (j == 6u ? k6 : k7);
  return j < 4u ? low : high;
}

SHADE_FN SceneHit groupNearest(SceneHit h, float k0, float k1, float k2, float k3, float k4, float k5, float k6,
                               float k7, float r, uint material, uint first) {
  // The first minimum, written out rather than looped: lavapipe counts every loop iteration of an invocation
  // against one budget.
  float key = k0;
  uint m = 0u;
  if (k1 < key) { key = k1; m = 1u; }
  if (k2 < key) { key = k2; m = 2u; }
  if (k3 < key) { key = k3; m = 3u; }
  if (k4 < key) { key = k4; m = 4u; }
  if (k5 < key) { key = k5; m = 5u; }
  if (k6 < key) { key = k6; m = 6u; }
  if (k7 < key) { key = k7; m = 7u; }
  if (key >= NO_KEY || !rootCanMatter(key, h.d, r)) {
    return h;  // nothing left, or even the nearest cannot come below h (rootBound): no root taken
  }
  float d = distanceOfKey(key, r);
  if (!(d < h.d)) {
    return h;
  }
  PRECISE float above = d + max(abs(d), TIE_FLOOR) * TIE_STEP;
  float tieBound = rootBound(above, r);
  uint candidates = 0u;
  candidates = candidates | (mayTie(k0, tieBound) ? 1u : 0u);
  candidates = candidates | (mayTie(k1, tieBound) ? 2u : 0u);
  candidates = candidates | (mayTie(k2, tieBound) ? 4u : 0u);
  candidates = candidates | (mayTie(k3, tieBound) ? 8u : 0u);
  candidates = candidates | (mayTie(k4, tieBound) ? 16u : 0u);
  candidates = candidates | (mayTie(k5, tieBound) ? 32u : 0u);
  candidates = candidates | (mayTie(k6, tieBound) ? 64u : 0u);
  candidates = candidates & ((1u << m) - 1u);  // only objects before the first minimum can take its place
  uint winner = m;
  while (candidates != 0u) {  // lowest index first: the first object at distance d is the fold's winner
    uint j = uint(findLSB(candidates));
    if (distanceOfKey(keyOf(j, k0, k1, k2, k3, k4, k5, k6, k7), r) == d) {
      winner = j;
      break;
    }
    candidates = candidates & (candidates - 1u);
  }
  return makeHit(d, material, first + winner);
}

// ---- Divisions ------------------------------------------------------------------------------------------------------

// Whether fl(a / t) can be below res (t > 0, res >= 0.001 and t >= 0.05 in the shadow loop, so nothing underflows).
// When it cannot, min(res, a / t) is res and strict mode skips the division, its costliest operation. Proof, with
// u = 2^-24: fl(fl(res t)(1 + 2^-20)) >= res t (1 - u)^2 (1 + 2^-20) > res t, so a at least that gives a / t >= res
// exactly, and then fl(a / t) >= res because res is a float and rounding is monotone. Fast mode always divides.
SHADE_FN float quotientBound(float t, float res) {
  PRECISE float bound = (res * t) * ROOT_BOUND_MARGIN;
  return bound;
}

SHADE_FN bool quotientMayLower(float a, float t, float res) {
  return !sparingExactOps() || a < quotientBound(t, res);
}

SHADE_END

#endif
