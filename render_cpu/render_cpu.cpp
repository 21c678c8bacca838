// render_cpu/render_cpu.cpp — tiles, passes and the Renderer implementation of the CPU reference.
//
// A frame is four pure passes over images, each a parallel loop over 8x8 tiles: shade every pixel; bloom downsample
// (half resolution); horizontal and vertical blur; composite + tone map. No pass reads what another task of the same
// pass writes, so the result cannot depend on scheduling.
#include "render_cpu.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cfenv>
#include <chrono>
#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#include "base/text.h"
#include "cpu_kernel.h"

namespace rad::render_cpu {
namespace {

using shade::vec3;
constexpr int kTile = 8;

void clearFloatFlags() {
  std::feclearexcept(FE_ALL_EXCEPT);
#if defined(__x86_64__) || defined(__i386__)
  _mm_setcsr(_mm_getcsr() & ~0x3Fu);
#endif
}

unsigned readFloatFlags() {
  unsigned f = 0;
  if (std::fetestexcept(FE_INVALID)) f |= kInvalid;
  if (std::fetestexcept(FE_DIVBYZERO)) f |= kDivideByZero;
  if (std::fetestexcept(FE_OVERFLOW)) f |= kOverflow;
  if (std::fetestexcept(FE_UNDERFLOW)) f |= kUnderflow;
#if defined(__x86_64__) || defined(__i386__)
  if (_mm_getcsr() & 0x2u) f |= kDenormalOperand;
#endif
  return f;
}

// Runs fn(x, y) for every pixel of a w x h image, tile by tile, with `binding` set on whichever thread runs a tile.
// Each task starts its thread's work tally from zero (probes between frames count too) and adds it to the
// binding's totals at the end: integer sums, so the order cannot matter.
template <typename Fn>
void forEachPixel(int w, int h, const shade::CpuBinding& binding, std::atomic<unsigned>& flags, Fn&& fn) {
  const int tilesX = (w + kTile - 1) / kTile;
  const int tilesY = (h + kTile - 1) / kTile;
  tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY), [&](const tbb::blocked_range<int>& range) {
    shade::tlBinding = binding;
    shade::tlWork = {};
    clearFloatFlags();
    for (int tile = range.begin(); tile != range.end(); ++tile) {
      const int x0 = (tile % tilesX) * kTile;
      const int y0 = (tile / tilesX) * kTile;
      for (int y = y0; y < std::min(y0 + kTile, h); ++y) {
        for (int x = x0; x < std::min(x0 + kTile, w); ++x) fn(x, y);
      }
    }
    flags.fetch_or(readFloatFlags(), std::memory_order_relaxed);
    if (binding.work != nullptr) binding.work->add(shade::tlWork);
  });
}

using Clock = std::chrono::steady_clock;

