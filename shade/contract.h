// shade/contract.h — the contract between the shared shading code and its two hosts (render_cpu, the GPU kernels in
// render_gpu/shaders, and the GLSL check in tests/glsl). Everything a host must agree on with the shared headers and
// with the other host lives here, once:
//
//   Layouts .......... the std430 structs of the frame (FrameParams, SceneBall, DebrisShape, CullBounds, the grid)
//   Savings .......... the SAVE_* bits and the questions both hosts ask of them
//   Bindings ......... storage-buffer binding numbers and the push-constant block of every kernel
//   Packing .......... how a kernel packs its diagnostics and display pixels, and how a host unpacks them
//   Profiling ........ the render kernel's stages and the work counted per stage (`radiance render --profile`)
//   Accessors ........ the functions the shared headers read the scene through; each host defines them (GLSL:
//                      storage-buffer reads; C++: a thread-local binding to the frame being rendered)
//
// Every struct is mirrored byte for byte in a GPU buffer; the static_asserts at the bottom keep the C++ view honest.
// vec4 members keep std430 and C++ layouts identical without padding rules to remember.
#ifndef RADIANCE_SHADE_CONTRACT_H
#define RADIANCE_SHADE_CONTRACT_H
#include "world.h"
#ifdef __cplusplus
#include <cstddef>
#endif

SHADE_BEGIN

// ---- Layouts -----------------------------------------------------------------------------------------------------

// The per-frame parameters every shader invocation reads (144 bytes).
struct FrameParams {
  uint width;
  uint height;
  uint maxSteps;     // primary-ray march budget, 1..1024
  uint frameIndex;   // the tick being rendered: seeds the per-pixel jitter
  uint debrisCount;  // DebrisShape entries in use
  uint ballCount;    // SceneBall entries in use (active balls, slot order)
  uint lightCount;   // the first lightCount balls cast light and shadows (at most MAX_BALL_LIGHTS)
  uint shadowSteps;  // soft-shadow march budget, 1..160
  float brightness;  // key-light intensity
  float glow;        // ball emission and light intensity
  float hitEpsilon;  // a primary ray hits when the scene distance drops below this
  float bloomStrength;
  uint savings;      // SAVE_* bits: work the frame may skip because it cannot change the result
  uint reserved0;
  uint reserved1;
  uint reserved2;
  vec4 paddle;       // centre x, centre y, half width, half height
  vec4 opaqueLo;     // xyz: a box that holds every opaque object but the floor plane (the arena's walls, the paddle,
  vec4 opaqueHi;     //   the live bricks, every debris cube's circumsphere); w unused. See shadowSettled (march.h).
  vec4 bricksLo;     // the box of every live brick's centre, as a CullBounds group of all bricks (lo.w = 1: none)
  vec4 bricksHi;
};

// ---- Savings -----------------------------------------------------------------------------------------------------

// Savings (FrameParams.savings). Each one skips work that provably cannot change a single bit of the frame; with
// none set (`--effects all`) every object is evaluated at every step and every pass runs.
SHADE_CONST uint SAVE_CULL_OBJECTS = 1u;  // skip bricks and debris whose distance bound exceeds the nearest so far
SHADE_CONST uint SAVE_SKIP_BLOOM = 2u;    // no bloom passes when the bloom strength is 0
SHADE_CONST uint SAVE_ALL = 3u;

// ---- Layouts (continued) ------------------------------------------------------------------------------------------

// An active ball as the renderer sees it: pos.w is the radius, colour.w the light intensity.
struct SceneBall {
  vec4 pos;
  vec4 colour;
};

// A debris particle prepared for rendering: centre and half size, the cos/sin of its two tumble angles, colour.
struct DebrisShape {
  vec4 center;    // xyz, w = half size
  vec4 rotation;  // cos a, sin a (about z), cos b, sin b (about x)
  vec4 colour;    // rgb, w unused
};

// Culling groups: the bricks and the debris in runs of eight consecutive entries (the scene loops' own groups). A
// group's bounds are the box around its live members' centres (lo, hi; lo.w = 1 when the group has none); a ray step
// skips a whole group when even the nearest possible member is farther than the nearest object so far. Bricks of a
// group share a row; debris of a group were spawned by one brick, so the boxes stay small.
SHADE_CONST uint BRICK_GROUPS = BRICK_SLOTS / 8u;
SHADE_CONST uint DEBRIS_GROUPS = MAX_DEBRIS / 8u;
struct CullBounds {
  vec4 lo;
  vec4 hi;
};

