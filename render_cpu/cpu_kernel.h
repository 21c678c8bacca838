// render_cpu/cpu_kernel.h — the shared shading code compiled for the CPU. Internal to render_cpu/.
//
// The shared headers read the scene through the accessors shade/contract.h declares. Here they read a thread-local
// binding that each rendering task sets before it evaluates pixels, so several frames could render at once without
// sharing mutable state. The accessors also count the work they see (shade::COUNT_*), always: the counts are what
// a GPU profile's counting variant must reproduce exactly, and counting costs the reference little.
#pragma once
#include <atomic>
#include <cstdint>

#include "frame/frame.h"
#include "shade/contract.h"

namespace rad::shade {

// A thread's counted work: since its pixel's last stage ended, and per stage since the tally was cleared.
struct WorkTally {
  std::uint64_t pending[PROFILE_COUNTERS];
  std::uint64_t stages[PROFILE_STAGES][PROFILE_COUNTERS];
};
inline thread_local WorkTally tlWork;

// A frame's counted work, summed over the threads that rendered it.
struct WorkTotals {
  std::atomic<std::uint64_t> stages[PROFILE_STAGES][PROFILE_COUNTERS] = {};
  void add(const WorkTally& t) {
    for (uint s = 0; s < PROFILE_STAGES; ++s) {
      for (uint c = 0; c < PROFILE_COUNTERS; ++c) stages[s][c].fetch_add(t.stages[s][c], std::memory_order_relaxed);
    }
  }
};

struct CpuBinding {
  const SceneData* scene = nullptr;
  const DebrisShape* debris = nullptr;
  const CullBounds* cull = nullptr;
  const uint* grid = nullptr;
  const vec3* post = nullptr;  // input image of the current post-processing pass
  int postWidth = 0;
  WorkTotals* work = nullptr;  // where the shading pass's tasks add the work they counted
};
inline thread_local CpuBinding tlBinding;

// What the scene passes read: the packed frame. What a post-processing pass reads: one image of `width` columns.
inline CpuBinding sceneBinding(const frame::PackedScene& scene, WorkTotals* work = nullptr) {
  return {&scene.data, scene.debris.data(), scene.cull.data(), scene.grid.data(), nullptr, 0, work};
}
inline CpuBinding postBinding(const vec3* image, int width) {
  return {nullptr, nullptr, nullptr, nullptr, image, width, nullptr};
}

inline void count(uint counter, bool counted) { tlWork.pending[counter] += counted ? 1u : 0u; }

inline FrameParams sceneFrame() { return tlBinding.scene->frame; }
inline SceneBall sceneBall(uint i) {
  count(COUNT_BALLS, true);
  return tlBinding.scene->balls[i];
}
inline Brick sceneBrick(uint i) {
  const Brick b = tlBinding.scene->bricks[i];
  count(COUNT_BRICKS, b.hits != 0u);
  return b;
}
inline DebrisShape sceneDebris(uint i) {
  count(COUNT_DEBRIS, true);
  return tlBinding.debris[i];
}
inline CullBounds sceneCullBounds(uint g) {
  count(COUNT_CULL_GROUPS, true);
  return tlBinding.cull[g];
}
inline uint sceneGridWord(uint i) {
  count(COUNT_GRID_WORDS, true);
  return tlBinding.grid[i];
}
inline bool sceneCulling() { return cullingAllowed(tlBinding.scene->frame); }
inline vec3 postInput(int x, int y) { return tlBinding.post[y * tlBinding.postWidth + x]; }
// The CPU never truncates: it books the stage's work and renders on.
inline bool profileStageEnd(uint stage, uint sceneEvals) {
  WorkTally& t = tlWork;
  t.pending[COUNT_RAYS] = sceneEvals > 0u ? 1u : 0u;
  t.pending[COUNT_SCENE_EVALS] = sceneEvals;
  for (uint c = 0; c < PROFILE_COUNTERS; ++c) {
    t.stages[stage][c] += t.pending[c];
    t.pending[c] = 0;
  }
  return false;
}

}  // namespace rad::shade

#include "shade/post.h"
#include "shade/shading.h"
