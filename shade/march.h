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

// Sphere tracing: step by the scene distance until it drops below hitEpsilon (hit), t passes MARCH_ESCAPE (escape)
// or the budget runs out (treated as a miss, as a real-time raymarcher would).
SHADE_FN MarchResult march(vec3 ro, vec3 rd, uint maxSteps, float hitEpsilon) {
  MarchResult r;
  r.hit = false;
  r.t = 0.0f;
  r.steps = 0u;
  r.nearest = makeHit(MARCH_ESCAPE, MAT_NONE, 0u);
  for (uint i = 0u; i < maxSteps; i++) {
    PRECISE vec3 p = ro + rd * r.t;
    SceneHit h = mapScene(p);
    r.steps = r.steps + 1u;
    if (h.d < hitEpsilon) {
      r.hit = true;
      r.nearest = h;
      break;
    }
    r.t = r.t + h.d;
    if (r.t > MARCH_ESCAPE) {
      break;
    }
  }
  return r;
}

// Surface normal from four scene evaluations on a tetrahedron (the gradient of the distance field).
SHADE_FN vec3 sceneNormal(vec3 p, vec3 fallback) {
  PRECISE float e = NORMAL_EPSILON;
  PRECISE float a = mapScene(p + vec3(e, -e, -e)).d;
  PRECISE float b = mapScene(p + vec3(-e, -e, e)).d;
  PRECISE float c = mapScene(p + vec3(-e, e, -e)).d;
  PRECISE float d = mapScene(p + vec3(e, e, e)).d;
  PRECISE vec3 g = vec3(a - b - c + d, -a - b + c + d, -a + b - c + d);
  return normalize3(g, fallback);
}

struct ShadowResult {
  float light;  // 1 = fully lit, 0 = fully shadowed
  uint steps;
};

// The distance below which a shadow step's result depends on the scene distance h: the step is min(h, 0.5) and
// the shadow term min(res, K h / t). Past the cap, h changes neither: the step is 0.5 and K h / t exceeds res by
// 0.1 %, far beyond the few ULPs any conformant division is off by. So a capped evaluation (culling everything
// farther) gives the same bits as the full one.
SHADE_FN float shadowCap(float res, float t) {
  PRECISE float cap = max(SHADOW_MAX_STEP, res * t * (1.0f / SHADOW_K) * 1.001f);
  return cap;
}

// Soft shadow toward a light at distance maxDist: the closest miss along the ray, scaled by k, darkens the point.
// `noise` in [0, 1) jitters the start per pixel so that banding becomes fine noise.
SHADE_FN ShadowResult softShadow(vec3 ro, vec3 rd, float maxDist, float noise, uint maxSteps) {
  ShadowResult r;
  PRECISE float res = 1.0f;
  PRECISE float t = 0.05f + noise * 0.02f;
  r.steps = 0u;
  for (uint i = 0u; i < maxSteps; i++) {
    r.steps = r.steps + 1u;
    PRECISE vec3 p = ro + rd * t;
    float h = mapOpaque(p, shadowCap(res, t)).d;
    if (quotientMayLower(SHADOW_K * h, t, res)) {
      res = min(res, sdiv(SHADOW_K * h, t));
    }
    t = t + min(max(h, SHADOW_MIN_STEP), SHADOW_MAX_STEP);
    if (res < 0.001f || t > maxDist) {
      break;
    }
  }
  r.light = ftz(clamp01(res));
  return r;
}

SHADE_END

#endif
