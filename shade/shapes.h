// shade/shapes.h — a debris particle as the renderer draws it: the GPU's shapes kernel and the host's scene packing
// both turn particles into DebrisShape entries with this one function. Common C++/GLSL subset (see prelude.h).
#ifndef RADIANCE_SHADE_SHAPES_H
#define RADIANCE_SHADE_SHAPES_H
#include "contract.h"
#include "math.h"

SHADE_BEGIN

// A particle as the renderer draws it: tumbling about z by its rotation angle and about x by 0.7 of it.
SHADE_FN DebrisShape shapeOfParticle(Particle p) {
  SinCos a = sinCos(p.color.w);
  SinCos b = sinCos(p.color.w * 0.7f);
  DebrisShape s;
  s.center = vec4(p.pos.x, p.pos.y, p.pos.z, DEBRIS_HALF_SIZE);
  s.rotation = vec4(a.c, a.s, b.c, b.s);
  s.colour = vec4(p.color.x, p.color.y, p.color.z, 1.0f);
  return s;
}

SHADE_END

#endif
