// shade/shading.h — materials, lights and the per-pixel entry point. Common C++/GLSL subset (see prelude.h).
//
//   Materials ........ neon bricks in their level colours, emissive balls, paddle, dark walls, the Tron grid floor
//   Lights ........... one key light with a soft shadow, up to four ball lights with coloured soft shadows
//   shadePixel() ..... primary ray, shading, ball halos; returns HDR colour and the diagnostics
#ifndef RADIANCE_SHADE_SHADING_H
#define RADIANCE_SHADE_SHADING_H
#include "march.h"

SHADE_BEGIN

SHADE_CONST float CAMERA_Z = 48.0f;
SHADE_CONST float CAMERA_FOCAL = 1.2f;
SHADE_CONST float SURFACE_OFFSET = 0.01f;

struct PixelResult {
  vec3 hdr;        // linear HDR radiance, finite and >= 0
  float depth;     // distance to the hit, MARCH_ESCAPE on a miss
  uint material;   // MAT_*; MAT_NONE on a miss
  uint steps;      // primary-ray steps
  uint evals;      // every scene evaluation of this pixel (primary, normal, shadows)
  uint rays;       // primary plus shadow rays
};


// Blinn-Phong lobe with exponent 32, by five squarings (no pow()).
SHADE_FN float specular32(vec3 n, vec3 l, vec3 v) {
  vec3 hv = normalize3(l + v, n);
  PRECISE float s = clamp01(dot3(n, hv));
  s = ftz(s * s);
  s = ftz(s * s);
  s = ftz(s * s);
  s = ftz(s * s);
  s = ftz(s * s);
  return s;
}

// The glowing grid on the floor: thin lines every 2 units, fading with distance from the camera.
SHADE_FN vec3 floorEmission(vec3 p, float t) {
  PRECISE float gx = fract1(p.x * 0.5f);
  PRECISE float gz = fract1(p.z * 0.5f);
  PRECISE float lx = min(gx, 1.0f - gx);
  PRECISE float lz = min(gz, 1.0f - gz);
  PRECISE float line = clamp01(1.0f - min(lx, lz) * 25.0f);
  PRECISE float fade = sdiv(1.0f, 1.0f + t * t * 0.0004f);
  PRECISE vec3 colour = vec3(0.1f, 0.55f, 1.0f) * (line * 1.6f * fade);
  return colour;
}

struct Surface {
  vec3 albedo;
  vec3 emission;
  float shininess;  // weight of the specular lobe
};

SHADE_FN Surface surfaceAt(SceneHit h, vec3 p, vec3 n, vec3 v, float t, FrameParams f) {
  Surface s;
  s.albedo = vec3(0.05f);
  s.emission = vec3(0.0f);
  s.shininess = 0.0f;
  if (h.material == MAT_FLOOR) {
    s.albedo = vec3(0.03f, 0.035f, 0.05f);
    s.emission = floorEmission(p, t);
    s.shininess = 0.6f;
  } else if (h.material == MAT_WALL) {
    s.albedo = vec3(0.022f, 0.022f, 0.034f);
    s.shininess = 0.15f;
  } else if (h.material == MAT_BALL) {
    SceneBall b = sceneBall(h.index);
    PRECISE vec3 c = vec3(b.colour.x, b.colour.y, b.colour.z);
    s.albedo = c;
    s.emission = c * (1.5f + 2.0f * f.glow);
  } else if (h.material == MAT_PADDLE) {
    s.albedo = vec3(0.55f, 0.6f, 0.7f);
    s.emission = vec3(0.05f, 0.25f, 0.45f);
    s.shininess = 1.0f;
  } else if (h.material == MAT_BRICK) {
    vec3 c = unpackColour(sceneBrick(h.index).colour);
    // Neon: a dim body with edges that glow brighter where the surface turns away from the viewer.
    PRECISE float facing = clamp01(dot3(n, v));
    PRECISE float rim = (1.0f - facing) * (1.0f - facing);
    s.albedo = c * 0.45f;
    s.emission = c * (0.16f + 1.1f * rim);
    s.shininess = 0.5f;
  } else if (h.material == MAT_DEBRIS) {
    DebrisShape d = sceneDebris(h.index);
    vec3 c = vec3(d.colour.x, d.colour.y, d.colour.z);
    s.albedo = c * 0.7f;
    s.emission = c * 0.45f;
    s.shininess = 0.4f;
  }
  return s;
}

