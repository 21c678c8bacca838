// shade/march.h — sphere tracing, normals and soft shadows. Common C++/GLSL subset (see prelude.h).
#ifndef RADIANCE_SHADE_MARCH_H
#define RADIANCE_SHADE_MARCH_H
#include "scene.h"

SHADE_BEGIN

SHADE_CONST float MARCH_ESCAPE = 100.0f;
SHADE_CONST float SHADOW_K = 8.0f;
SHADE_CONST float SHADOW_MIN_STEP = 0.02f;
SHADE_CONST float SHADOW_MAX_STEP = 0.5f;
SHADE_CONST float NORMAL_EPSILON = 0.0005f;

struct MarchResult {
  bool hit;
  float t;       // distance along the ray
  SceneHit nearest;
  uint steps;    // scene evaluations spent (never more than the budget)
};

// The tetrahedron of the surface normal: corner i is the hit point plus NORMAL_EPSILON times the sign pattern
// normalCorner(i) (+--, --+, -+-, +++), and the normal is the gradient of the distance field: the sum of the patterns
// times the corners' distances, added in corner order, normalized.
SHADE_CONST uint NORMAL_CORNERS = 4u;

SHADE_FN vec3 normalCorner(uint i) {
  return vec3((i == 0u || i == 3u) ? 1.0f : -1.0f, i >= 2u ? 1.0f : -1.0f, (i & 1u) != 0u ? 1.0f : -1.0f);
}

// The primary ray and, at a hit, its normal. Sphere tracing steps by the scene distance until it drops below
// hitEpsilon (hit), t passes MARCH_ESCAPE (escape) or the budget of maxSteps evaluations runs out (treated as a miss,
// as a real-time raymarcher would); a hit then evaluates the normal's four corners. Both go through one loop and one
// call of the scene evaluation, so that a kernel holds one copy of it (the evaluation with its culling is most of the
// code; docs/PERFORMANCE.md, "One copy of each scene evaluation"), and the lanes of a SIMD group that hit early can
// evaluate their corners while the others still march. The primary stage ends at the hit,
// or at the end of a march that hits nothing (profileStageEnd).
struct PrimaryResult {
  MarchResult march;
  vec3 point;    // at a hit: ro + rd * march.t
  vec3 normal;   // at a hit: the surface normal (the corners' gradient; -rd where it has no length)
  bool stopped;  // a profile's truncated kernel ended after the primary march
};

SHADE_FN PrimaryResult tracePrimary(vec3 ro, vec3 rd, uint maxSteps, float hitEpsilon) {
  PrimaryResult r;
  r.march.hit = false;
  r.march.t = 0.0f;
  r.march.steps = 0u;
  r.march.nearest = makeHit(MARCH_ESCAPE, MAT_NONE, 0u);
  r.point = ro;
  r.normal = vec3(0.0f);
  r.stopped = false;
  PRECISE vec3 p = ro;            // the hit point, once found
  PRECISE vec3 g = vec3(0.0f);    // the normal's gradient so far
  uint corner = NORMAL_CORNERS;   // the next corner to evaluate; NORMAL_CORNERS while marching
  uint evaluations = maxSteps > 0u ? maxSteps + NORMAL_CORNERS : 0u;  // no budget: no step, as the march had it
  SHADE_NO_UNROLL
  for (uint i = 0u; i < evaluations; i++) {
    bool marching = corner == NORMAL_CORNERS;
    PRECISE vec3 q = marching ? ro + rd * r.march.t : p + normalCorner(corner) * NORMAL_EPSILON;
    SceneHit h = mapScene(q);
    if (marching) {
      r.march.steps = r.march.steps + 1u;
      if (h.d < hitEpsilon) {
        r.march.hit = true;
        r.march.nearest = h;
        p = ro + rd * r.march.t;
        corner = 0u;
        if (profileStageEnd(STAGE_PRIMARY, r.march.steps)) {
          r.stopped = true;
          break;
        }
        continue;
      }
      r.march.t = r.march.t + h.d;
      if (r.march.t > MARCH_ESCAPE || r.march.steps == maxSteps) {
        break;
      }
    } else {
      PRECISE vec3 term = normalCorner(corner) * h.d;
      if (corner == 0u) {
        g = term;
      } else {
        g = g + term;
      }
      corner = corner + 1u;
      if (corner == NORMAL_CORNERS) {
        break;
      }
    }
  }
  if (!r.march.hit) {
    r.stopped = profileStageEnd(STAGE_PRIMARY, r.march.steps);
  } else if (!r.stopped) {
    r.point = p;
    r.normal = normalize3(g, vec3(-rd.x, -rd.y, -rd.z));
  }
  return r;
}

struct ShadowResult {
  float light;  // 1 = fully lit, 0 = fully shadowed
  uint evals;   // scene evaluations spent (steps proven clear take none)
};

// The distance below which a shadow step's result depends on the scene distance h: the step is min(h, 0.5) and
// the shadow term min(res, K h / t). Past the cap, h changes neither: the step is 0.5 and K h / t exceeds res by
// 0.1 %, far beyond the few ULPs any conformant division is off by. So a capped evaluation (culling everything
// farther) gives the same bits as the full one.
SHADE_FN float shadowCap(float res, float t) {
  PRECISE float cap = max(SHADOW_MAX_STEP, res * t * (1.0f / SHADOW_K) * 1.001f);
  return cap;
}

