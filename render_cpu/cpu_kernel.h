// render_cpu/cpu_kernel.h — the shared shading code compiled for the CPU. Internal to render_cpu/.
//
// The shared headers read the scene through the accessors shade/contract.h declares. Here they read a thread-local
// binding that each rendering task sets before it evaluates pixels, so several frames could render at once without
// sharing mutable state.
#pragma once
#include "frame/frame.h"
#include "shade/contract.h"

namespace rad::shade {

struct CpuBinding {
  const SceneData* scene = nullptr;
  const DebrisShape* debris = nullptr;
  const CullBounds* cull = nullptr;
  const uint* grid = nullptr;
  const vec3* post = nullptr;  // input image of the current post-processing pass
  int postWidth = 0;
};
inline thread_local CpuBinding tlBinding;

// What the scene passes read: the packed frame. What a post-processing pass reads: one image of `width` columns.
inline CpuBinding sceneBinding(const frame::PackedScene& scene) {
  return {&scene.data, scene.debris.data(), scene.cull.data(), scene.grid.data(), nullptr, 0};
}
inline CpuBinding postBinding(const vec3* image, int width) { return {nullptr, nullptr, nullptr, nullptr, image, width}; }

inline FrameParams sceneFrame() { return tlBinding.scene->frame; }
inline SceneBall sceneBall(uint i) { return tlBinding.scene->balls[i]; }
inline Brick sceneBrick(uint i) { return tlBinding.scene->bricks[i]; }
inline DebrisShape sceneDebris(uint i) { return tlBinding.debris[i]; }
inline CullBounds sceneCullBounds(uint g) { return tlBinding.cull[g]; }
inline uint sceneGridWord(uint i) { return tlBinding.grid[i]; }
inline bool sceneCulling() { return cullingAllowed(tlBinding.scene->frame); }
inline vec3 postInput(int x, int y) { return tlBinding.post[y * tlBinding.postWidth + x]; }

}  // namespace rad::shade

#include "shade/post.h"
#include "shade/shading.h"
