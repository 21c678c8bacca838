// tests/glsl/shade_check.comp — compiles every shared shading header as GLSL, so the common C++/GLSL subset stays
// valid GLSL even where no GPU kernel exercises a function yet. Not shipped; CTest runs glslangValidator on it.
#version 450
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 8, local_size_y = 8) in;

#include "shade/contract.h"

layout(std430, binding = BINDING_SCENE) readonly buffer SceneBuffer {
  FrameParams frame;
  SceneBall balls[MAX_BALLS];
  Brick bricks[BRICK_SLOTS];
} scene;
layout(std430, binding = BINDING_SHAPES) readonly buffer ShapesBuffer { DebrisShape shapes[]; };
layout(std430, binding = BINDING_PARTICLES) buffer ParticleBuffer { Particle particles[]; };
layout(std430, binding = BINDING_HDR) buffer ImageBuffer { vec4 pixels[]; };
layout(std430, binding = BINDING_CULL) readonly buffer CullBuffer { CullBounds cullBounds[]; };
layout(std430, binding = BINDING_GRID) readonly buffer GridBuffer { uint grid[]; };

// The accessors shade/contract.h declares (the test reads its own small set of buffers).
FrameParams sceneFrame() { return scene.frame; }
SceneBall sceneBall(uint i) { return scene.balls[i]; }
Brick sceneBrick(uint i) { return scene.bricks[i]; }
DebrisShape sceneDebris(uint i) { return shapes[i]; }
CullBounds sceneCullBounds(uint g) { return cullBounds[g]; }
uint sceneGridWord(uint i) { return grid[i]; }
bool sceneCulling() { return cullingAllowed(scene.frame); }
vec3 postInput(int x, int y) { return pixels[y * int(scene.frame.width) + x].xyz; }
bool profileStageEnd(uint stage, uint sceneEvals) { return stage + sceneEvals == 0u; }
float sdiv(float a, float b) { return a / b; }
float ssqrt(float x) { return sqrt(x); }
bool sparingExactOps() { return false; }  // native sqrt: no monotonicity to rely on

#include "shade/debris.h"
#include "shade/exact.h"
#include "shade/post.h"
#include "shade/shading.h"
float ftz(float x) { return flushBelowTiny(x); }  // math.h's prototype; defined once math.h is in, as the kernels do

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
  pixels[id.y * scene.frame.width + id.x] = vec4(c + s.center.xyz, float(packDisplay(levels) + r.steps));
  uvec4 d = packDiagnostics(r.depth, r.material, r.rays, r.steps, r.evals);
  particles[id.y].pos.w = float(diagMaterial(d) + diagRays(d) + channelOf(d.x, 1u));
}
