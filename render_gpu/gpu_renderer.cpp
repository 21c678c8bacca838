// render_gpu/gpu_renderer.cpp — the Vulkan implementation of replay::Renderer.
//
//   Kernels .......... the embedded SPIR-V (strict and fast variants of each kernel), pipelines, descriptors
//   Submission ....... one command buffer, a fence and timestamp queries; every submission is waited on
//   Physics .......... per tick: the CPU sim steps, the physics kernel steps the same debris on the GPU, spawned
//                      particles are appended, and the GPU's debris is hashed against the CPU's
//   Frame ............ shapes, the render kernel in bands (no submission long enough for a watchdog), bloom and
//                      composite, read back into a replay::Frame
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>

#include "gpu_context.h"
#include "shaders/kernels.h"
#include "shade/layout.h"

namespace rad::render_gpu {
namespace {

using replay::Accuracy;

enum Kernel { kPhysics, kShapes, kRender, kBloomDown, kBlurX, kBlurY, kComposite, kKernelCount };
constexpr int kBindings = 8;
constexpr double kBandTargetMs = 100.0;  // aim for submissions far below any driver watchdog (typically 2 s)
constexpr std::uint64_t kFenceTimeoutNs = 120ull * 1000 * 1000 * 1000;
constexpr std::uint32_t kMaxQueries = 512;
constexpr std::uint64_t BRICK_LOOP_ITERATIONS = shade::BRICK_SLOTS / 8;  // mapOpaque takes eight bricks a turn

struct Push {
  std::uint32_t width, height, halfWidth, halfHeight, rowOffset, count;
  float paddleX, strength;
};
static_assert(sizeof(Push) == 32);

struct SpirvModule {
  const std::uint32_t* words;
  std::size_t bytes;
};

SpirvModule spirvFor(Kernel k, Accuracy a) {
  const bool strict = a == Accuracy::Strict;
  switch (k) {
    case kPhysics: return strict ? SpirvModule{kSpvPhysicsStrict, sizeof kSpvPhysicsStrict} : SpirvModule{kSpvPhysicsFast, sizeof kSpvPhysicsFast};
    case kShapes: return strict ? SpirvModule{kSpvShapesStrict, sizeof kSpvShapesStrict} : SpirvModule{kSpvShapesFast, sizeof kSpvShapesFast};
    case kRender: return strict ? SpirvModule{kSpvRenderStrict, sizeof kSpvRenderStrict} : SpirvModule{kSpvRenderFast, sizeof kSpvRenderFast};
    case kBloomDown: return strict ? SpirvModule{kSpvBloomDownStrict, sizeof kSpvBloomDownStrict} : SpirvModule{kSpvBloomDownFast, sizeof kSpvBloomDownFast};
    case kBlurX: return strict ? SpirvModule{kSpvBloomBlurXStrict, sizeof kSpvBloomBlurXStrict} : SpirvModule{kSpvBloomBlurXFast, sizeof kSpvBloomBlurXFast};
    case kBlurY: return strict ? SpirvModule{kSpvBloomBlurYStrict, sizeof kSpvBloomBlurYStrict} : SpirvModule{kSpvBloomBlurYFast, sizeof kSpvBloomBlurYFast};
    case kComposite: return strict ? SpirvModule{kSpvCompositeStrict, sizeof kSpvCompositeStrict} : SpirvModule{kSpvCompositeFast, sizeof kSpvCompositeFast};
    default: return {nullptr, 0};
  }
}

std::uint32_t groups(std::uint32_t n, std::uint32_t size) { return (n + size - 1) / size; }

class VulkanRenderer final : public GpuRenderer {
 public:
  explicit VulkanRenderer(std::unique_ptr<GpuContext> ctx, GpuOptions options)
      : ctx_(std::move(ctx)), options_(std::move(options)) {}
  ~VulkanRenderer() override { destroy(); }

  const DeviceInfo& device() const override { return ctx_->info; }
  std::uint32_t validationMessages() const override { return ctx_->validationMessages.load(); }
  std::uint64_t physicsTicksVerified() const override { return physicsTicks_; }
  std::string name() const override { return fmt::format("gpu: {} ({}, Vulkan {})", ctx_->info.name, ctx_->info.driverName.empty() ? ctx_->info.type : ctx_->info.driverName, ctx_->info.apiVersion); }

