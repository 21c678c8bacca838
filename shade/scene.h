// shade/scene.h — signed distance functions and the scene: the single definition of what the renderers see.
// Common C++/GLSL subset (see prelude.h).
//
// The scene is read only through the accessors that shade/contract.h declares and each host defines.
//
//   Primitives ....... the parts of each object's distance (boxes from nearest.h), the tumbled cube's frame
//   Scene ............ mapOpaque (everything that casts shadows), mapScene (plus the balls, which are lights)
//   Materials ........ ids carried with the distance of the nearest object
#ifndef RADIANCE_SHADE_SCENE_H
#define RADIANCE_SHADE_SCENE_H
#include "contract.h"
#include "shapes.h"
#include "debris.h"
#include "math.h"
#include "nearest.h"

SHADE_BEGIN

SHADE_CONST float BRICK_ROUNDING = 0.12f;
SHADE_CONST float PADDLE_ROUNDING = 0.2f;

// ---- Primitives --------------------------------------------------------------------------------------------------

// A cube tumbled about z by angle a and then about x by angle b (cosines and sines precomputed per particle), in the
// cube's own frame.
SHADE_FN vec3 tumbledPoint(vec3 p, DebrisShape s) {
  PRECISE vec3 q = p - vec3(s.center.x, s.center.y, s.center.z);
  PRECISE float x1 = q.x * s.rotation.x - q.y * s.rotation.y;
  PRECISE float y1 = q.x * s.rotation.y + q.y * s.rotation.x;
  PRECISE float y2 = y1 * s.rotation.z - q.z * s.rotation.w;
  PRECISE float z2 = y1 * s.rotation.w + q.z * s.rotation.z;
  return vec3(x1, y2, z2);
}

SHADE_FN BoxParts brickParts(Brick b, vec3 p) {
  return roundBoxParts(p - vec3(b.x, b.y, 0.0f), vec3(BRICK_HALF_X, BRICK_HALF_Y, BRICK_HALF_Z), BRICK_ROUNDING);
}

SHADE_FN BoxParts debrisParts(DebrisShape s, vec3 p) {
  return boxParts(tumbledPoint(p, s), vec3(s.center.w));
}

// ---- Scene -------------------------------------------------------------------------------------------------------

// The fixed arena (world.h): floor plane, side walls, ceiling and the dark back panel behind the bricks.
SHADE_FN SceneHit mapArena(vec3 p) {
  SceneHit h = makeHit(p.y - ARENA_FLOOR_Y, MAT_FLOOR, 0u);
  PRECISE float wallX = ARENA_HALF_WIDTH + WALL_HALF_THICKNESS;
  PRECISE float wallY = WALL_CENTRE_Y;
  PRECISE float ceilingY = ARENA_CEILING_Y + WALL_HALF_THICKNESS;
  PRECISE float backZ = -ARENA_HALF_DEPTH - BACK_HALF_THICKNESS;
  PRECISE vec3 wallHalf = vec3(WALL_HALF_THICKNESS, WALL_HALF_HEIGHT, ARENA_HALF_DEPTH);
  PRECISE vec3 ceilingHalf = vec3(ARENA_HALF_WIDTH + 2.0f * WALL_HALF_THICKNESS, WALL_HALF_THICKNESS, ARENA_HALF_DEPTH);
  BoxParts left = boxParts(p - vec3(-wallX, wallY, 0.0f), wallHalf);
  BoxParts right = boxParts(p - vec3(wallX, wallY, 0.0f), wallHalf);
  BoxParts ceiling = boxParts(p - vec3(0.0f, ceilingY, 0.0f), ceilingHalf);
  BoxParts back = boxParts(p - vec3(0.0f, wallY, backZ), vec3(ARENA_HALF_WIDTH, WALL_HALF_HEIGHT, BACK_HALF_THICKNESS));
  if (sparingExactOps()) {  // one material, one index: the nearest wall needs no tie rule, only the smallest key
    float key = min(min(boxKey(left), boxKey(right)), min(boxKey(ceiling), boxKey(back)));
    if (rootCanMatter(key, h.d, 0.0f)) {
      float walls = distanceOfKey(key, 0.0f);
      if (walls < h.d) {
        h = makeHit(walls, MAT_WALL, 0u);
      }
    }
    return h;
  }
  float walls = min(min(boxDistance(left), boxDistance(right)), min(boxDistance(ceiling), boxDistance(back)));
  if (walls < h.d) {
    h = makeHit(walls, MAT_WALL, 0u);
  }
  return h;
}

