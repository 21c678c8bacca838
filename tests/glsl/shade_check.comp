// tests/glsl/shade_check.comp — compiles every shared shading header as GLSL, so the common C++/GLSL subset stays
// valid GLSL even where no GPU kernel exercises a function yet. Not shipped; CTest runs glslangValidator on it.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;

#include "shade/layout.h"

layout(std430, binding = 0) readonly buffer SceneBuffer {
  FrameParams frame;
  SceneBall balls[MAX_BALLS];
  Brick bricks[BRICK_SLOTS];
} scene;
layout(std430, binding = 1) readonly buffer DebrisBuffer { DebrisShape debris[]; };
layout(std430, binding = 2) buffer ParticleBuffer { Particle particles[]; };
layout(std430, binding = 3) buffer ImageBuffer { vec4 pixels[]; };
layout(std430, binding = 4) readonly buffer CullBuffer { CullBounds cullBounds[]; };
layout(std430, binding = 5) readonly buffer GridBuffer { uint grid[]; };

FrameParams sceneFrame() { return scene.frame; }
SceneBall sceneBall(uint i) { return scene.balls[i]; }
Brick sceneBrick(uint i) { return scene.bricks[i]; }
DebrisShape sceneDebris(uint i) { return debris[i]; }
CullBounds sceneCullBounds(uint g) { return cullBounds[g]; }
uint sceneGridWord(uint i) { return grid[i]; }
bool sceneCulling() { return (scene.frame.savings & SAVE_CULL_OBJECTS) != 0u; }
vec3 postInput(int x, int y) { return pixels[y * int(scene.frame.width) + x].xyz; }
float sdiv(float a, float b) { return a / b; }
float ssqrt(float x) { return sqrt(x); }

#include "shade/debris.h"
#include "shade/exact.h"
#include "shade/post.h"
#include "shade/shading.h"

void main() {
  uvec2 id = gl_GlobalInvocationID.xy;
  if (id.x >= scene.frame.width || id.y >= scene.frame.height) {
    return;
  }
  PixelResult r = shadePixel(id.x, id.y);
  int x = int(id.x);
  int y = int(id.y);
  vec3 c = bloomComposite(r.hdr, bloomUpsample(x, y, 4, 4), scene.frame.bloomStrength);
  c = c + bloomBlur(x, y, 4, 4, 1, 0) + bloomDownsample(x, y, 8, 8);
  uvec3 levels = displayLevels(c);
  particles[id.x] = stepDebris(particles[id.x], scene.frame.paddle.x);
  DebrisShape s = shapeOfParticle(particles[id.x]);
  c.x = c.x + exactDiv(c.y, 3.0f) + exactSqrt(c.z);
  pixels[id.y * scene.frame.width + id.x] = vec4(c + s.center.xyz, float(levels.x + r.steps));
}