// The debris grid: debris entries sorted into 2x2-unit cells of the field by their centre (z ignored), so that a ray
// step near a surface visits only the cells its nearest-possible debris can lie in. Words of the grid buffer:
// [0] 1 when the grid holds every entry (0: not built, use the groups), [1 + c] the first entry of cell c (row-major,
// GRID_CELLS + 1 values), [GRID_FLOOR_BASE + c] the float bits of cell c's debris floor: no debris surface lies nearer
// than it to any point of the cell's column (border cells reach out to infinity, z is ignored), so a step whose
// nearest object so far is nearer than the floor skips every debris with one read. [GRID_INDEX_BASE + k] the debris
// index of the k-th entry, ascending within a cell.
SHADE_CONST float GRID_MIN_X = -22.0f;
SHADE_CONST float GRID_MIN_Y = -16.0f;
SHADE_CONST float GRID_CELL = 2.0f;
SHADE_CONST uint GRID_W = 22u;
SHADE_CONST uint GRID_H = 17u;
SHADE_CONST uint GRID_CELLS = GRID_W * GRID_H;
SHADE_CONST uint GRID_FLOOR_BASE = GRID_CELLS + 2u;
SHADE_CONST uint GRID_INDEX_BASE = GRID_FLOOR_BASE + GRID_CELLS;
SHADE_CONST uint GRID_WORDS = GRID_INDEX_BASE + MAX_DEBRIS;

// The cell a coordinate falls in, clamped to the grid (the host builds the grid with the same function).
SHADE_FN uint gridCell(float v, float origin, uint cells) {
  PRECISE float c = floor((v - origin) * (1.0f / GRID_CELL));
  return uint(clamp(c, 0.0f, float(cells - 1u)));
}

// Material ids, carried with the distance of the nearest object and written to the material diagnostic image.
SHADE_CONST uint MAT_NONE = 0u;
SHADE_CONST uint MAT_FLOOR = 1u;
SHADE_CONST uint MAT_WALL = 2u;
SHADE_CONST uint MAT_BALL = 3u;
SHADE_CONST uint MAT_PADDLE = 4u;
SHADE_CONST uint MAT_BRICK = 5u;
SHADE_CONST uint MAT_DEBRIS = 6u;
SHADE_CONST uint MATERIAL_COUNT = 7u;

SHADE_CONST uint MAX_BALL_LIGHTS = 4u;
SHADE_CONST uint MAX_SHADOW_STEPS = 160u;
SHADE_CONST uint MAX_RAY_STEPS = 1024u;

// The bloom passes run unless the bloom strength is 0 and the frame may skip them (SAVE_SKIP_BLOOM). Composited
// at strength 0 the bloom adds +0 to every pixel, so skipping the passes changes no bit.
SHADE_FN bool bloomPassesNeeded(FrameParams f) {
  return f.bloomStrength > 0.0f || (f.savings & SAVE_SKIP_BLOOM) == 0u;
}

// Whether the frame may cull objects (SAVE_CULL_OBJECTS): the CPU's switch, and the GPU's choice of render variant.
SHADE_FN bool cullingAllowed(FrameParams f) {
  return (f.savings & SAVE_CULL_OBJECTS) != 0u;
}

// Bloom works at half resolution, rounding up: a w x h frame has a halfSize(w) x halfSize(h) bloom image.
SHADE_FN uint halfSize(uint n) {
  return (n + 1u) / 2u;
}

// ---- Bindings ----------------------------------------------------------------------------------------------------

