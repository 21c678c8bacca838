// shade/post.h — bloom, tone mapping and display encoding. Common C++/GLSL subset (see prelude.h).
//
// Bloom runs at half resolution: a bright pass averaged over 2x2 pixels, a separable 9-tap binomial blur (weights
// k/256, exact in binary), then a bilinear upsample with fixed weights added to the HDR image. Every pass is a pure
// function of its input image, read through an accessor the kernel defines:
//   vec3 postInput(int x, int y)   (coordinates already clamped by the caller)
// Then ACES-fitted tone mapping and an sRGB encoding built from square roots instead of pow().
#ifndef RADIANCE_SHADE_POST_H
#define RADIANCE_SHADE_POST_H
#include "math.h"

SHADE_BEGIN

SHADE_CONST float BLOOM_THRESHOLD = 1.0f;

SHADE_FN int clampCoord(int v, int size) {
  return min(max(v, 0), size - 1);
}

SHADE_FN vec3 brightPass(vec3 c) {
  PRECISE vec3 r = max(c - vec3(BLOOM_THRESHOLD), vec3(0.0f));
  return r;
}

// Half-resolution pixel (x, y) of the bright pass of a full-resolution image of size w x h.
SHADE_FN vec3 bloomDownsample(int x, int y, int w, int h) {
  int x0 = clampCoord(2 * x, w);
  int x1 = clampCoord(2 * x + 1, w);
  int y0 = clampCoord(2 * y, h);
  int y1 = clampCoord(2 * y + 1, h);
  PRECISE vec3 s = brightPass(postInput(x0, y0)) + brightPass(postInput(x1, y0)) + brightPass(postInput(x0, y1)) +
                   brightPass(postInput(x1, y1));
  PRECISE vec3 r = s * 0.25f;
  return r;
}

// Binomial weights C(8, k) / 256 for k = 0..8.
SHADE_FN float blurWeight(int k) {
  int d = k < 4 ? k : 8 - k;
  float w = 0.0f;
  if (d == 0) {
    w = 1.0f;
  } else if (d == 1) {
    w = 8.0f;
  } else if (d == 2) {
    w = 28.0f;
  } else if (d == 3) {
    w = 56.0f;
  } else {
    w = 70.0f;
  }
  return w * 0.00390625f;
}

// One tap direction of the separable blur over an image of size w x h: (dx, dy) is (1, 0) or (0, 1).
SHADE_FN vec3 bloomBlur(int x, int y, int w, int h, int dx, int dy) {
  PRECISE vec3 s = vec3(0.0f);
  for (int k = 0; k < 9; k++) {
    int sx = clampCoord(x + (k - 4) * dx, w);
    int sy = clampCoord(y + (k - 4) * dy, h);
    s = s + postInput(sx, sy) * blurWeight(k);
  }
  return ftz3(s);
}

// The blurred half-resolution image (size hw x hh) sampled bilinearly at full-resolution pixel (x, y).
SHADE_FN vec3 bloomUpsample(int x, int y, int hw, int hh) {
  int bx = x / 2;
  int by = y / 2;
  int nx = clampCoord((x % 2 == 0) ? bx - 1 : bx + 1, hw);
  int ny = clampCoord((y % 2 == 0) ? by - 1 : by + 1, hh);
  bx = clampCoord(bx, hw);
  by = clampCoord(by, hh);
  PRECISE vec3 top = postInput(bx, by) * 0.75f + postInput(nx, by) * 0.25f;
  PRECISE vec3 bottom = postInput(bx, ny) * 0.75f + postInput(nx, ny) * 0.25f;
  PRECISE vec3 r = top * 0.75f + bottom * 0.25f;
  return r;
}

SHADE_FN vec3 bloomComposite(vec3 hdr, vec3 bloom, float strength) {
  PRECISE vec3 r = hdr + bloom * strength;
  return r;
}

// ACES filmic curve (Narkowicz's fit): a rational function, so no transcendental is needed.
SHADE_FN float acesFilm(float x) {
  PRECISE float a = x * (2.51f * x + 0.03f);
  PRECISE float b = x * (2.43f * x + 0.59f) + 0.14f;
  return clamp01(sdiv(a, b));
}

// Linear [0, 1] to sRGB, with square roots standing in for pow(x, 1/2.4) (within half an 8-bit level).
SHADE_FN float srgbEncode(float x) {
  float c = clamp01(x);
  if (c < 0.0031308f) {
    PRECISE float lin = c * 12.92f;
    return ftz(lin);
  }
  float s1 = ssqrt(c);
  float s2 = ssqrt(s1);
  float s3 = ssqrt(s2);
  PRECISE float r = 0.585122381f * s1 + 0.783140355f * s2 - 0.368262736f * s3;
  return clamp01(r);
}

// HDR radiance (bloom already added) to 8-bit display levels.
SHADE_FN uvec3 displayLevels(vec3 hdr) {
  PRECISE float r = srgbEncode(acesFilm(hdr.x)) * 255.0f + 0.5f;
  PRECISE float g = srgbEncode(acesFilm(hdr.y)) * 255.0f + 0.5f;
  PRECISE float b = srgbEncode(acesFilm(hdr.z)) * 255.0f + 0.5f;
  return uvec3(uint(r), uint(g), uint(b));
}

SHADE_END

#endif