double msBetween(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

// The counts of a frame's shading pass as its profile (the CPU does not time stages).
frame::Profile countedProfile(const shade::WorkTotals& work) {
  frame::Profile p;
  for (shade::uint s = 0; s < shade::PROFILE_STAGES; ++s) {
    for (shade::uint c = 0; c < shade::PROFILE_COUNTERS; ++c) p.work[s][c] = work.stages[s][c].load();
  }
  return p;
}

CpuFrame renderInArena(const frame::PackedScene& scene, const frame::RenderOptions& options) {
  const auto start = Clock::now();
  const int w = static_cast<int>(scene.data.frame.width);
  const int h = static_cast<int>(scene.data.frame.height);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  CpuFrame out;
  frame::Frame& f = out.frame;
  f.tick = scene.data.frame.frameIndex;
  f.width = scene.data.frame.width;
  f.height = scene.data.frame.height;
  f.counts = scene.counts;
  f.maxSteps = scene.data.frame.maxSteps;
  if (options.diagnostics) {
    f.depth.resize(n);
    f.material.resize(n);
    f.steps.resize(n);
  }
  std::vector<vec3> hdr(n);
  std::atomic<unsigned> flags{0};
  std::atomic<std::uint64_t> rays{0}, evals{0};
  shade::WorkTotals work;
  const shade::CpuBinding binding = shade::sceneBinding(scene, &work);
  auto passMs = [&f, last = start](frame::Pass pass) mutable {
    const auto now = Clock::now();
    f.passMs[static_cast<std::size_t>(pass)] = msBetween(last, now);
    last = now;
  };

  // Pass 1: shade. Counts are summed per pixel into atomics: integer sums, so the order cannot matter.
  forEachPixel(w, h, binding, flags, [&](int x, int y) {
    const shade::PixelResult r = shade::shadePixel(static_cast<shade::uint>(x), static_cast<shade::uint>(y));
    const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
    hdr[i] = r.hdr;
    rays.fetch_add(r.rays, std::memory_order_relaxed);
    evals.fetch_add(r.evals, std::memory_order_relaxed);
    if (options.diagnostics) {
      f.depth[i] = r.depth;
      f.material[i] = static_cast<std::uint8_t>(r.material);
      f.steps[i] = static_cast<std::uint16_t>(r.steps);
    }
  });
  passMs(frame::Pass::Render);
  if (options.profile) f.profile = countedProfile(work);

  // Passes 2-4: bloom at half resolution, then composite into the HDR image.
  const float strength = scene.data.frame.bloomStrength;
  if (shade::bloomPassesNeeded(scene.data.frame)) {
    const int hw = static_cast<int>(shade::halfSize(static_cast<shade::uint>(w)));
    const int hh = static_cast<int>(shade::halfSize(static_cast<shade::uint>(h)));
    std::vector<vec3> down(static_cast<std::size_t>(hw * hh)), blurX(down.size()), blurY(down.size());
    auto at = [](int x, int y, int width) { return static_cast<std::size_t>(y * width + x); };
    forEachPixel(hw, hh, shade::postBinding(hdr.data(), w), flags,
                 [&](int x, int y) { down[at(x, y, hw)] = shade::bloomDownsample(x, y, w, h); });
    passMs(frame::Pass::BloomDown);
    forEachPixel(hw, hh, shade::postBinding(down.data(), hw), flags,
                 [&](int x, int y) { blurX[at(x, y, hw)] = shade::bloomBlur(x, y, hw, hh, 1, 0); });
    passMs(frame::Pass::BlurX);
    forEachPixel(hw, hh, shade::postBinding(blurX.data(), hw), flags,
                 [&](int x, int y) { blurY[at(x, y, hw)] = shade::bloomBlur(x, y, hw, hh, 0, 1); });
    passMs(frame::Pass::BlurY);
    forEachPixel(w, h, shade::postBinding(blurY.data(), hw), flags, [&](int x, int y) {
      vec3& c = hdr[at(x, y, w)];
      c = shade::bloomComposite(c, shade::bloomUpsample(x, y, hw, hh), strength);
    });
  }

  f.hdr.resize(n * 3);
  f.display.resize(n * 3);
  forEachPixel(w, h, shade::CpuBinding{}, flags, [&](int x, int y) {
    const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
    const vec3 c = hdr[i];
    const glm::uvec3 d = shade::displayLevels(c);
    f.hdr[3 * i] = c.x;
    f.hdr[3 * i + 1] = c.y;
    f.hdr[3 * i + 2] = c.z;
    f.display[3 * i] = static_cast<std::uint8_t>(d.x);
    f.display[3 * i + 1] = static_cast<std::uint8_t>(d.y);
    f.display[3 * i + 2] = static_cast<std::uint8_t>(d.z);
  });
  passMs(frame::Pass::Composite);
  f.rays = rays.load();
  f.evals = evals.load();
  out.floatFlags = flags.load();
  const auto end = Clock::now();
  f.milliseconds = msBetween(start, end);
  f.startedMs = std::chrono::duration<double, std::milli>(start.time_since_epoch()).count();
  f.finishedMs = std::chrono::duration<double, std::milli>(end.time_since_epoch()).count();
  return out;
}

int threadCount(const frame::RenderOptions& options) {
  return options.threads == 0 ? tbb::info::default_concurrency() : static_cast<int>(options.threads);
}

class CpuRenderer final : public frame::Renderer {
 public:
  // The thread count of the latest render (every core until one ran), so that result files name what ran.
  std::string name() const override {
    return fmt::format("cpu reference (oneTBB, {})", counted(threads_, "thread"));
  }
  bool timesOnGpu() const override { return false; }

  Status renderFrames(frame::FrameSource& frames, const frame::RenderOptions& options,
                      const frame::FrameSink& sink) override {
    if (auto s = frame::checkOptions(options); !s) return s;
    threads_ = threadCount(options);
    for (;;) {
      auto advanced = frames.advance(nullptr);
      if (!advanced) return advanced.error();
      if (*advanced == frame::Advance::End) return success();
      const frame::PackedScene scene = frame::packScene(frames.state(), frames.settings(), options);
      if (auto s = sink(renderScene(scene, options).frame); !s) return s;
    }
  }

 private:
  int threads_ = tbb::info::default_concurrency();
};

}  // namespace