// Direct light at a surface point: the key light and the ball lights, each with its soft shadow.
struct Lighting {
  vec3 radiance;
  uint evals;
  uint rays;
};

SHADE_CONST vec3 KEY_LIGHT_POS = vec3(-8.0f, 30.0f, 36.0f);

// Direct light at a surface point. Light 0 is the key light (warm white, soft shadow up to 60 units), light i > 0
// ball i - 1's coloured light (nothing when the point is inside the ball). One loop serves both so that the kernel
// holds one copy of the soft-shadow march (the longest loop it runs); each light's sums keep the association they
// had when the key light was shaded on its own: (radiance + diffuse) + specular for the key, radiance + (diffuse +
// specular) for a ball.
SHADE_FN Lighting lightSurface(vec3 p, vec3 n, vec3 v, Surface s, float noise, FrameParams f) {
  Lighting L;
  L.radiance = s.albedo * 0.04f + s.emission;
  L.evals = 0u;
  L.rays = 0u;
  PRECISE vec3 origin = p + n * SURFACE_OFFSET;
  SHADE_NO_UNROLL  // nor peeled for the key light: that would be a second copy of the march
  for (uint i = 0u; i <= f.lightCount; i++) {
    bool key = i == 0u;
    PRECISE vec3 target = KEY_LIGHT_POS;
    PRECISE vec4 colour = vec4(1.0f, 0.95f, 0.88f, 0.0f);
    float radius = 0.0f;
    if (!key) {
      SceneBall b = sceneBall(i - 1u);
      target = vec3(b.pos.x, b.pos.y, b.pos.z);
      radius = b.pos.w;
      colour = b.colour;
    }
    PRECISE vec3 toLight = target - p;
    float dist = length3(toLight);
    vec3 l = normalize3(toLight, n);
    PRECISE float facing = ftz(max(dot3(n, l), 0.0f));
    uint evals = 0u;
    PRECISE vec3 ball = vec3(0.0f);
    if (facing > 0.0f && (key || dist > radius)) {
      ShadowResult sh = softShadow(origin, l, key ? min(dist, 60.0f) : dist - radius, noise, f.shadowSteps);
      evals = sh.evals;
      L.rays = L.rays + 1u;
      PRECISE float w;
      PRECISE float lobe;
      if (key) {
        w = sh.light * f.brightness * 0.6f;
        lobe = s.shininess;
      } else {
        PRECISE float atten = sdiv(colour.w * f.glow * 6.0f, 1.0f + dist * dist * 0.08f);
        w = atten * sh.light;
        lobe = s.shininess * 0.5f;
      }
      PRECISE vec3 c = vec3(colour.x, colour.y, colour.z) * w;
      PRECISE vec3 diffuse = s.albedo * c * facing;
      PRECISE vec3 specular = c * (lobe * specular32(n, l, v));
      if (key) {
        L.radiance = L.radiance + diffuse + specular;
      } else {
        ball = diffuse + specular;
      }
    }
    if (!key) {
      L.radiance = L.radiance + ball;
    }
    L.evals = L.evals + evals;
    if (profileStageEnd(STAGE_KEY_LIGHT + i, evals)) {  // contract.h numbers ball light i - 1's stage so
      break;
    }
  }
  return L;
}

