// render_cpu/render_cpu.h — the CPU reference raymarcher: the shared shading code evaluated per pixel with oneTBB
// over 8x8 tiles. Output is identical, bit for bit, whatever the thread count and the order tiles run in.
#pragma once
#include <memory>

#include "frame/frame.h"

namespace rad::render_cpu {

// Floating-point exceptions a frame raised while shading (bit set = raised somewhere). Strict mode promises none:
// no NaN (invalid), no infinity (overflow, division by zero), no subnormal (underflow, denormal operand).
enum FloatFlags : unsigned {
  kInvalid = 1u << 0,
  kDivideByZero = 1u << 1,
  kOverflow = 1u << 2,
  kUnderflow = 1u << 3,
  kDenormalOperand = 1u << 4,  // x86 only
};

struct CpuFrame {
  frame::Frame frame;
  unsigned floatFlags = 0;
};

// Renders one packed scene. `options.threads` = 0 uses every core.
CpuFrame renderScene(const frame::PackedScene& scene, const frame::RenderOptions& options);

std::unique_ptr<frame::Renderer> makeCpuRenderer();

// What the primary ray of one pixel finds: for tests of the march and of surface normals.
struct PixelProbe {
  bool hit = false;
  float t = 0.0f;
  unsigned steps = 0;
  unsigned material = 0;
  float normal[3] = {0.0f, 0.0f, 0.0f};  // unit surface normal at the hit (zero on a miss)
  float position[3] = {0.0f, 0.0f, 0.0f};  // where the ray ended
};
PixelProbe probePixel(const frame::PackedScene& scene, unsigned x, unsigned y);

// The scene SDF (balls included) at a point, as the march sees it: for property tests of the distance field.
float sceneDistance(const frame::PackedScene& scene, const float point[3]);

// March one arbitrary ray through the scene (budget `maxSteps`), for rays no camera pixel takes.
PixelProbe probeRay(const frame::PackedScene& scene, const float origin[3], const float direction[3], unsigned maxSteps);

// The lower bounds the soft shadows prove steps with (shade/march.h), at a point, beside the distances they bound: for
// tests of those proofs. The scene's own savings bits decide whether probeOpaque culls and bounds at all.
struct BoundsProbe {
  float arena = 0.0f;          // the arena's distance (mapArena)
  float objects = 0.0f;        // the nearest paddle, live brick or debris cube, every one evaluated
  float probeArena = 0.0f;     // probeOpaque's arena bound
  float probeObjects = 0.0f;   // probeOpaque's clearance (every object but the arena)
  float cavity = 0.0f;         // cavityBound
  float capped = 0.0f;         // probeOpaque's distance with the given cap
};
BoundsProbe probeBounds(const frame::PackedScene& scene, const float point[3], float cap);

// Whether a shadow ray at distance t with shadow term res counts as settled (shadowSettled: no later step can lower
// the term), and the cap a step at t would have (shadowCap).
bool shadowSettledAt(const frame::PackedScene& scene, const float origin[3], const float direction[3], float t, float res);
float shadowCapAt(float res, float t);

}  // namespace rad::render_cpu
