// render_gpu/shaders/radiance.comp — every GPU kernel of Radiance, one per KERNEL_* define. The build compiles each
// twice: STRICT=1 (correctly rounded division and sqrt, and a SPIR-V pass that marks every float instruction
// NoContraction) and STRICT=0 (native arithmetic). All the maths lives in the shared headers under shade/.
#version 450
#extension GL_GOOGLE_include_directive : require

#include "shade/contract.h"

#if defined(KERNEL_PHYSICS) || defined(KERNEL_SHAPES)
layout(local_size_x = 64) in;
#elif defined(KERNEL_RENDER)
// The render kernel's shape is the host's choice (`--workgroup`, constant_id 4 and 5; 8x8 unless told): every
// invocation shades its own pixel, so the shape moves only occupancy and divergence, never a bit.
layout(local_size_x = 8, local_size_y = 8) in;
layout(local_size_x_id = 4, local_size_y_id = 5) in;
#else
layout(local_size_x = 8, local_size_y = 8) in;
#endif

// Effect variants: the composite pass adds bloom only where the frame asks for it; the render pass culls objects
// only in its savings variant (the full-workload variant carries no culling code at all).
layout(constant_id = 0) const bool BLOOM_ENABLED = true;
layout(constant_id = 1) const bool CULL_OBJECTS = true;
// Profile variants of the render kernel (`radiance render --profile`): truncated after a stage (STAGE_*; the
// default, STAGE_HALOS, is the whole kernel), or counting the work of each stage into the profile buffer. With the
// defaults both fold away: the kernels that render frames carry neither.
layout(constant_id = 2) const uint STOP_AFTER_STAGE = STAGE_HALOS;
layout(constant_id = 3) const bool COUNT_WORK = false;

layout(std430, binding = BINDING_SCENE) readonly buffer SceneBuffer {
  FrameParams frame;
  SceneBall balls[MAX_BALLS];
  Brick bricks[BRICK_SLOTS];
} scene;
layout(std430, binding = BINDING_SHAPES) buffer ShapesBuffer { DebrisShape shapes[]; };
layout(std430, binding = BINDING_PARTICLES) buffer ParticleBuffer { Particle particles[]; };
layout(std430, binding = BINDING_HDR) buffer HdrBuffer { vec4 hdr[]; };
layout(std430, binding = BINDING_DIAG) buffer DiagBuffer { uvec4 diag[]; };
layout(std430, binding = BINDING_BLOOM_A) buffer BloomABuffer { vec4 bloomA[]; };
layout(std430, binding = BINDING_BLOOM_B) buffer BloomBBuffer { vec4 bloomB[]; };
layout(std430, binding = BINDING_DISPLAY) buffer DisplayBuffer { uint display[]; };
layout(std430, binding = BINDING_CULL) readonly buffer CullBuffer { CullBounds cullBounds[]; };
layout(std430, binding = BINDING_GRID) readonly buffer GridBuffer { uint grid[]; };
layout(std430, binding = BINDING_PROFILE) buffer ProfileBuffer { uint profileWords[]; };

layout(push_constant) uniform PushBlock { KernelPush pc; };

// The counting variant's tally of the invocation's work since its last stage ended (COUNT_* indices).
uint counted[PROFILE_COUNTERS];

void count(uint counter, uint n) {
  if (COUNT_WORK) {
    counted[counter] += n;
  }
}

// The accessors shade/contract.h declares: storage-buffer reads (counted in the counting variant).
FrameParams sceneFrame() { return scene.frame; }
SceneBall sceneBall(uint i) { count(COUNT_BALLS, 1u); return scene.balls[i]; }
Brick sceneBrick(uint i) {
  Brick b = scene.bricks[i];
  count(COUNT_BRICKS, b.hits != 0u ? 1u : 0u);
  return b;
}
DebrisShape sceneDebris(uint i) { count(COUNT_DEBRIS, 1u); return shapes[i]; }
CullBounds sceneCullBounds(uint g) { count(COUNT_CULL_GROUPS, 1u); return cullBounds[g]; }
uint sceneGridWord(uint i) { count(COUNT_GRID_WORDS, 1u); return grid[i]; }
bool sceneCulling() { return CULL_OBJECTS; }

// Adds n to the 64-bit sum at `word` (low word, high word): an addition that wraps the low word carries one.
void addToSum(uint word, uint n) {
  if (n != 0u) {
    uint before = atomicAdd(profileWords[word], n);
    if (before + n < before) {
      atomicAdd(profileWords[word + 1u], 1u);
    }
  }
}

bool profileStageEnd(uint stage, uint sceneEvals) {
  if (COUNT_WORK) {
    counted[COUNT_RAYS] = sceneEvals > 0u ? 1u : 0u;
    counted[COUNT_SCENE_EVALS] = sceneEvals;
    for (uint c = 0u; c < PROFILE_COUNTERS; c++) {
      addToSum(profileWord(stage, c), counted[c]);
      counted[c] = 0u;
    }
  }
  // The first test is a constant: false in the kernels that render frames, so that every stage end folds away.
  return STOP_AFTER_STAGE < STAGE_HALOS && stage >= STOP_AFTER_STAGE;
}