// The glow around each ball seen along the primary ray (closest approach, rational falloff), up to the hit distance.
SHADE_FN vec3 ballHalos(vec3 ro, vec3 rd, float tMax, FrameParams f) {
  PRECISE vec3 sum = vec3(0.0f);
  for (uint i = 0u; i < f.ballCount; i++) {
    SceneBall b = sceneBall(i);
    PRECISE vec3 c = vec3(b.pos.x, b.pos.y, b.pos.z);
    PRECISE float tc = min(max(dot3(c - ro, rd), 0.0f), tMax);
    PRECISE vec3 closest = ftz3(ro + rd * tc - c);
    PRECISE float d2 = dot3(closest, closest);
    PRECISE float w = sdiv(f.glow * 0.35f, 1.0f + d2 * 1.5f);
    sum = sum + vec3(b.colour.x, b.colour.y, b.colour.z) * w;
  }
  return sum;
}

SHADE_FN vec3 background(float uvY) {
  PRECISE float g = clamp01(0.5f - uvY);
  PRECISE vec3 c = vec3(0.006f, 0.008f, 0.02f) + vec3(0.01f, 0.012f, 0.03f) * g;
  return c;
}

// The camera: at (0, 0, 48) looking down -z; uv = (pixel - dims / 2) / height, rd = normalize(uv.x, -uv.y, -1.2).
SHADE_FN vec2 pixelUv(uint x, uint y, FrameParams f) {
  PRECISE float fw = float(f.width);
  PRECISE float fh = float(f.height);
  PRECISE float u = sdiv(float(x) - 0.5f * fw, fh);
  PRECISE float v = sdiv(float(y) - 0.5f * fh, fh);
  return vec2(u, v);
}

SHADE_FN vec3 cameraRay(vec2 uv) {
  return normalize3(vec3(uv.x, -uv.y, -CAMERA_FOCAL), vec3(0.0f, 0.0f, -1.0f));
}

// One pixel: the primary ray, its shading and halos. Pure function of (x, y) and the scene.
// At the end of each stage (STAGE_*) a profile's truncated kernel stops and writes what it has computed so far, so
// that no compiler can drop the stage's work (shade/contract.h, profileStageEnd); every other kernel runs through.
SHADE_FN PixelResult shadePixel(uint x, uint y) {
  FrameParams f = sceneFrame();
  vec2 uv = pixelUv(x, y, f);
  float w = uv.y;
  vec3 ro = vec3(0.0f, 0.0f, CAMERA_Z);
  vec3 rd = cameraRay(uv);

  PrimaryResult primary = tracePrimary(ro, rd, f.maxSteps, f.hitEpsilon);
  MarchResult m = primary.march;
  PixelResult r;
  r.steps = m.steps;
  r.evals = m.steps;
  r.rays = 1u;
  r.depth = MARCH_ESCAPE;
  r.material = MAT_NONE;
  PRECISE vec3 colour = background(w);
  if (primary.stopped) {
    r.hdr = colour;
    return r;
  }
  if (m.hit) {
    vec3 p = primary.point;
    vec3 v = vec3(-rd.x, -rd.y, -rd.z);
    vec3 n = primary.normal;
    r.evals = r.evals + 4u;
    if (profileStageEnd(STAGE_NORMALS, 4u)) {
      r.hdr = n;
      return r;
    }
    Surface s = surfaceAt(m.nearest, p, n, v, m.t, f);
    Lighting L = lightSurface(p, n, v, s, pixelNoise(x, y, f.frameIndex), f);
    r.evals = r.evals + L.evals;
    r.rays = r.rays + L.rays;
    colour = L.radiance;
    r.depth = m.t;
    r.material = m.nearest.material;
  }
  if (profileStageEnd(STAGE_LAST_LIGHT, 0u)) {
    r.hdr = colour;
    return r;
  }
  PRECISE float haloEnd = m.hit ? m.t : MARCH_ESCAPE;
  r.hdr = colour + ballHalos(ro, rd, haloEnd, f);
  profileStageEnd(STAGE_HALOS, 0u);
  return r;
}

SHADE_END

#endif