// A lower bound of the arena's distance (floor, walls, ceiling, back panel) without a root: the distances to the
// cavity's inner faces (each wall's distance is at least its inner face's wherever that is positive; the floor's is
// exact). Each box lies beyond its own face's plane, so the bound holds wherever it is positive, in front of the arena
// (z > 3) too; where it is negative it bounds nothing a caller can use.
SHADE_FN float cavityBound(vec3 p) {
  PRECISE float floorGap = p.y - ARENA_FLOOR_Y;
  PRECISE float ceilingGap = ARENA_CEILING_Y - p.y;
  PRECISE float wallGap = ARENA_HALF_WIDTH - abs(p.x);
  PRECISE float backGap = p.z + ARENA_HALF_DEPTH;
  return min(min(floorGap, ceilingGap), min(wallGap, backGap));
}

// A box's distance is at least its largest per-axis gap (half extents b, centred at the origin); a rounded box lies
// inside its box.
SHADE_FN float boxGap(vec3 p, vec3 b) {
  PRECISE vec3 q = abs(p) - b;
  return max(max(q.x, q.y), q.z);
}

// ---- Exact culling --------------------------------------------------------------------------------------------------
//
// A bound that never exceeds an object's distance decides whether evaluating the object can matter: when even the
// bound is farther than the nearest object so far, the object can be neither nearer nor tied, so skipping it leaves
// the minimum, the material and the index exactly as the full evaluation has them, bit for bit. The bounds need no
// square root (the full distances each take one, which strict mode computes in integer arithmetic). CULL_MARGIN
// covers the bounds' own rounding (a few ULPs at these magnitudes) many times over.
SHADE_CONST float CULL_MARGIN = 0.015625f;
SHADE_CONST float NO_CAP = 3.0e38f;  // mapOpaque's cap for callers that need the exact distance; "no bound" elsewhere

// Whether this frame culls is sceneCulling(), which each side defines: the CPU from the frame (cullingAllowed), the
// GPU as a specialization constant, so that the full-workload variant compiles without any culling code.

// A box's distance is at least its largest per-axis gap (boxGap); rounding only shrinks the box inside that.
SHADE_FN bool brickMayBeNearer(Brick b, vec3 p, float best) {
  float bound = boxGap(p - vec3(b.x, b.y, 0.0f), vec3(BRICK_HALF_X, BRICK_HALF_Y, BRICK_HALF_Z));
  return bound <= best + CULL_MARGIN;
}

// Groups (see CullBounds). A brick group's bound: the largest per-axis gap to the box of its centres grown by a brick's
// half extents, never more than any of its bricks' distances (NO_CAP when none is live).
SHADE_FN float brickBoxBound(vec4 lo, vec4 hi, vec3 p) {
  if (lo.w != 0.0f) {
    return NO_CAP;  // no live brick in the group
  }
  PRECISE float gapX = max(max(lo.x - p.x, p.x - hi.x), 0.0f) - BRICK_HALF_X;
  PRECISE float gapY = max(max(lo.y - p.y, p.y - hi.y), 0.0f) - BRICK_HALF_Y;
  PRECISE float gapZ = abs(p.z) - BRICK_HALF_Z;
  PRECISE float bound = max(max(gapX, gapY), gapZ);
  return bound;
}

SHADE_FN float brickGroupBound(uint group, vec3 p) {
  CullBounds g = sceneCullBounds(group);
  return brickBoxBound(g.lo, g.hi, p);
}