CpuFrame renderScene(const frame::PackedScene& scene, const frame::RenderOptions& options) {
  const int threads = threadCount(options);
  // More threads than cores is allowed (the determinism tests ask for 8 on 2-core machines): lift TBB's worker limit
  // for the duration, or the arena would silently run with fewer.
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(std::max(threads, tbb::info::default_concurrency())));
  tbb::task_arena arena(threads);
  return arena.execute([&] { return renderInArena(scene, options); });
}

std::unique_ptr<frame::Renderer> makeCpuRenderer() { return std::make_unique<CpuRenderer>(); }

PixelProbe probeRay(const frame::PackedScene& scene, const float origin[3], const float direction[3], unsigned maxSteps) {
  shade::tlBinding = shade::sceneBinding(scene);
  const vec3 ro(origin[0], origin[1], origin[2]);
  const vec3 rd(direction[0], direction[1], direction[2]);
  const shade::PrimaryResult primary = shade::tracePrimary(ro, rd, maxSteps, scene.data.frame.hitEpsilon);
  const shade::MarchResult& m = primary.march;
  PixelProbe p;
  p.hit = m.hit;
  p.t = m.t;
  p.steps = m.steps;
  p.material = m.hit ? m.nearest.material : shade::MAT_NONE;
  const vec3 end = ro + rd * m.t;
  p.position[0] = end.x;
  p.position[1] = end.y;
  p.position[2] = end.z;
  if (m.hit) {
    p.normal[0] = primary.normal.x;
    p.normal[1] = primary.normal.y;
    p.normal[2] = primary.normal.z;
  }
  return p;
}

float sceneDistance(const frame::PackedScene& scene, const float point[3]) {
  shade::tlBinding = shade::sceneBinding(scene);
  return shade::mapScene(vec3(point[0], point[1], point[2])).d;
}

BoundsProbe probeBounds(const frame::PackedScene& scene, const float point[3], float cap) {
  shade::tlBinding = shade::sceneBinding(scene);
  const vec3 p(point[0], point[1], point[2]);
  const shade::FrameParams& f = scene.data.frame;
  BoundsProbe b;
  b.arena = shade::mapArena(p).d;
  const shade::OpaqueProbe o = shade::probeOpaque(p, cap, false);
  b.probeArena = o.arena;
  b.probeObjects = o.clearance;
  b.capped = o.hit.d;
  b.cavity = shade::cavityBound(p);
  // Every object, none culled, each by its own distance.
  const vec3 paddleHalf(f.paddle.z, f.paddle.w, shade::PADDLE_HALF_DEPTH);
  const shade::BoxParts paddle = shade::roundBoxParts(p - vec3(f.paddle.x, f.paddle.y, 0.0f), paddleHalf, shade::PADDLE_ROUNDING);
  b.objects = shade::boxDistance(paddle) - shade::PADDLE_ROUNDING;
  for (const shade::Brick& brick : scene.data.bricks) {
    if (brick.hits != 0u) b.objects = std::min(b.objects, shade::boxDistance(shade::brickParts(brick, p)) - shade::BRICK_ROUNDING);
  }
  for (const shade::DebrisShape& d : scene.debris) b.objects = std::min(b.objects, shade::boxDistance(shade::debrisParts(d, p)));
  return b;
}

bool shadowSettledAt(const frame::PackedScene& scene, const float origin[3], const float direction[3], float t, float res) {
  shade::tlBinding = shade::sceneBinding(scene);
  const vec3 ro(origin[0], origin[1], origin[2]), rd(direction[0], direction[1], direction[2]);
  return shade::shadowSettled(ro + rd * t, rd, shade::shadowCap(res, t) + shade::CULL_MARGIN, res);
}

float shadowCapAt(float res, float t) { return shade::shadowCap(res, t); }

PixelProbe probePixel(const frame::PackedScene& scene, unsigned x, unsigned y) {
  shade::tlBinding = shade::sceneBinding(scene);
  const vec3 rd = shade::cameraRay(shade::pixelUv(x, y, scene.data.frame));
  const float origin[3] = {0.0f, 0.0f, shade::CAMERA_Z};
  const float direction[3] = {rd.x, rd.y, rd.z};
  return probeRay(scene, origin, direction, scene.data.frame.maxSteps);
}

}  // namespace rad::render_cpu