// Whether no step from t on can lower res (savings only): the rest of the ray stays clear of everything. Every opaque
// object but the floor plane lies in the frame's opaque box, so the scene is at least as far as the nearer of the
// floor and the box's largest per-axis gap. Along the ray both grow at a fixed rate (the floor's at rd.y, an axis gap at
// |rd.a| once the point is past that face and moving away), and each later step's cap grows at res/8 * 1.001 per unit
// (shadowCap; SETTLE_SLOPE covers its rounding too). So when both bounds exceed the cap now by CULL_MARGIN and grow at
// least as fast, every later step's evaluation would return at least its cap and leave res as it is (shadowCap): the
// shadow is settled, and the loop may stop with the same bits.
SHADE_CONST float SETTLE_SLOPE = 0.126f;  // > 1.001 / SHADOW_K with room for three roundings

SHADE_FN bool axisClear(float p, float d, float lo, float hi, float need, float slope) {
  return (p - hi >= need && d >= slope) || (lo - p >= need && -d >= slope);
}

// p: the step's point; need: its cap plus CULL_MARGIN.
SHADE_FN bool shadowSettled(vec3 p, vec3 rd, float need, float res) {
  FrameParams f = sceneFrame();
  PRECISE float slope = res * SETTLE_SLOPE;
  if (!(p.y - ARENA_FLOOR_Y >= need && rd.y >= slope)) {
    return false;
  }
  return axisClear(p.x, rd.x, f.opaqueLo.x, f.opaqueHi.x, need, slope) ||
         axisClear(p.y, rd.y, f.opaqueLo.y, f.opaqueHi.y, need, slope) ||
         axisClear(p.z, rd.z, f.opaqueLo.z, f.opaqueHi.z, need, slope);
}

// Soft shadow toward a light at distance maxDist: the closest miss along the ray, scaled by k, darkens the point.
// `noise` in [0, 1) jitters the start per pixel so that banding becomes fine noise.
//
// Steps proven clear (savings only). An evaluation at t_i also bounds from below the arena's distance by a_i and every
// other object's by c_i (probeOpaque), and a distance field changes by at most the distance moved (planes, boxes and
// rounded boxes are 1-Lipschitz; a debris cube is turned by cosines and sines whose squares sum to 1 within 3e-5, so
// its distance is (1 + 3e-5)-Lipschitz, under 10^-3 of slack over the few units a bound spans). So at a later step t_j the
// objects are at least c_i - (t_j - t_i) away, and the arena at least a_i - (t_j - t_i) or cavityBound(p_j), computed
// at the step itself (the better bound inside the arena, where the ray often runs along a wall or the floor). When
// both are at least the step's cap, the step's evaluation could only have returned a value of at least the cap, which
// (shadowCap) moves t by exactly SHADOW_MAX_STEP and leaves res as it is: the step takes that without evaluating
// anything, with the same bits. When only the objects are proven farther, the step evaluates the arena alone: the full
// evaluation's distance is the arena's wherever that is below the cap (ties keep a distance's bits whoever wins them),
// and at least the cap otherwise. The tests carry CULL_MARGIN, which covers the rounding of the positions (ro + rd t,
// |rd| = 1 within a few ULPs), of the sums and of the distances themselves, a few ULPs of coordinates up to about
// 150 and t up to about 100, and the cubes' slack above (under 10^-3 together, against 1/64). Once the ray has left the opaque box for good (shadowSettled), no step can change
// anything and the loop ends. The full workload evaluates every step.
SHADE_FN ShadowResult softShadow(vec3 ro, vec3 rd, float maxDist, float noise, uint maxSteps) {
  ShadowResult r;
  PRECISE float res = 1.0f;
  PRECISE float t = 0.05f + noise * 0.02f;
  PRECISE float arenaUntil = 0.0f;  // t_i + a_i of the last evaluation (see above)
  PRECISE float clearUntil = 0.0f;  // t_i + c_i
  bool skips = sceneCulling();
  r.evals = 0u;
  for (uint i = 0u; i < maxSteps; i++) {
    PRECISE float cap = shadowCap(res, t);
    PRECISE float need = cap + CULL_MARGIN;
    PRECISE vec3 p = ro + rd * t;
    if (skips && shadowSettled(p, rd, need, res)) {
      break;
    }
    PRECISE float reach = t + need;
    bool objectsClear = skips && reach <= clearUntil;
    if (objectsClear && (reach <= arenaUntil || need <= cavityBound(p))) {
      t = t + SHADOW_MAX_STEP;
    } else {
      r.evals = r.evals + 1u;
      // Where only the arena can come within the cap, its distance is what the step would get.
      OpaqueProbe o = probeOpaque(p, cap, objectsClear);
      float h = o.hit.d;
      arenaUntil = t + o.arena;
      if (!objectsClear) {
        clearUntil = t + o.clearance;
      }
      if (quotientMayLower(SHADOW_K * h, t, res)) {
        res = min(res, sdiv(SHADOW_K * h, t));
      }
      t = t + min(max(h, SHADOW_MIN_STEP), SHADOW_MAX_STEP);
    }
    if (res < 0.001f || t > maxDist) {
      break;
    }
  }
  r.light = ftz(clamp01(res));
  return r;
}

SHADE_END

#endif