// A debris group's per-axis gaps from p to the box of its centres (zero inside).
SHADE_FN vec3 debrisGroupGaps(uint group, vec3 p) {
  CullBounds g = sceneCullBounds(BRICK_GROUPS + group);
  PRECISE float dx = max(max(g.lo.x - p.x, p.x - g.hi.x), 0.0f);
  PRECISE float dy = max(max(g.lo.y - p.y, p.y - g.hi.y), 0.0f);
  PRECISE float dz = max(max(g.lo.z - p.z, p.z - g.hi.z), 0.0f);
  return vec3(dx, dy, dz);
}

// Whether a cube whose centre lies `gaps` away per axis can be nearer than best: the distance to the centre less the
// circumradius, compared squared (no root).
SHADE_FN bool debrisGapsMayBeNearer(vec3 gaps, float best) {
  PRECISE float reach = best + DEBRIS_BOUND_RADIUS + CULL_MARGIN;
  if (reach < 0.0f) {
    return false;
  }
  PRECISE float distance2 = gaps.x * gaps.x + gaps.y * gaps.y + gaps.z * gaps.z;
  return distance2 <= reach * reach;
}

// The same gaps as a distance bound without a root: the largest gap less the circumradius.
SHADE_FN float debrisGapsBound(vec3 gaps) {
  PRECISE float bound = max(max(gaps.x, gaps.y), gaps.z) - DEBRIS_BOUND_RADIUS;
  return bound;
}

SHADE_FN vec3 debrisGaps(DebrisShape s, vec3 p) {
  return abs(vec3(p.x - s.center.x, p.y - s.center.y, p.z - s.center.z));
}

// A tumbled cube's distance is at least the distance to its centre less its circumradius.
SHADE_FN bool debrisMayBeNearer(DebrisShape s, vec3 p, float best) {
  return debrisGapsMayBeNearer(debrisGaps(s, p), best);
}

// One read bounds every debris (see GRID_FLOOR_BASE): when the nearest object so far is nearer than the floor, no
// debris can matter, the common case for a step in open air or near the bricks, walls and floor away from the piles.
// The grid must exist.
SHADE_FN float debrisFloor(vec3 p) {
  uint cell = gridCell(p.y, GRID_MIN_Y, GRID_H) * GRID_W + gridCell(p.x, GRID_MIN_X, GRID_W);
  return uintBitsToFloat(sceneGridWord(GRID_FLOOR_BASE + cell));
}

// The cells a step must visit: every debris whose centre lies outside the square of half side `reach` around p is
// farther than the nearest object so far. Used only when it visits no more entries (plus rows) than the group loop
// has iterations, so that no pixel ever runs more loop iterations than without the grid (lavapipe's loop budget).
// The grid must exist.
struct GridQuery {
  bool usable;
  uint cx0;
  uint cx1;
  uint cy0;
  uint rows;
};

SHADE_FN GridQuery queryDebrisGrid(vec3 p, float best, uint debrisCount) {
  GridQuery q;  // field by field: the common subset has no struct constructor both languages accept
  q.usable = false;
  q.cx0 = 0u;
  q.cx1 = 0u;
  q.cy0 = 0u;
  q.rows = 0u;
  PRECISE float reach = best + DEBRIS_BOUND_RADIUS + 2.0f * CULL_MARGIN;
  if (reach < 0.0f || reach > 4.0f * GRID_CELL) {
    return q;
  }
  q.cx0 = gridCell(p.x - reach, GRID_MIN_X, GRID_W);
  q.cx1 = gridCell(p.x + reach, GRID_MIN_X, GRID_W);
  q.cy0 = gridCell(p.y - reach, GRID_MIN_Y, GRID_H);
  uint cy1 = gridCell(p.y + reach, GRID_MIN_Y, GRID_H);
  q.rows = cy1 - q.cy0 + 1u;
  uint entries = 0u;
  for (uint r = 0u; r < q.rows; r++) {
    uint row = (q.cy0 + r) * GRID_W;
    entries += sceneGridWord(1u + row + q.cx1 + 1u) - sceneGridWord(1u + row + q.cx0);
  }
  q.usable = 2u * q.rows + entries <= debrisCount / 8u;
  return q;
}