// One descriptor set of storage buffers, the same for every kernel.
SHADE_CONST uint BINDING_SCENE = 0u;      // { FrameParams frame; SceneBall balls[MAX_BALLS]; Brick bricks[BRICK_SLOTS]; }
SHADE_CONST uint BINDING_SHAPES = 1u;     // DebrisShape[]: the debris as the render kernel draws it
SHADE_CONST uint BINDING_PARTICLES = 2u;  // Particle[]: the debris as the physics kernel steps it
SHADE_CONST uint BINDING_HDR = 3u;        // vec4 per pixel: linear RGB (bloom included after the composite)
SHADE_CONST uint BINDING_DIAG = 4u;       // uvec4 per pixel: packDiagnostics
SHADE_CONST uint BINDING_BLOOM_A = 5u;    // vec4 per half-size pixel
SHADE_CONST uint BINDING_BLOOM_B = 6u;
SHADE_CONST uint BINDING_DISPLAY = 7u;    // uint per pixel: packDisplay
SHADE_CONST uint BINDING_CULL = 8u;       // CullBounds[BRICK_GROUPS + DEBRIS_GROUPS]
SHADE_CONST uint BINDING_GRID = 9u;       // uint[GRID_WORDS]
SHADE_CONST uint BINDING_PROFILE = 10u;   // uint[PROFILE_WORDS]: the work counted (the counting variant only)
SHADE_CONST uint BINDING_COUNT = 11u;

// The push constants of every kernel (16 bytes). The frame's size, bloom strength and every other per-frame value
// come from FrameParams alone, so a kernel's bounds check and its camera mapping cannot disagree.
struct KernelPush {
  uint rowOffset;  // render: first row of this dispatch (heavy frames are split into bands)
  uint count;      // physics, shapes: particles to process; render: rows of this dispatch
  float paddleX;   // physics: the paddle's centre after this tick's move
  uint reserved;
};

// ---- Packing -----------------------------------------------------------------------------------------------------

// Diagnostics per pixel: depth bits, material | rays << 8, primary-ray steps, scene evaluations.
SHADE_FN uvec4 packDiagnostics(float depth, uint material, uint rays, uint steps, uint evals) {
  return uvec4(floatBitsToUint(depth), material | (rays << 8u), steps, evals);
}
SHADE_FN uint diagMaterial(uvec4 d) {
  return d.y & 255u;
}
SHADE_FN uint diagRays(uvec4 d) {
  return d.y >> 8u;
}

// Display pixels: sRGB levels packed R | G << 8 | B << 16 | 255 << 24 (RGBA8 in memory, little-endian).
SHADE_FN uint packDisplay(uvec3 levels) {
  return levels.x | (levels.y << 8u) | (levels.z << 16u) | 0xFF000000u;
}
// Channel c (0 = red) of a packed RGBA8 colour: display pixels and brick colours alike.
SHADE_FN uint channelOf(uint packed, uint c) {
  return (packed >> (8u * c)) & 255u;
}
// A packed RGBA8 colour as linear 0..1 floats (bricks and balls are packed this way).
SHADE_FN vec3 unpackColour(uint c) {
  return vec3(float(channelOf(c, 0u)), float(channelOf(c, 1u)), float(channelOf(c, 2u))) * 0.003921569f;
}

// ---- Profiling ---------------------------------------------------------------------------------------------------

// The render kernel's stages, in the order a pixel runs them (shadePixel). A pixel reports the end of each stage it
// reaches through profileStageEnd; a profile truncates the kernel after each stage in turn and times the
// differences (docs/PERFORMANCE.md), and counts the work each stage did.
SHADE_CONST uint STAGE_PRIMARY = 0u;     // the primary ray's march
SHADE_CONST uint STAGE_NORMALS = 1u;     // the surface normal at a hit (four scene evaluations)
SHADE_CONST uint STAGE_KEY_LIGHT = 2u;   // the hit's material, the key light's soft shadow and its shading
SHADE_CONST uint STAGE_BALL_LIGHT = 3u;  // + i: ball light i's soft shadow and shading (i < MAX_BALL_LIGHTS)
SHADE_CONST uint STAGE_LAST_LIGHT = STAGE_BALL_LIGHT + MAX_BALL_LIGHTS - 1u;  // every pixel ends it, lit or not
SHADE_CONST uint STAGE_HALOS = STAGE_LAST_LIGHT + 1u;  // the ball halos along the primary ray: the kernel's end
SHADE_CONST uint PROFILE_STAGES = STAGE_HALOS + 1u;