  Status init() {
    VkDescriptorSetLayoutBinding b[kBindings]{};
    for (int i = 0; i < kBindings; ++i) {
      b[i].binding = static_cast<std::uint32_t>(i);
      b[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      b[i].descriptorCount = 1;
      b[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo dl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    dl.bindingCount = kBindings;
    dl.pBindings = b;
    VK_CHECK(vkCreateDescriptorSetLayout(dev(), &dl, nullptr, &setLayout_));
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(Push)};
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.setLayoutCount = 1;
    pl.pSetLayouts = &setLayout_;
    pl.pushConstantRangeCount = 1;
    pl.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(dev(), &pl, nullptr, &pipelineLayout_));
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindings};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.maxSets = 1;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &ps;
    VK_CHECK(vkCreateDescriptorPool(dev(), &dp, nullptr, &pool_));
    VkDescriptorSetAllocateInfo da{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    da.descriptorPool = pool_;
    da.descriptorSetCount = 1;
    da.pSetLayouts = &setLayout_;
    VK_CHECK(vkAllocateDescriptorSets(dev(), &da, &set_));
    VkCommandPoolCreateInfo cp{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cp.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cp.queueFamilyIndex = ctx_->queueFamily;
    VK_CHECK(vkCreateCommandPool(dev(), &cp, nullptr, &commandPool_));
    VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ca.commandPool = commandPool_;
    ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ca.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(dev(), &ca, &cmd_));
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(dev(), &fi, nullptr, &fence_));
    VkQueryPoolCreateInfo qp{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qp.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qp.queryCount = kMaxQueries;
    VK_CHECK(vkCreateQueryPool(dev(), &qp, nullptr, &queries_));
    // The scene and the particle buffers never change size; the image buffers follow the frame size.
    auto scene = ctx_->createBuffer(sizeof(shade::SceneData));
    if (!scene) return scene.error();
    buffers_[0] = *scene;
    auto shapes = ctx_->createBuffer(sizeof(shade::DebrisShape) * shade::MAX_DEBRIS);
    if (!shapes) return shapes.error();
    buffers_[1] = *shapes;
    auto particles = ctx_->createBuffer(sizeof(shade::Particle) * shade::MAX_DEBRIS);
    if (!particles) return particles.error();
    buffers_[2] = *particles;
    return success();
  }

  Status render(const replay::Trace& trace, const replay::FrameSet& frames, const replay::RenderOptions& options,
                const replay::FrameSink& sink) override {
    if (auto s = replay::checkOptions(options); !s) return s;
    if (auto s = ensurePipelines(options.accuracy); !s) return s;
    mode_ = options.accuracy == Accuracy::Strict ? 0 : 1;
    if (auto s = ensureImages(options.width, options.height); !s) return s;
    if (frames.ticks.empty()) return success();
    auto start = replay::stateAt(trace, frames.ticks.front());
    if (!start) return start.error();
    sim::State state = std::move(*start);
    uploadParticles(state.debris, 0);
    for (std::uint32_t tick : frames.ticks) {
      while (state.game.tick < tick) {
        if (auto s = stepTick(state, trace.inputs[state.game.tick]); !s) return s;
      }
      auto frame = renderFrame(state, replay::renderSettingsAt(trace, tick), options);
      if (!frame) return frame.error();
      if (auto s = sink(*frame); !s) return s;
    }
    return success();
  }

 private:
  VkDevice dev() const { return ctx_->device; }

  // ---- Kernels -----------------------------------------------------------------------------------------------------

  Status ensurePipelines(Accuracy a) {
    const int m = a == Accuracy::Strict ? 0 : 1;
    if (pipelines_[m][0] != VK_NULL_HANDLE) return success();
    for (int k = 0; k < kKernelCount; ++k) {
      const SpirvModule spv = spirvFor(static_cast<Kernel>(k), a);
      VkShaderModuleCreateInfo si{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
      si.codeSize = spv.bytes;
      si.pCode = spv.words;
      VkShaderModule module = VK_NULL_HANDLE;
      VK_CHECK(vkCreateShaderModule(dev(), &si, nullptr, &module));
      // The composite kernel has two variants: with bloom (specialization constant 0 = true) and without.
      const int variants = k == kComposite ? 2 : 1;
      for (int v = 0; v < variants; ++v) {
        const VkBool32 bloom = v == 0 ? VK_TRUE : VK_FALSE;
        VkSpecializationMapEntry entry{0, 0, sizeof(VkBool32)};
        VkSpecializationInfo spec{1, &entry, sizeof bloom, &bloom};
        VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        ci.stage.module = module;
        ci.stage.pName = "main";
        ci.stage.pSpecializationInfo = &spec;
        ci.layout = pipelineLayout_;
        VkPipeline& target = v == 0 ? pipelines_[m][k] : compositeNoBloom_[m];
        const VkResult r = vkCreateComputePipelines(dev(), VK_NULL_HANDLE, 1, &ci, nullptr, &target);
        if (r != VK_SUCCESS) {
          vkDestroyShaderModule(dev(), module, nullptr);
          return vkError(r, "vkCreateComputePipelines");
        }
      }
      vkDestroyShaderModule(dev(), module, nullptr);
    }
    return success();
  }

  Status ensureImages(std::uint32_t w, std::uint32_t h) {
    if (w == width_ && h == height_) return success();
    const VkDeviceSize pixels = VkDeviceSize{w} * h;
    const VkDeviceSize half = VkDeviceSize{shade::halfSize(w)} * shade::halfSize(h);
    if (pixels * 16 > ctx_->limits.maxStorageBufferRange || groups(w, 8) > ctx_->limits.maxComputeWorkGroupCount[0] ||
        groups(h, 8) > ctx_->limits.maxComputeWorkGroupCount[1]) {
      return badInput(fmt::format("{}x{} exceeds what {} can address in one storage buffer or dispatch", w, h, ctx_->info.name));
    }
    vkDeviceWaitIdle(dev());
    for (int i = 3; i < kBindings; ++i) ctx_->destroyBuffer(buffers_[i]);
    const VkDeviceSize sizes[kBindings] = {0, 0, 0, pixels * 16, pixels * 16, half * 16, half * 16, pixels * 4};
    for (int i = 3; i < kBindings; ++i) {
      auto b = ctx_->createBuffer(sizes[i]);
      if (!b) return b.error();
      buffers_[i] = *b;
    }
    VkDescriptorBufferInfo infos[kBindings];
    VkWriteDescriptorSet writes[kBindings];
    for (int i = 0; i < kBindings; ++i) {
      infos[i] = {buffers_[i].buffer, 0, VK_WHOLE_SIZE};
      writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      writes[i].dstSet = set_;
      writes[i].dstBinding = static_cast<std::uint32_t>(i);
      writes[i].descriptorCount = 1;
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(dev(), kBindings, writes, 0, nullptr);
    width_ = w;
    height_ = h;
    return success();
  }

  // ---- Submission --------------------------------------------------------------------------------------------------

  void barrier() {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0,
                         nullptr, 0, nullptr);
  }

  void dispatch(VkPipeline pipeline, const Push& push, std::uint32_t gx, std::uint32_t gy) {
    vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipelineLayout_, 0, 1, &set_, 0, nullptr);
    vkCmdPushConstants(cmd_, pipelineLayout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd_, gx, gy, 1);
  }

  // Records with `record`, submits, waits; returns the GPU milliseconds between the submission's two timestamps.
  template <typename Fn>
  Result<double> submit(Fn&& record) {
    VK_CHECK(vkResetCommandBuffer(cmd_, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
    vkCmdResetQueryPool(cmd_, queries_, 0, 2);
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 0);
    record();
    VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    toHost.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0,
                         nullptr, 0, nullptr);
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, 1);
    VK_CHECK(vkEndCommandBuffer(cmd_));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd_;
    VK_CHECK(vkQueueSubmit(ctx_->queue, 1, &si, fence_));
    const VkResult waited = vkWaitForFences(dev(), 1, &fence_, VK_TRUE, kFenceTimeoutNs);
    if (waited == VK_TIMEOUT) return environmentError("the GPU did not finish a submission within 120 s");
    VK_CHECK(waited);
    VK_CHECK(vkResetFences(dev(), 1, &fence_));
    std::uint64_t stamps[2] = {0, 0};
    VK_CHECK(vkGetQueryPoolResults(dev(), queries_, 0, 2, sizeof stamps, stamps, sizeof(std::uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    return static_cast<double>(stamps[1] - stamps[0]) * ctx_->info.timestampPeriodNs / 1.0e6;
  }

  // ---- Physics -----------------------------------------------------------------------------------------------------

  void uploadParticles(const std::vector<sim::Particle>& debris, std::size_t from) {
    auto* gpu = static_cast<sim::Particle*>(buffers_[2].mapped);
    std::memcpy(gpu + from, debris.data() + from, (debris.size() - from) * sizeof(sim::Particle));
    gpuParticles_ = static_cast<std::uint32_t>(debris.size());
  }

  // One tick: the CPU sim steps everything; the GPU steps the surviving debris with the shared kernel; the particles
  // the tick spawned are appended; then the GPU's debris must hash like the CPU's.
  Status stepTick(sim::State& state, sim::Input input) {
    const sim::TickReport report = sim::step(state, input);
    if (report.debrisKept > 0) {
      Push push{0, 0, 0, 0, 0, report.debrisKept, report.debrisPaddleX, 0.0f};
      auto ms = submit([&] { dispatch(pipelines_[mode_][kPhysics], push, groups(report.debrisKept, 64), 1); });
      if (!ms) return ms.error();
    }
    uploadParticles(state.debris, report.debrisKept);
    if (options_.verifyPhysics) {
      const auto* gpu = static_cast<const sim::Particle*>(buffers_[2].mapped);
      const std::uint64_t gpuHash = sim::hashDebris({gpu, state.debris.size()});
      const std::uint64_t cpuHash = sim::hashDebris(state.debris);
      if (gpuHash != cpuHash) {
        return checkFailed(fmt::format("GPU physics diverged from the CPU sim at tick {}: debris hash {:#018x} on {}, "
                                       "{:#018x} on the CPU", state.game.tick, gpuHash, ctx_->info.name, cpuHash));
      }
      ++physicsTicks_;
    }
    return success();
  }

  // ---- Frame -------------------------------------------------------------------------------------------------------

  // Mesa's lavapipe ends every loop of a shader invocation once their iterations add up to 65535 (gallivm's
  // LP_MAX_TGSI_LOOP_ITERATIONS), silently. Warn when a frame's worst pixel could need more.
  void warnAboutLoopCap(const shade::FrameParams& f) {
    if (warnedLoopCap_ || ctx_->info.driverName.find("llvmpipe") == std::string::npos) return;
    const std::uint64_t evals = std::uint64_t{f.maxSteps} + 4 + std::uint64_t{1 + f.lightCount} * f.shadowSteps;
    const std::uint64_t perEval = 1 + BRICK_LOOP_ITERATIONS + f.debrisCount / 8 + 7 + 3;
    const std::uint64_t worst = evals * perEval;
    if (worst <= 65535) return;
    warnedLoopCap_ = true;
    std::fprintf(stderr, "radiance: warning: lavapipe stops shader loops after 65535 iterations per pixel; this frame "
                 "may need up to %llu (%u steps, %u shadow steps, %u debris): some pixels can be cut short and differ "
                 "from the CPU reference. Real GPUs have no such limit.\n",
                 static_cast<unsigned long long>(worst), f.maxSteps, f.shadowSteps, f.debrisCount);
  }

  Result<replay::Frame> renderFrame(const sim::State& state, const replay::RenderSettings& settings,
                                    const replay::RenderOptions& options) {
    const replay::PackedScene scene = replay::packScene(state, settings, options);
    warnAboutLoopCap(scene.data.frame);
    std::memcpy(buffers_[0].mapped, &scene.data, sizeof scene.data);
    const std::uint32_t w = options.width, h = options.height;
    const std::uint32_t hw = shade::halfSize(w), hh = shade::halfSize(h);
    const float strength = scene.data.frame.bloomStrength;
    Push push{w, h, hw, hh, 0, gpuParticles_, 0.0f, strength};
    double gpuMs = 0.0;

    // Debris shapes from the GPU's own particles (the physics kernel's output), then the render kernel in bands.
    auto shaped = submit([&] { if (gpuParticles_ > 0) dispatch(pipelines_[mode_][kShapes], push, groups(gpuParticles_, 64), 1); });
    if (!shaped) return shaped.error();
    gpuMs += *shaped;
    for (std::uint32_t row = 0; row < h;) {
      const std::uint32_t rows = std::min(bandRows_, h - row);
      push.rowOffset = row;
      auto band = submit([&] { dispatch(pipelines_[mode_][kRender], push, groups(w, 8), groups(rows, 8)); });
      if (!band) return band.error();
      gpuMs += *band;
      row += rows;
      // Keep each submission well inside a watchdog: shrink bands of heavy frames, grow bands of light ones.
      if (*band > kBandTargetMs && bandRows_ > 8) bandRows_ = std::max(8u, bandRows_ / 2);
      else if (*band < kBandTargetMs / 4 && bandRows_ < 4096) bandRows_ *= 2;
    }
    push.rowOffset = 0;
    auto post = submit([&] {
      if (strength > 0.0f) {
        dispatch(pipelines_[mode_][kBloomDown], push, groups(hw, 8), groups(hh, 8));
        barrier();
        dispatch(pipelines_[mode_][kBlurX], push, groups(hw, 8), groups(hh, 8));
        barrier();
        dispatch(pipelines_[mode_][kBlurY], push, groups(hw, 8), groups(hh, 8));
        barrier();
      }
      dispatch(strength > 0.0f ? pipelines_[mode_][kComposite] : compositeNoBloom_[mode_], push, groups(w, 8), groups(h, 8));
    });
    if (!post) return post.error();
    gpuMs += *post;
    return readBack(scene, options, gpuMs);
  }

  replay::Frame readBack(const replay::PackedScene& scene, const replay::RenderOptions& options, double gpuMs) {
    const std::size_t n = std::size_t{width_} * height_;
    replay::Frame f;
    f.tick = scene.data.frame.frameIndex;
    f.width = width_;
    f.height = height_;
    f.counts = scene.counts;
    f.maxSteps = scene.data.frame.maxSteps;
    f.milliseconds = gpuMs;
    f.hdr.resize(n * 3);
    f.display.resize(n * 3);
    const auto* hdr = static_cast<const float*>(buffers_[3].mapped);
    const auto* diag = static_cast<const std::uint32_t*>(buffers_[4].mapped);
    const auto* display = static_cast<const std::uint32_t*>(buffers_[7].mapped);
    if (options.diagnostics) {
      f.depth.resize(n);
      f.material.resize(n);
      f.steps.resize(n);
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        f.hdr[3 * i + c] = hdr[4 * i + c];
        f.display[3 * i + c] = static_cast<std::uint8_t>(display[i] >> (8 * c));
      }
      const std::uint32_t* d = diag + 4 * i;
      f.rays += d[1] >> 8u;
      f.evals += d[3];
      if (options.diagnostics) {
        std::memcpy(&f.depth[i], &d[0], sizeof(float));
        f.material[i] = static_cast<std::uint8_t>(d[1] & 0xffu);
        f.steps[i] = static_cast<std::uint16_t>(d[2]);
      }
    }
    return f;
  }

  void destroy() {
    if (ctx_ == nullptr || dev() == VK_NULL_HANDLE) return;
    vkDeviceWaitIdle(dev());
    for (auto& modePipelines : pipelines_) {
      for (VkPipeline p : modePipelines) if (p != VK_NULL_HANDLE) vkDestroyPipeline(dev(), p, nullptr);
    }
    for (VkPipeline p : compositeNoBloom_) if (p != VK_NULL_HANDLE) vkDestroyPipeline(dev(), p, nullptr);
    for (Buffer& b : buffers_) ctx_->destroyBuffer(b);
    if (queries_ != VK_NULL_HANDLE) vkDestroyQueryPool(dev(), queries_, nullptr);
    if (fence_ != VK_NULL_HANDLE) vkDestroyFence(dev(), fence_, nullptr);
    if (commandPool_ != VK_NULL_HANDLE) vkDestroyCommandPool(dev(), commandPool_, nullptr);
    if (pool_ != VK_NULL_HANDLE) vkDestroyDescriptorPool(dev(), pool_, nullptr);
    if (pipelineLayout_ != VK_NULL_HANDLE) vkDestroyPipelineLayout(dev(), pipelineLayout_, nullptr);
    if (setLayout_ != VK_NULL_HANDLE) vkDestroyDescriptorSetLayout(dev(), setLayout_, nullptr);
  }

  std::unique_ptr<GpuContext> ctx_;
  GpuOptions options_;
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout pipelineLayout_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkQueryPool queries_ = VK_NULL_HANDLE;
  VkPipeline pipelines_[2][kKernelCount] = {};
  VkPipeline compositeNoBloom_[2] = {};
  std::array<Buffer, kBindings> buffers_{};
  std::uint32_t width_ = 0, height_ = 0;
  std::uint32_t bandRows_ = 64;
  std::uint32_t gpuParticles_ = 0;
  std::uint64_t physicsTicks_ = 0;
  int mode_ = 0;
  bool warnedLoopCap_ = false;
};

}  // namespace

Result<std::unique_ptr<GpuRenderer>> makeGpuRenderer(const GpuOptions& options) {
  auto ctx = GpuContext::create(options.device);
  if (!ctx) return ctx.error();
  auto renderer = std::make_unique<VulkanRenderer>(std::move(*ctx), options);
  if (auto s = renderer->init(); !s) return s.error();
  return std::unique_ptr<GpuRenderer>(std::move(renderer));
}

}  // namespace rad::render_gpu