// One candidate each; the nearest so far comes in and goes out, so ties keep the earlier object.
SHADE_FN SceneHit nearerBrick(SceneHit h, vec3 p, uint i) {
  Brick b = sceneBrick(i);
  if (b.hits != 0u && (!sceneCulling() || brickMayBeNearer(b, p, h.d))) {
    PRECISE float d = boxDistance(brickParts(b, p)) - BRICK_ROUNDING;
    if (d < h.d) {
      h = makeHit(d, MAT_BRICK, i);
    }
  }
  return h;
}

SHADE_FN SceneHit nearerDebrisShape(SceneHit h, vec3 p, DebrisShape s, uint i) {
  if (!sceneCulling() || debrisMayBeNearer(s, p, h.d)) {
    float d = boxDistance(debrisParts(s, p));
    if (d < h.d) {
      h = makeHit(d, MAT_DEBRIS, i);
    }
  }
  return h;
}

SHADE_FN SceneHit nearerDebris(SceneHit h, vec3 p, uint i) {
  return nearerDebrisShape(h, p, sceneDebris(i), i);
}

// Strict kernels' groups of eight (see groupNearest): a culled or gone object gets NO_KEY. Culling tests against the
// nearest before the group, which culls no more than the object-by-object fold would.
SHADE_FN float brickKey(vec3 p, uint i, float best) {
  Brick b = sceneBrick(i);
  if (b.hits == 0u || (sceneCulling() && !brickMayBeNearer(b, p, best))) {
    return NO_KEY;
  }
  return boxKey(brickParts(b, p));
}

SHADE_FN float debrisKey(vec3 p, uint i, float best) {
  DebrisShape s = sceneDebris(i);
  if (sceneCulling() && !debrisMayBeNearer(s, p, best)) {
    return NO_KEY;
  }
  return boxKey(debrisParts(s, p));
}

SHADE_FN SceneHit nearestBrickOfGroup(SceneHit h, vec3 p, uint first) {
  return groupNearest(h, brickKey(p, first, h.d), brickKey(p, first + 1u, h.d), brickKey(p, first + 2u, h.d), brickKey(p, first + 3u, h.d),
                      brickKey(p, first + 4u, h.d), brickKey(p, first + 5u, h.d), brickKey(p, first + 6u, h.d), brickKey(p, first + 7u, h.d),
                      BRICK_ROUNDING, MAT_BRICK, first);
}

SHADE_FN SceneHit nearestDebrisOfGroup(SceneHit h, vec3 p, uint first) {
  return groupNearest(h, debrisKey(p, first, h.d), debrisKey(p, first + 1u, h.d), debrisKey(p, first + 2u, h.d), debrisKey(p, first + 3u, h.d),
                      debrisKey(p, first + 4u, h.d), debrisKey(p, first + 5u, h.d), debrisKey(p, first + 6u, h.d), debrisKey(p, first + 7u, h.d),
                      0.0f, MAT_DEBRIS, first);
}

// The grid visits debris out of index order: a tie goes to the lower index, as the in-order loop would have it.
SHADE_FN SceneHit nearerDebrisAnyOrder(SceneHit h, vec3 p, uint i) {
  DebrisShape s = sceneDebris(i);
  if (debrisMayBeNearer(s, p, h.d)) {
    BoxParts parts = debrisParts(s, p);
    if (rootMayMatter(parts.outside2, h.d, 0.0f)) {  // r == 0: a skipped cube is strictly farther, never a tie
      float d = boxDistance(parts);
      if (d < h.d || (d == h.d && h.material == MAT_DEBRIS && i < h.index)) {
        h = makeHit(d, MAT_DEBRIS, i);
      }
    }
  }
  return h;
}

SHADE_FN SceneHit nearerBall(SceneHit h, vec3 p, uint i) {
  SceneBall b = sceneBall(i);
  vec3 v = ftz3(p - vec3(b.pos.x, b.pos.y, b.pos.z));
  PRECISE float k = dot3(v, v);
  if (rootMayMatter(k, h.d, b.pos.w)) {
    PRECISE float d = ssqrt(k) - b.pos.w;  // sdSphere, with the squared distance kept
    if (d < h.d) {
      h = makeHit(d, MAT_BALL, i);
    }
  }
  return h;
}

