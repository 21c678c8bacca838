// shade/world.h — the game world's plain data shared by the sim, the GPU physics kernel and the renderers: debris
// particles and bricks as stored (std430, byte for byte the sim's canonical state), and the arena's fixed geometry.
// Nothing here knows about frames or kernels (those are shade/contract.h), so the sim includes only this.
#ifndef RADIANCE_SHADE_WORLD_H
#define RADIANCE_SHADE_WORLD_H
#include "prelude.h"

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

// Arena geometry in world units. The camera sits at (0, 0, 48) looking down -z.
SHADE_CONST float ARENA_HALF_WIDTH = 20.0f;   // inner faces of the side walls
SHADE_CONST float ARENA_CEILING_Y = 16.0f;    // inner face of the ceiling
SHADE_CONST float ARENA_FLOOR_Y = -14.5f;     // the glowing grid floor
SHADE_CONST float ARENA_HALF_DEPTH = 3.0f;    // debris is kept between z = -3 and z = +3
// The walls are boxes of half thickness WALL_HALF_THICKNESS standing on the floor and reaching ARENA_HALF_DEPTH
// forward; the back panel is BACK_HALF_THICKNESS thick behind the field (shade/scene.h, mapArena).
SHADE_CONST float WALL_HALF_THICKNESS = 0.6f;
SHADE_CONST float WALL_CENTRE_Y = 1.35f;
SHADE_CONST float WALL_HALF_HEIGHT = 15.85f;  // from the floor (-14.5) to the ceiling's top (17.2)
SHADE_CONST float BACK_HALF_THICKNESS = 0.4f;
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

// The box around the arena's walls, ceiling and back panel (frame::packScene grows it into FrameParams.opaqueLo/Hi).
SHADE_FN vec3 arenaWallsLo() {
  return vec3(-ARENA_HALF_WIDTH - 2.0f * WALL_HALF_THICKNESS, WALL_CENTRE_Y - WALL_HALF_HEIGHT,
              -ARENA_HALF_DEPTH - 2.0f * BACK_HALF_THICKNESS);
}

SHADE_FN vec3 arenaWallsHi() {
  return vec3(ARENA_HALF_WIDTH + 2.0f * WALL_HALF_THICKNESS, WALL_CENTRE_Y + WALL_HALF_HEIGHT, ARENA_HALF_DEPTH);
}

SHADE_END

#ifdef __cplusplus
static_assert(sizeof(rad::shade::Particle) == 48, "Particle must match its std430 layout (48 bytes)");
static_assert(sizeof(rad::shade::Brick) == 16, "Brick must match its std430 layout (16 bytes)");
static_assert(alignof(rad::shade::Particle) <= 16 && alignof(rad::shade::Brick) <= 16);
#endif

#endif
