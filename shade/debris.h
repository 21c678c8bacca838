// shade/debris.h — the debris update, one source for the CPU sim and the GPU physics kernel.
//
// Only +, -, *, min/max and comparisons appear here, so IEEE-754 round-to-nearest gives the same bits on every
// conformant device. The order of operations is part of the sim's semantics (docs/RULES.md, "The game"); changing it changes every hash
// and needs a new sim-semantics version (sim/sim.h, kSimSemanticsVersion).
//
// Denormals: no shader on our devices can choose its float32 denormal mode, so this code never lets one arise. Every
// stored value is either exactly 0 or at least 2^-64 in magnitude (flushTiny below). Sums and differences of such
// values are 0 or at least 2^-87, and products with the constants here stay far above 2^-126, so no intermediate is
// ever subnormal either.
#ifndef RADIANCE_SHADE_DEBRIS_H
#define RADIANCE_SHADE_DEBRIS_H
#include "world.h"
#include "math.h"

SHADE_BEGIN

SHADE_CONST float DEBRIS_GRAVITY = 0.015f;
SHADE_CONST float DEBRIS_DRAG = 0.98f;
SHADE_CONST float DEBRIS_WALL_X = 19.5f;
SHADE_CONST float DEBRIS_WALL_RESTITUTION = 0.6f;
SHADE_CONST float DEBRIS_FLOOR_RESTITUTION = 0.4f;
SHADE_CONST float DEBRIS_FLOOR_FRICTION = 0.8f;
SHADE_CONST float DEBRIS_TINY = 5.421010862427522e-20f;  // 2^-64: values below this become exactly 0

SHADE_FN float flushTiny(float x) {
  return (x < DEBRIS_TINY && x > -DEBRIS_TINY) ? 0.0f : x;
}

// One tick of one particle. paddleX is the paddle's centre after this tick's paddle move.
SHADE_FN Particle stepDebris(Particle p, float paddleX) {
  if (p.pos.w < 0.5f) {
    return p;
  }
  PRECISE vec4 pos = p.pos;
  PRECISE vec4 vel = p.vel;
  PRECISE float rotation = p.color.w;

  // Explicit Euler, dt = 1 tick, in exactly this order (docs/RULES.md, "The game").
  vel.y = vel.y - DEBRIS_GRAVITY;
  pos.x = pos.x + vel.x;
  pos.y = pos.y + vel.y;
  pos.z = pos.z + vel.z;
  rotation = rotation + vel.w;
  vel = vel * DEBRIS_DRAG;

  // Side walls.
  if (pos.x > DEBRIS_WALL_X) {
    pos.x = DEBRIS_WALL_X;
    vel.x = vel.x * -DEBRIS_WALL_RESTITUTION;
  }
  if (pos.x < -DEBRIS_WALL_X) {
    pos.x = -DEBRIS_WALL_X;
    vel.x = vel.x * -DEBRIS_WALL_RESTITUTION;
  }
  // Floor: inelastic bounce plus friction on the horizontal velocity.
  if (pos.y < ARENA_FLOOR_Y) {
    pos.y = ARENA_FLOOR_Y;
    vel.y = -vel.y * DEBRIS_FLOOR_RESTITUTION;
    vel.x = vel.x * DEBRIS_FLOOR_FRICTION;
  }
  // The further walls: ceiling, and the glass planes in front of and behind the brick field.
  const float ceilingY = ARENA_CEILING_Y - DEBRIS_HALF_SIZE;
  if (pos.y > ceilingY) {
    pos.y = ceilingY;
    vel.y = vel.y * -DEBRIS_WALL_RESTITUTION;
  }
  const float depthZ = ARENA_HALF_DEPTH - DEBRIS_HALF_SIZE;
  if (pos.z > depthZ) {
    pos.z = depthZ;
    vel.z = vel.z * -DEBRIS_WALL_RESTITUTION;
  }
  if (pos.z < -depthZ) {
    pos.z = -depthZ;
    vel.z = vel.z * -DEBRIS_WALL_RESTITUTION;
  }
  // The paddle: a falling particle inside the paddle's box (grown by the particle's half size) lands on its top.
  const float reachX = PADDLE_HALF_WIDTH + DEBRIS_HALF_SIZE;
  const float paddleTop = PADDLE_Y + PADDLE_HALF_HEIGHT + DEBRIS_HALF_SIZE;
  const float paddleBottom = PADDLE_Y - PADDLE_HALF_HEIGHT - DEBRIS_HALF_SIZE;
  PRECISE float dx = pos.x - paddleX;
  if (vel.y < 0.0f && dx < reachX && dx > -reachX && pos.y < paddleTop && pos.y > paddleBottom) {
    pos.y = paddleTop;
    vel.y = vel.y * -DEBRIS_WALL_RESTITUTION;
  }

  Particle q;
  q.pos = vec4(flushTiny(pos.x), flushTiny(pos.y), flushTiny(pos.z), p.pos.w);
  q.vel = vec4(flushTiny(vel.x), flushTiny(vel.y), flushTiny(vel.z), flushTiny(vel.w));
  q.color = vec4(p.color.x, p.color.y, p.color.z, flushTiny(rotation));
  return q;
}

SHADE_END

#endif