// Everything that blocks light: the arena, the paddle, the bricks and the debris, in that order.
//
// `cap`: with culling on, the caller needs the distance only below cap and gets min(distance, cap) (material
// MAT_NONE when cap is the nearer), so everything farther than cap is culled. NO_CAP asks for the distance itself.
//
// probeOpaque also returns two lower bounds of the distance at p, however far, from what it computes anyway: `arena`,
// the arena's own distance, and `clearance` (culling on only; 0 otherwise), every other object's, from the paddle's
// box, the bricks' group bounds and the debris grid's floor or the debris group bounds. Every such object is farther
// than it (up to the bounds' rounding, which CULL_MARGIN covers), whether evaluated or culled. The soft shadows use
// both to prove steps they need not evaluate (see march.h). `arenaAlone`: the arena's distance only (the hit is the
// arena's, uncapped), for a soft-shadow step that has proven every other object farther; through this one call, so
// that a kernel holds one copy of the arena's evaluation for both kinds of shadow step.
//
// The object loops take eight objects per iteration. Same objects, same order, same result; but Mesa's lavapipe
// stops every loop of a shader invocation once their iterations add up to 65535, so fewer, fatter iterations let
// far longer marches run to completion there. The full workload writes the eight out one by one: it evaluates every
// object of every group. With culling on, a group is entered only where its bound cannot rule it out, a few times a
// step, so there the eight go through a loop kept rolled: the same objects in the same order, in code a fraction of
// the size (docs/PERFORMANCE.md, "Rolled object groups": lavapipe 1.5x faster with the savings, the CPU reference
// unchanged), at the price of eight loop iterations per group entered.
struct OpaqueProbe {
  SceneHit hit;
  float arena;      // the arena's distance at p (where strict mode skipped the walls' root: the floor's, which they cannot undercut)
  float clearance;  // every other object's lower bound (culling on only)
};

SHADE_FN OpaqueProbe makeProbe(SceneHit hit, float arena, float clearance) {
  OpaqueProbe o;
  o.hit = hit;
  o.arena = arena;
  o.clearance = clearance;
  return o;
}

