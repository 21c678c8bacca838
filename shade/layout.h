// shade/layout.h — data shared by the CPU and GPU sides, in std430 layout, and the arena's fixed geometry.
//
// Every struct here is mirrored byte for byte in a GPU storage buffer; the static_asserts at the bottom keep the C++
// view honest. vec4 members keep std430 and C++ layouts identical without padding rules to remember.
#ifndef RADIANCE_SHADE_LAYOUT_H
#define RADIANCE_SHADE_LAYOUT_H
#include "prelude.h"
#ifdef __cplusplus
#include <cstddef>
#endif

SHADE_BEGIN

// A debris particle (48 bytes): pos.w is the active flag (>= 0.5 active), vel.w the spin rate (radians per tick),
// color.w the current rotation angle (radians).
struct Particle {
  vec4 pos;
  vec4 vel;
  vec4 color;
};

// A brick slot (16 bytes): centre, remaining hit points (0 = gone) and an RGBA8 colour packed little-endian.
struct Brick {
  float x;
  float y;
  uint hits;
  uint colour;
};

// The per-frame parameters every shader invocation reads (64 bytes).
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
};

// Savings (FrameParams.savings). Each one skips work that provably cannot change a single bit of the frame; with
// none set (`--effects all`) every object is evaluated at every step and every pass runs.
SHADE_CONST uint SAVE_CULL_OBJECTS = 1u;  // skip bricks and debris whose distance bound exceeds the nearest so far
SHADE_CONST uint SAVE_SKIP_BLOOM = 2u;    // no bloom passes when the bloom strength is 0
SHADE_CONST uint SAVE_ALL = 3u;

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

// Arena geometry in world units. The camera sits at (0, 0, 48) looking down -z.
SHADE_CONST float ARENA_HALF_WIDTH = 20.0f;   // inner faces of the side walls
SHADE_CONST float ARENA_CEILING_Y = 16.0f;    // inner face of the ceiling
SHADE_CONST float ARENA_FLOOR_Y = -14.5f;     // the glowing grid floor
SHADE_CONST float ARENA_HALF_DEPTH = 3.0f;    // debris is kept between z = -3 and z = +3
SHADE_CONST float BALL_RADIUS = 0.7f;
SHADE_CONST float BRICK_HALF_X = 1.7f;
SHADE_CONST float BRICK_HALF_Y = 0.6f;
SHADE_CONST float BRICK_HALF_Z = 0.8f;
SHADE_CONST float PADDLE_Y = -12.0f;
SHADE_CONST float PADDLE_HALF_WIDTH = 2.5f;
SHADE_CONST float PADDLE_HALF_HEIGHT = 0.4f;
SHADE_CONST float PADDLE_HALF_DEPTH = 0.8f;
SHADE_CONST float DEBRIS_HALF_SIZE = 0.3f;
SHADE_CONST float DEBRIS_BOUND_RADIUS = 0.5197f;  // > DEBRIS_HALF_SIZE * sqrt(3): the tumbled cube's circumsphere

SHADE_CONST uint MAX_BALLS = 12u;
SHADE_CONST uint BRICK_SLOTS = 80u;
SHADE_CONST uint MAX_DEBRIS = 8192u;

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

SHADE_END

#ifdef __cplusplus
namespace rad::shade {
// The scene storage buffer as the GPU declares it (binding 0): { FrameParams frame; SceneBall balls[12];
// Brick bricks[80]; }. Debris shapes live in a buffer of their own, sized by the frame's debris count.
struct SceneData {
  FrameParams frame;
  SceneBall balls[MAX_BALLS];
  Brick bricks[BRICK_SLOTS];
};
}  // namespace rad::shade
static_assert(offsetof(rad::shade::SceneData, balls) == 80 && offsetof(rad::shade::SceneData, bricks) == 80 + 12 * 32 &&
              sizeof(rad::shade::SceneData) == 80 + 12 * 32 + 80 * 16, "SceneData must match its std430 layout");
static_assert(sizeof(rad::shade::Particle) == 48, "Particle must match its std430 layout (48 bytes)");
static_assert(sizeof(rad::shade::Brick) == 16, "Brick must match its std430 layout (16 bytes)");
static_assert(sizeof(rad::shade::FrameParams) == 80 && offsetof(rad::shade::FrameParams, paddle) == 64,
              "FrameParams must match its std430 layout (80 bytes, paddle at 64)");
static_assert(sizeof(rad::shade::CullBounds) == 32, "CullBounds must match its std430 layout (32 bytes)");
static_assert(sizeof(rad::shade::SceneBall) == 32, "SceneBall must match its std430 layout (32 bytes)");
static_assert(sizeof(rad::shade::DebrisShape) == 48, "DebrisShape must match its std430 layout (48 bytes)");
static_assert(alignof(rad::shade::Particle) <= 16 && alignof(rad::shade::Brick) <= 16);
#endif

#endif