// The frame's size and its bloom image's, from FrameParams alone.
uint frameWidth() { return scene.frame.width; }
uint frameHeight() { return scene.frame.height; }
uint bloomWidth() { return halfSize(scene.frame.width); }
uint bloomHeight() { return halfSize(scene.frame.height); }

#include "shade/exact.h"
#if STRICT
float sdiv(float a, float b) { return exactDiv(a, b); }
float ssqrt(float x) { return exactSqrt(x); }
bool sparingExactOps() { return true; }
#else
float sdiv(float a, float b) { return a / b; }
float ssqrt(float x) { return sqrt(x); }
bool sparingExactOps() { return false; }
#endif

// Each post-processing pass reads one image: the kernel picks which.
#if defined(KERNEL_BLOOM_DOWN)
vec3 postInput(int x, int y) { vec4 v = hdr[y * int(frameWidth()) + x]; return vec3(v.x, v.y, v.z); }
#elif defined(KERNEL_BLOOM_BLUR_X) || defined(KERNEL_COMPOSITE)
vec3 postInput(int x, int y) { vec4 v = bloomA[y * int(bloomWidth()) + x]; return vec3(v.x, v.y, v.z); }
#else
vec3 postInput(int x, int y) { vec4 v = bloomB[y * int(bloomWidth()) + x]; return vec3(v.x, v.y, v.z); }
#endif

#include "shade/debris.h"
#include "shade/post.h"
#include "shade/shading.h"

// math.h declares ftz(): the flush of values below TINY (2^-60), which keeps subnormals out of every strict kernel and
// of the shapes kernels, whose debris shapes must match the CPU's bit for bit (the physics kernels have their own flush,
// debris.h). The fast render kernel leaves subnormals to the device instead, like its native division and sqrt: the
// flush costs every distance and colour a compare-and-select, and what it changes (values below 2^-60, and where a
// branch tests one, such as a light's facing above 0, the branch) stays far inside fast mode's tolerance.
#if STRICT || !defined(KERNEL_RENDER)
float ftz(float x) { return flushBelowTiny(x); }
#else
float ftz(float x) { return x; }
#endif

void main() {
#if defined(KERNEL_PHYSICS)
  uint i = gl_GlobalInvocationID.x;
  if (i < pc.count) {
    particles[i] = stepDebris(particles[i], pc.paddleX);
  }
#elif defined(KERNEL_SHAPES)
  uint i = gl_GlobalInvocationID.x;
  if (i < pc.count) {
    shapes[i] = shapeOfParticle(particles[i]);
  }
#elif defined(KERNEL_RENDER)
  uint x = gl_GlobalInvocationID.x;
  uint y = gl_GlobalInvocationID.y + pc.rowOffset;
  // A band's last workgroups may reach past its rows (a shape taller than the rows left): those rows are the next
  // band's, or outside the frame.
  if (x >= frameWidth() || y >= frameHeight() || gl_GlobalInvocationID.y >= pc.count) {
    return;
  }
  if (COUNT_WORK) {
    for (uint c = 0u; c < PROFILE_COUNTERS; c++) {
      counted[c] = 0u;
    }
  }
  PixelResult r = shadePixel(x, y);
  uint i = y * frameWidth() + x;
  hdr[i] = vec4(r.hdr, 0.0f);
  diag[i] = packDiagnostics(r.depth, r.material, r.rays, r.steps, r.evals);
#elif defined(KERNEL_BLOOM_DOWN) || defined(KERNEL_BLOOM_BLUR_X) || defined(KERNEL_BLOOM_BLUR_Y)
  int x = int(gl_GlobalInvocationID.x);
  int y = int(gl_GlobalInvocationID.y);
  int hw = int(bloomWidth());
  int hh = int(bloomHeight());
  if (x >= hw || y >= hh) {
    return;
  }
#if defined(KERNEL_BLOOM_DOWN)
  bloomA[y * hw + x] = vec4(bloomDownsample(x, y, int(frameWidth()), int(frameHeight())), 0.0f);
#elif defined(KERNEL_BLOOM_BLUR_X)
  bloomB[y * hw + x] = vec4(bloomBlur(x, y, hw, hh, 1, 0), 0.0f);
#else
  bloomA[y * hw + x] = vec4(bloomBlur(x, y, hw, hh, 0, 1), 0.0f);
#endif
#elif defined(KERNEL_COMPOSITE)
  uint x = gl_GlobalInvocationID.x;
  uint y = gl_GlobalInvocationID.y;
  if (x >= frameWidth() || y >= frameHeight()) {
    return;
  }
  uint i = y * frameWidth() + x;
  vec4 h = hdr[i];
  vec3 c = vec3(h.x, h.y, h.z);
  if (BLOOM_ENABLED) {
    c = bloomComposite(c, bloomUpsample(int(x), int(y), int(bloomWidth()), int(bloomHeight())), scene.frame.bloomStrength);
    hdr[i] = vec4(c, 0.0f);
  }
  uvec3 d = displayLevels(c);
  display[i] = packDisplay(d);
#endif
}