SHADE_FN OpaqueProbe probeOpaque(vec3 p, float cap, bool arenaAlone) {
  FrameParams f = sceneFrame();
  SceneHit h = mapArena(p);
  float arena = h.d;
  if (arenaAlone) {  // the caller has proven every other object farther than cap (march.h, softShadow)
    return makeProbe(h, arena, 0.0f);
  }
  PRECISE vec3 paddleP = p - vec3(f.paddle.x, f.paddle.y, 0.0f);
  vec3 paddleHalf = vec3(f.paddle.z, f.paddle.w, PADDLE_HALF_DEPTH);
  BoxParts paddleParts = roundBoxParts(paddleP, paddleHalf, PADDLE_ROUNDING);
  if (rootMayMatter(paddleParts.outside2, h.d, PADDLE_ROUNDING)) {
    PRECISE float paddle = boxDistance(paddleParts) - PADDLE_ROUNDING;  // sdRoundBox, with the parts kept
    if (paddle < h.d) {
      h = makeHit(paddle, MAT_PADDLE, 0u);
    }
  }
  bool cull = sceneCulling();
  float clearance = cull ? boxGap(paddleP, paddleHalf) : 0.0f;
  if (cull && cap < h.d) {
    h = makeHit(cap, MAT_NONE, 0u);
  }
  // One bound for all bricks first (FrameParams.bricksLo/Hi holds every group's box): a step far from the whole field
  // reads no group at all.
  uint brickEnd = BRICK_SLOTS;
  if (cull) {
    float allBricks = brickBoxBound(f.bricksLo, f.bricksHi, p);
    if (!(allBricks <= h.d + CULL_MARGIN)) {
      clearance = min(clearance, allBricks);
      brickEnd = 0u;
    }
  }
  for (uint i = 0u; i < brickEnd; i += 8u) {
    if (cull) {
      float bound = brickGroupBound(i / 8u, p);
      clearance = min(clearance, bound);
      if (!(bound <= h.d + CULL_MARGIN)) {
        continue;
      }
    }
    if (sparingExactOps()) {
      h = nearestBrickOfGroup(h, p, i);
      continue;
    }
    if (cull) {  // the savings: one object at a time (see above)
      SHADE_NO_UNROLL
      for (uint j = 0u; j < 8u; j++) {
        h = nearerBrick(h, p, i + j);
      }
      continue;
    }
    h = nearerBrick(h, p, i);
    h = nearerBrick(h, p, i + 1u);
    h = nearerBrick(h, p, i + 2u);
    h = nearerBrick(h, p, i + 3u);
    h = nearerBrick(h, p, i + 4u);
    h = nearerBrick(h, p, i + 5u);
    h = nearerBrick(h, p, i + 6u);
    h = nearerBrick(h, p, i + 7u);
  }
  if (cull && sceneGridWord(0u) != 0u) {  // the grid and its floors exist (every centre inside the field)
    float debrisBound = debrisFloor(p);
    clearance = min(clearance, debrisBound);
    if (debrisBound > h.d + CULL_MARGIN) {
      return makeProbe(h, arena, clearance);
    }
    GridQuery q = queryDebrisGrid(p, h.d, f.debrisCount);
    if (q.usable) {
      for (uint r = 0u; r < q.rows; r++) {
        uint row = (q.cy0 + r) * GRID_W;
        uint last = sceneGridWord(1u + row + q.cx1 + 1u);
        for (uint k = sceneGridWord(1u + row + q.cx0); k < last; k++) {
          h = nearerDebrisAnyOrder(h, p, sceneGridWord(GRID_INDEX_BASE + k));
        }
      }
      return makeProbe(h, arena, clearance);
    }
  }
  uint i = 0u;
  for (; i + 8u <= f.debrisCount; i += 8u) {
    if (cull) {
      vec3 gaps = debrisGroupGaps(i / 8u, p);
      clearance = min(clearance, debrisGapsBound(gaps));
      if (!debrisGapsMayBeNearer(gaps, h.d)) {
        continue;
      }
    }
    if (sparingExactOps()) {
      h = nearestDebrisOfGroup(h, p, i);
      continue;
    }
    if (cull) {  // the savings: one object at a time (see above)
      SHADE_NO_UNROLL
      for (uint j = 0u; j < 8u; j++) {
        h = nearerDebris(h, p, i + j);
      }
      continue;
    }
    h = nearerDebris(h, p, i);
    h = nearerDebris(h, p, i + 1u);
    h = nearerDebris(h, p, i + 2u);
    h = nearerDebris(h, p, i + 3u);
    h = nearerDebris(h, p, i + 4u);
    h = nearerDebris(h, p, i + 5u);
    h = nearerDebris(h, p, i + 6u);
    h = nearerDebris(h, p, i + 7u);
  }
  for (; i < f.debrisCount; i++) {
    DebrisShape s = sceneDebris(i);
    if (cull) {
      clearance = min(clearance, debrisGapsBound(debrisGaps(s, p)));
    }
    h = nearerDebrisShape(h, p, s, i);
  }
  return makeProbe(h, arena, clearance);
}

SHADE_FN SceneHit mapOpaque(vec3 p, float cap) {
  return probeOpaque(p, cap, false).hit;
}

// The whole scene: opaque objects plus the emissive balls, four per loop iteration.
SHADE_FN SceneHit mapScene(vec3 p) {
  FrameParams f = sceneFrame();
  SceneHit h = mapOpaque(p, NO_CAP);
  for (uint i = 0u; i < MAX_BALLS; i += 4u) {
    if (i < f.ballCount) {
      h = nearerBall(h, p, i);
    }
    if (i + 1u < f.ballCount) {
      h = nearerBall(h, p, i + 1u);
    }
    if (i + 2u < f.ballCount) {
      h = nearerBall(h, p, i + 2u);
    }
    if (i + 3u < f.ballCount) {
      h = nearerBall(h, p, i + 3u);
    }
  }
  return h;
}

SHADE_END

#endif