// The work counted per stage: what the cost model multiplies (docs/PERFORMANCE.md). Objects are counted where the
// scene is read (the accessors below), so a count is an object tested, after group culling, the debris grid and
// its floor: a bound test and, unless that culls it, a distance evaluation (without culling every tested object is
// evaluated). Stages also count the reads of their own shading (the hit object, each ball light, the halos' balls).
SHADE_CONST uint COUNT_RAYS = 0u;         // pixels whose stage evaluated the scene: rays (STAGE_NORMALS: normals)
SHADE_CONST uint COUNT_SCENE_EVALS = 1u;  // scene evaluations: march steps, four per normal, evaluated shadow steps
SHADE_CONST uint COUNT_BRICKS = 2u;       // live bricks tested
SHADE_CONST uint COUNT_DEBRIS = 3u;       // debris tested
SHADE_CONST uint COUNT_BALLS = 4u;        // balls tested
SHADE_CONST uint COUNT_CULL_GROUPS = 5u;  // culling groups tested (savings only)
SHADE_CONST uint COUNT_GRID_WORDS = 6u;   // debris-grid words read (savings only)
SHADE_CONST uint PROFILE_COUNTERS = 7u;
// The counting variant's buffer: per stage, per counter, a 64-bit sum as its low and high words.
SHADE_CONST uint PROFILE_WORDS = 2u * PROFILE_COUNTERS * PROFILE_STAGES;

SHADE_FN uint profileWord(uint stage, uint counter) {
  return 2u * (stage * PROFILE_COUNTERS + counter);
}

// ---- Accessors ---------------------------------------------------------------------------------------------------

// Declared here, defined by each host before it includes scene.h / post.h (GLSL takes prototypes; C++ declares them
// inline and render_cpu defines them). Division, square root and the flush of tiny values (sdiv, ssqrt, ftz) are declared in math.h.
SHADE_ACCESSOR FrameParams sceneFrame();
SHADE_ACCESSOR SceneBall sceneBall(uint i);
SHADE_ACCESSOR Brick sceneBrick(uint i);
SHADE_ACCESSOR DebrisShape sceneDebris(uint i);
SHADE_ACCESSOR CullBounds sceneCullBounds(uint group);
SHADE_ACCESSOR uint sceneGridWord(uint i);
SHADE_ACCESSOR bool sceneCulling();            // whether this frame culls (GPU: the render variant's constant)
SHADE_ACCESSOR vec3 postInput(int x, int y);   // the current post pass's input image (coordinates clamped)
// A pixel has finished `stage` (STAGE_*) with `sceneEvals` scene evaluations: a counting host books the work counted
// since the previous call to that stage. True when the kernel is truncated after `stage` (a profile's timing
// variants, GPU only): the pixel then writes what it has and stops. False in every kernel that renders frames.
SHADE_ACCESSOR bool profileStageEnd(uint stage, uint sceneEvals);

SHADE_END

#ifdef __cplusplus
namespace rad::shade {
// The scene storage buffer as the GPU declares it (BINDING_SCENE).
struct SceneData {
  FrameParams frame;
  SceneBall balls[MAX_BALLS];
  Brick bricks[BRICK_SLOTS];
};
}  // namespace rad::shade
static_assert(offsetof(rad::shade::SceneData, balls) == 144 && offsetof(rad::shade::SceneData, bricks) == 144 + 12 * 32 &&
              sizeof(rad::shade::SceneData) == 144 + 12 * 32 + 80 * 16, "SceneData must match its std430 layout");
static_assert(sizeof(rad::shade::FrameParams) == 144 && offsetof(rad::shade::FrameParams, paddle) == 64 &&
              offsetof(rad::shade::FrameParams, opaqueLo) == 80 && offsetof(rad::shade::FrameParams, bricksLo) == 112,
              "FrameParams must match its std430 layout (144 bytes)");
static_assert(sizeof(rad::shade::CullBounds) == 32, "CullBounds must match its std430 layout (32 bytes)");
static_assert(sizeof(rad::shade::SceneBall) == 32, "SceneBall must match its std430 layout (32 bytes)");
static_assert(sizeof(rad::shade::DebrisShape) == 48, "DebrisShape must match its std430 layout (48 bytes)");
static_assert(sizeof(rad::shade::KernelPush) == 16, "KernelPush must match its push-constant layout (16 bytes)");
#endif

#endif
