// render_gpu/gpu_renderer.cpp — the Vulkan implementation of frame::Renderer.
//
//   Kernels .......... the embedded SPIR-V (strict and fast variants of each kernel), pipelines, descriptors
//   Frame slots ...... frames in flight: each slot owns its scene buffer, output images, readback buffer, command
//                      buffers, fence and timestamp queries; GPU-only data (particles, shapes, bloom) is shared
//   Recording ........ per frame: the ticks since the previous frame (the CPU sim steps, the physics kernel steps the
//                      same debris on the GPU, spawned particles are appended), debris shapes, the render kernel in
//                      bands (no submission long enough for a watchdog), bloom and composite
//   Profiles ......... `render --profile`: before the real render, the render kernel again, truncated after each
//                      stage (a few times each), and once counting its work (specialization constants of the
//                      same kernel)
//   Completion ....... the oldest slot's fence: timestamps (per command buffer and per pass), the GPU physics check,
//                      read back, the profile, the sink
//
// The CPU records frame N+1 while the GPU renders frame N, so the GPU never waits for the sim. Every command buffer
// starts with one full compute/transfer barrier: the queue runs the frames strictly in order, and the shared buffers
// need no more than that.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <map>

#include "base/check.h"
#include "gpu_context.h"
#include "shaders/kernels.h"
#include "shade/contract.h"

namespace rad::render_gpu {
namespace {

using frame::Accuracy;

enum Kernel { kPhysics, kShapes, kRender, kBloomDown, kBlurX, kBlurY, kComposite, kKernelCount };
// A kernel's pipeline variant: its specialization constants (radiance.comp). The defaults are the kernels as they
// render frames; render without culling is the full reference workload, composite without bloom serves strength 0
// with the saving allowed, and the truncated and counting render kernels serve profiles only.
struct Variant {
  bool bloom = true;                             // constant_id 0 (composite)
  bool culling = true;                           // constant_id 1 (render)
  std::uint32_t stopAfter = shade::STAGE_HALOS;  // constant_id 2 (render): truncated after this stage
  bool countWork = false;                        // constant_id 3 (render): counts its work per stage
  // Not a constant: the pipeline keeps the driver's statistics of its code (profiles, where the device offers them).
  bool captureStatistics = false;
  std::uint32_t key() const {
    return std::uint32_t{bloom} | std::uint32_t{culling} << 1 | std::uint32_t{countWork} << 2 |
           std::uint32_t{captureStatistics} << 3 | stopAfter << 4;
  }
};
// The specialization data of a Variant and the renderer's workgroup, in constant_id order.
struct SpecData {
  VkBool32 bloom, culling;
  std::uint32_t stopAfter;
  VkBool32 countWork;
  std::uint32_t workgroupWidth, workgroupHeight;  // constant_id 4 and 5 (the render kernel's local size)
};
constexpr int kBindings = static_cast<int>(shade::BINDING_COUNT);
constexpr double kBandTargetMs = 100.0;  // aim for submissions far below any driver watchdog (typically 2 s)
constexpr std::uint64_t kFenceTimeoutNs = 120ull * 1000 * 1000 * 1000;
constexpr std::uint64_t BRICK_LOOP_ITERATIONS = shade::BRICK_SLOTS / 8;  // mapOpaque takes eight bricks a turn

using Push = shade::KernelPush;
Push physicsPush(std::uint32_t particles, float paddleX) { return {0, particles, paddleX, 0}; }
Push shapesPush(std::uint32_t particles) { return {0, particles, 0.0f, 0}; }
Push bandPush(std::uint32_t rowOffset, std::uint32_t rows) { return {rowOffset, rows, 0.0f, 0}; }
constexpr Push kPostPush{0, 0, 0.0f, 0};  // the post kernels cover the whole frame in one dispatch

struct FrameSize {
  std::uint32_t width, height;
  VkDeviceSize pixels() const { return VkDeviceSize{width} * height; }
};

struct SpirvModule {
  const std::uint32_t* words;
  std::size_t bytes;
};

// Every strict kernel and both physics variants declare RoundingModeRTE 32; a module may not declare it on a device
// without shaderRoundingModeRTEFloat32. Strict mode refuses such a device (strictModeAllowed), while fast mode runs
// there with PhysicsFastNoRte: its physics stays safe because the CPU sim confirms every GPU physics tick (a
// difference stops the render with exit status 1), so refusing GPU physics or fast mode outright buys nothing.
SpirvModule spirvFor(Kernel k, Accuracy a, bool rte) {
  const bool strict = a == Accuracy::Strict;
  switch (k) {
    case kPhysics:
      if (strict) return SpirvModule{kSpvPhysicsStrict, sizeof kSpvPhysicsStrict};
      return rte ? SpirvModule{kSpvPhysicsFast, sizeof kSpvPhysicsFast} : SpirvModule{kSpvPhysicsFastNoRte, sizeof kSpvPhysicsFastNoRte};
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

// ---- Frame slots ---------------------------------------------------------------------------------------------------

// The bindings of shade/contract.h, as indices of a slot's and the shared buffer arrays.
enum Binding : int {
  kSceneBuffer = shade::BINDING_SCENE,
  kShapesBuffer = shade::BINDING_SHAPES,
  kParticlesBuffer = shade::BINDING_PARTICLES,
  kHdrBuffer = shade::BINDING_HDR,
  kDiagBuffer = shade::BINDING_DIAG,
  kBloomABuffer = shade::BINDING_BLOOM_A,
  kBloomBBuffer = shade::BINDING_BLOOM_B,
  kDisplayBuffer = shade::BINDING_DISPLAY,
  kCullBuffer = shade::BINDING_CULL,
  kGridBuffer = shade::BINDING_GRID,
  kProfileBuffer = shade::BINDING_PROFILE,
};
bool perSlot(int binding) {
  return binding == kSceneBuffer || binding == kHdrBuffer || binding == kDiagBuffer || binding == kDisplayBuffer ||
         binding == kCullBuffer || binding == kGridBuffer || binding == kProfileBuffer;
}

// Two frames in flight on a real GPU. A CPU device (lavapipe) gets one: its "GPU" is the cores the recording thread
// runs on, and a second frame in flight only adds contention (measured on 2 cores: 478 ms a frame against 319).
constexpr std::uint32_t kFramesInFlight = 2;
constexpr std::uint32_t kMaxBands = (frame::kMaxHeight + 7) / 8;  // bands are whole 8-row tiles
// The render kernel's runs in a frame: the real one, and in a profile one counting and repeats of one truncated
// after each stage (the last stage's is the whole kernel), each stage after a warm-up dispatch (recordProfile).
constexpr std::uint32_t renderRuns(std::uint32_t repeats) { return 2 + repeats * shade::PROFILE_STAGES; }
constexpr std::uint32_t kMaxRenderRuns = renderRuns(limits::kMaxProfileRepeats);
constexpr std::uint32_t kMaxWarmUps = shade::PROFILE_STAGES;
// physics+shapes, bands, a profile's warm-ups, post
constexpr std::uint32_t kMaxCommandBuffers = 2 + kMaxRenderRuns * kMaxBands + kMaxWarmUps;
// A start and an end per command buffer, plus the end of the ticks (physics | shapes) and of each post pass (the
// post command buffer's own end comes after the readback copies).
constexpr std::uint32_t kExtraStamps = 5;
constexpr std::uint32_t kMaxQueries = 2 * kMaxCommandBuffers + kExtraStamps;
constexpr VkDeviceSize kProfileBytes = sizeof(std::uint32_t) * shade::PROFILE_WORDS;
constexpr VkDeviceSize kParticleBytes = sizeof(sim::Particle);
constexpr VkDeviceSize kMaxUpdateBytes = 65536 / kParticleBytes * kParticleBytes;  // vkCmdUpdateBuffer's limit

// Where the readback buffer keeps each image, for `pixels` pixels.
struct ReadbackLayout {
  VkDeviceSize hdr, diag, display, debris, size;
  explicit ReadbackLayout(VkDeviceSize pixels)
      : hdr(0), diag(pixels * 16), display(pixels * 32), debris(pixels * 36),
        size(pixels * 36 + kParticleBytes * shade::MAX_DEBRIS) {}
};

// Two timestamp queries: when a piece of recorded work started and when it had finished.
struct Span {
  std::uint32_t from = 0, to = 0;
};
using Spans = std::vector<Span>;

// A profile's truncated renders: the stage they stop after, and each repeat's bands.
struct TruncatedRun {
  std::uint32_t stage = 0;
  std::vector<Spans> repeats;
};

// What a submitted frame will be once its fence signals.
struct PendingFrame {
  frame::Frame frame;                 // tick, size, counts and budget; images filled at completion
  std::uint32_t debris = 0;            // particles after the frame's ticks
  std::uint64_t expectedDebrisHash = 0;
  std::uint32_t ticks = 0;             // ticks the GPU physics stepped for this frame
  Spans commands;                      // the frame's own command buffers (a profile's extra renders excluded)
  std::array<Spans, frame::kPassCount> passes;  // per frame::Pass (render: one span per band)
  std::vector<TruncatedRun> truncated;  // a profile's truncated renders
  bool images = false, displayOnly = false, diagnostics = false, checkPhysics = false, profiled = false;
  VkPipeline renderKernel = VK_NULL_HANDLE;  // the pipeline that rendered the frame (a profile reports its statistics)
  Spans& pass(frame::Pass p) { return passes[static_cast<std::size_t>(p)]; }
};

struct Slot {
  std::array<Buffer, kBindings> own{};  // the per-slot bindings (scene, hdr, diag, display, cull, grid, profile)
  Buffer readback;
  VkDescriptorSet set = VK_NULL_HANDLE;
  std::vector<VkCommandBuffer> cmds;
  std::uint32_t used = 0;
  VkFence fence = VK_NULL_HANDLE;
  VkQueryPool queries = VK_NULL_HANDLE;
  std::uint32_t queriesUsed = 0, queryBudget = 0;  // written, and reset for this frame
  bool pending = false;
  PendingFrame what;
};

// A command buffer being recorded, and the query of its start timestamp.
struct Commands {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  std::uint32_t start = 0;
};

class VulkanRenderer final : public GpuRenderer {
 public:
  explicit VulkanRenderer(std::unique_ptr<GpuContext> ctx, GpuOptions options)
      : ctx_(std::move(ctx)), options_(std::move(options)) {}
  ~VulkanRenderer() override { destroy(); }

  const DeviceInfo& device() const override { return ctx_->info; }
  std::uint32_t validationMessages() const override { return ctx_->validation.messages.load(); }
  std::uint64_t physicsTicksVerified() const override { return physicsTicks_; }
  bool timesOnGpu() const override { return true; }
  std::string name() const override {
    const Workgroup& wg = options_.workgroup;
    return fmt::format("gpu: {} ({}, Vulkan {}){}", ctx_->info.name, ctx_->info.driverName.empty() ? ctx_->info.type : ctx_->info.driverName,
                       ctx_->info.apiVersion, wg == Workgroup{} ? std::string() : fmt::format(", workgroup {}x{}", wg.width, wg.height));
  }

  Status init() {
    if (auto s = initLayouts(); !s) return s;
    return initFrameResources();
  }

  // The render kernel of fast mode (and of strict mode where `withStrict`), with and without the savings, compiled
  // with the driver's statistics and never run: what compileRenderKernels reports.
  Result<std::vector<CompiledKernel>> compileRenderKernels(bool withStrict) {
    std::vector<CompiledKernel> out;
    for (const Accuracy accuracy : {Accuracy::Fast, Accuracy::Strict}) {
      if (accuracy == Accuracy::Strict && !withStrict) continue;
      accuracy_ = accuracy;
      for (const bool fullWorkload : {false, true}) {
        Variant v;
        v.culling = !fullWorkload;
        v.captureStatistics = true;
        auto p = pipeline(kRender, v);
        if (!p) return p.error();
        auto statistics = kernelStatistics(*p);
        if (!statistics) return statistics.error();
        out.push_back({accuracy, frame::savingsFor(fullWorkload), std::move(*statistics)});
      }
    }
    return out;
  }

  // What every pipeline needs: the descriptor set and pipeline layouts, after the device's workgroup limits.
  Status initLayouts() {
    const Workgroup& wg = options_.workgroup;
    const VkPhysicalDeviceLimits& l = ctx_->limits;
    if (wg.width > l.maxComputeWorkGroupSize[0] || wg.height > l.maxComputeWorkGroupSize[1] ||
        wg.width * wg.height > l.maxComputeWorkGroupInvocations) {
      return badInput(fmt::format("workgroup {}x{} exceeds what {} allows ({}x{}, {} invocations)", wg.width, wg.height,
                                  ctx_->info.name, l.maxComputeWorkGroupSize[0], l.maxComputeWorkGroupSize[1],
                                  l.maxComputeWorkGroupInvocations));
    }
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
    return success();
  }

  // What rendering needs besides: descriptor sets, command buffers, fences, timestamp queries and buffers.
  Status initFrameResources() {
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindings * kFramesInFlight};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.maxSets = kFramesInFlight;
    dp.poolSizeCount = 1;
    dp.pPoolSizes = &ps;
    VK_CHECK(vkCreateDescriptorPool(dev(), &dp, nullptr, &pool_));
    VkCommandPoolCreateInfo cp{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cp.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cp.queueFamilyIndex = ctx_->queueFamily;
    VK_CHECK(vkCreateCommandPool(dev(), &cp, nullptr, &commandPool_));
    for (Slot& s : slots_) {
      VkDescriptorSetAllocateInfo da{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
      da.descriptorPool = pool_;
      da.descriptorSetCount = 1;
      da.pSetLayouts = &setLayout_;
      VK_CHECK(vkAllocateDescriptorSets(dev(), &da, &s.set));
      VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
      VK_CHECK(vkCreateFence(dev(), &fi, nullptr, &s.fence));
      VkQueryPoolCreateInfo qp{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
      qp.queryType = VK_QUERY_TYPE_TIMESTAMP;
      qp.queryCount = kMaxQueries;
      VK_CHECK(vkCreateQueryPool(dev(), &qp, nullptr, &s.queries));
      auto scene = ctx_->createBuffer(sizeof(shade::SceneData), Memory::Upload);
      if (!scene) return scene.error();
      s.own[kSceneBuffer] = *scene;
      auto cull = ctx_->createBuffer(sizeof(shade::CullBounds) * (shade::BRICK_GROUPS + shade::DEBRIS_GROUPS), Memory::Upload);
      if (!cull) return cull.error();
      s.own[kCullBuffer] = *cull;
      auto grid = ctx_->createBuffer(sizeof(std::uint32_t) * shade::GRID_WORDS, Memory::Upload);
      if (!grid) return grid.error();
      s.own[kGridBuffer] = *grid;
      auto profile = ctx_->createBuffer(kProfileBytes, Memory::Host);
      if (!profile) return profile.error();
      s.own[kProfileBuffer] = *profile;
    }
    // The particle and shape buffers never change size; the image buffers follow the frame size.
    auto shapes = ctx_->createBuffer(sizeof(shade::DebrisShape) * shade::MAX_DEBRIS, Memory::Device);
    if (!shapes) return shapes.error();
    shared_[kShapesBuffer] = *shapes;
    auto particles = ctx_->createBuffer(kParticleBytes * shade::MAX_DEBRIS, Memory::Device);
    if (!particles) return particles.error();
    shared_[kParticlesBuffer] = *particles;
    return success();
  }

  Status renderFrames(frame::FrameSource& frames, const frame::RenderOptions& options,
                      const frame::FrameSink& sink) override {
    if (auto s = frame::checkOptions(options); !s) return s;
    if (options.accuracy == Accuracy::Strict) {
      if (auto s = strictModeAllowed(ctx_->info); !s) return s;
    }
    accuracy_ = options.accuracy;
    if (auto s = ensureImages(options.width, options.height); !s) return s;
    const std::uint32_t inFlight = ctx_->info.type == "cpu" ? 1 : kFramesInFlight;
    // Frame i uses slot i % inFlight; the slot's previous frame (i - inFlight) completes first, so the sink sees
    // frames in order.
    std::uint64_t i = 0;
    for (;; ++i) {
      Slot& slot = slots_[i % inFlight];
      if (slot.pending) {
        if (auto s = complete(slot, sink); !s) return drain(s);
      }
      auto recorded = recordFrame(slot, frames, options);
      if (!recorded) return drain(recorded.error());
      if (!*recorded) break;
      if (auto s = submit(slot); !s) return drain(s);
    }
    for (std::uint32_t k = 1; k < inFlight; ++k) {
      Slot& slot = slots_[(i + k) % inFlight];
      if (slot.pending) {
        if (auto s = complete(slot, sink); !s) return drain(s);
      }
    }
    return success();
  }

 private:
  VkDevice dev() const { return ctx_->device; }

  // ---- Kernels -----------------------------------------------------------------------------------------------------

  // Pipelines are built on first use: lavapipe compiles each one with LLVM (seconds for the render kernel) and a run
  // needs one variant of each.
  Result<VkPipeline> pipeline(Kernel k, Variant variant) {
    VkPipeline& target = pipelines_[(std::uint64_t{variant.key()} * kKernelCount + k) * 2 + (accuracy_ == Accuracy::Strict ? 0 : 1)];
    if (target != VK_NULL_HANDLE) return target;
    const SpirvModule spv = spirvFor(k, accuracy_, ctx_->info.roundingModeRteFloat32);
    VkShaderModuleCreateInfo si{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    si.codeSize = spv.bytes;
    si.pCode = spv.words;
    VkShaderModule module = VK_NULL_HANDLE;
    VK_CHECK(vkCreateShaderModule(dev(), &si, nullptr, &module));
    // constant_id 0: BLOOM_ENABLED, 1: CULL_OBJECTS, 2: STOP_AFTER_STAGE, 3: COUNT_WORK, 4 and 5: the render
    // kernel's local size (radiance.comp; a kernel ignores the constants it does not declare)
    const SpecData constants{variant.bloom, variant.culling, variant.stopAfter, variant.countWork,
                             options_.workgroup.width, options_.workgroup.height};
    const VkSpecializationMapEntry entries[6] = {{0, offsetof(SpecData, bloom), sizeof(VkBool32)},
                                                 {1, offsetof(SpecData, culling), sizeof(VkBool32)},
                                                 {2, offsetof(SpecData, stopAfter), sizeof(std::uint32_t)},
                                                 {3, offsetof(SpecData, countWork), sizeof(VkBool32)},
                                                 {4, offsetof(SpecData, workgroupWidth), sizeof(std::uint32_t)},
                                                 {5, offsetof(SpecData, workgroupHeight), sizeof(std::uint32_t)}};
    VkSpecializationInfo spec{6, entries, sizeof constants, &constants};
    VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module;
    ci.stage.pName = "main";
    ci.stage.pSpecializationInfo = &spec;
    ci.layout = pipelineLayout_;
    if (variant.captureStatistics && ctx_->info.kernelStatistics) ci.flags |= VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR;
    const VkResult r = vkCreateComputePipelines(dev(), VK_NULL_HANDLE, 1, &ci, nullptr, &target);
    vkDestroyShaderModule(dev(), module, nullptr);
    if (r != VK_SUCCESS) {
      target = VK_NULL_HANDLE;
      return vkError(r, "vkCreateComputePipelines");
    }
    return target;
  }

  Status ensureImages(std::uint32_t w, std::uint32_t h) {
    if (w == width_ && h == height_) return success();
    const VkDeviceSize pixels = VkDeviceSize{w} * h;
    const VkDeviceSize half = VkDeviceSize{shade::halfSize(w)} * shade::halfSize(h);
    const Workgroup& wg = options_.workgroup;
    if (pixels * 16 > ctx_->limits.maxStorageBufferRange || groups(w, std::min(8u, wg.width)) > ctx_->limits.maxComputeWorkGroupCount[0] ||
        groups(h, std::min(8u, wg.height)) > ctx_->limits.maxComputeWorkGroupCount[1]) {
      return badInput(fmt::format("{}x{} exceeds what {} can address in one storage buffer or dispatch", w, h, ctx_->info.name));
    }
    vkDeviceWaitIdle(dev());
    width_ = height_ = 0;  // until every buffer exists again
    VkDeviceSize sizes[kBindings] = {};
    sizes[kHdrBuffer] = sizes[kDiagBuffer] = pixels * 16;
    sizes[kBloomABuffer] = sizes[kBloomBBuffer] = half * 16;
    sizes[kDisplayBuffer] = pixels * 4;
    for (int b : {kBloomABuffer, kBloomBBuffer}) {
      ctx_->destroyBuffer(shared_[b]);
      auto buffer = ctx_->createBuffer(sizes[b], Memory::Device);
      if (!buffer) return buffer.error();
      shared_[b] = *buffer;
    }
    for (Slot& s : slots_) {
      for (int b : {kHdrBuffer, kDiagBuffer, kDisplayBuffer}) {
        ctx_->destroyBuffer(s.own[b]);
        auto buffer = ctx_->createBuffer(sizes[b], Memory::Device);
        if (!buffer) return buffer.error();
        s.own[b] = *buffer;
      }
      ctx_->destroyBuffer(s.readback);
      auto readback = ctx_->createBuffer(ReadbackLayout(pixels).size, Memory::Host);
      if (!readback) return readback.error();
      s.readback = *readback;
      VkDescriptorBufferInfo infos[kBindings];
      VkWriteDescriptorSet writes[kBindings];
      for (int i = 0; i < kBindings; ++i) {
        infos[i] = {(perSlot(i) ? s.own[i] : shared_[i]).buffer, 0, VK_WHOLE_SIZE};
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstSet = s.set;
        writes[i].dstBinding = static_cast<std::uint32_t>(i);
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &infos[i];
      }
      vkUpdateDescriptorSets(dev(), kBindings, writes, 0, nullptr);
    }
    width_ = w;
    height_ = h;
    return success();
  }

  // ---- Recording ---------------------------------------------------------------------------------------------------

  // Everything earlier in the queue (this frame's commands and the previous frames') is done and visible.
  static void barrier(VkCommandBuffer c) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                       VK_ACCESS_TRANSFER_WRITE_BIT;
    const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
    vkCmdPipelineBarrier(c, stages, stages, 0, 1, &mb, 0, nullptr, 0, nullptr);
  }

  Status dispatch(VkCommandBuffer c, const Slot& s, Kernel k, Variant variant, const Push& push, std::uint32_t gx,
                  std::uint32_t gy) {
    auto pipe = pipeline(k, variant);
    if (!pipe) return pipe.error();
    vkCmdBindPipeline(c, VK_PIPELINE_BIND_POINT_COMPUTE, *pipe);
    vkCmdBindDescriptorSets(c, VK_PIPELINE_BIND_POINT_COMPUTE, pipelineLayout_, 0, 1, &s.set, 0, nullptr);
    vkCmdPushConstants(c, pipelineLayout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(c, gx, gy, 1);
    return success();
  }

  // The slot's next timestamp. Timestamps are written at the bottom of the pipe, once everything recorded before
  // them has finished, so two stamps bracket the work recorded between them.
  std::uint32_t stamp(Slot& s, VkCommandBuffer c) {
    CHECK(s.queriesUsed < s.queryBudget, "a frame writes more timestamps than it reset");
    vkCmdWriteTimestamp(c, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.queries, s.queriesUsed);
    return s.queriesUsed++;
  }

  // The timestamps a frame can write with the current band height: what its first command buffer resets.
  std::uint32_t queriesNeeded(const frame::RenderOptions& options) const {
    const std::uint32_t runs = options.profile ? renderRuns(options.profileRepeats) : 1;
    const std::uint32_t warmUps = options.profile ? kMaxWarmUps : 0;
    return 2 * (2 + runs * groups(options.height, bandRows_) + warmUps) + kExtraStamps;
  }

  // The slot's next command buffer, begun, after a barrier and a start timestamp (so that its stamps bracket its own
  // work only).
  Result<Commands> beginCommands(Slot& s) {
    CHECK(s.used < kMaxCommandBuffers, "a frame needs more command buffers than the renderer keeps");
    if (s.used == s.cmds.size()) {
      VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
      ca.commandPool = commandPool_;
      ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
      ca.commandBufferCount = 1;
      VkCommandBuffer c = VK_NULL_HANDLE;
      VK_CHECK(vkAllocateCommandBuffers(dev(), &ca, &c));
      s.cmds.push_back(c);
    }
    VkCommandBuffer c = s.cmds[s.used++];
    VK_CHECK(vkResetCommandBuffer(c, 0));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(c, &bi));
    if (s.used == 1) vkCmdResetQueryPool(c, s.queries, 0, s.queryBudget);
    barrier(c);
    return Commands{c, stamp(s, c)};
  }

  Result<Span> endCommands(Slot& s, const Commands& c) {
    const std::uint32_t end = stamp(s, c.cmd);
    VK_CHECK(vkEndCommandBuffer(c.cmd));
    return Span{c.start, end};
  }

  // Appends debris[from..] to the GPU's particles through the command stream (the buffer may be in use by
  // frames still in flight, so the host never writes it directly).
  void appendParticles(VkCommandBuffer c, const std::vector<sim::Particle>& debris, std::size_t from) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(debris.data());
    VkDeviceSize offset = from * kParticleBytes;
    const VkDeviceSize end = debris.size() * kParticleBytes;
    while (offset < end) {
      const VkDeviceSize n = std::min(kMaxUpdateBytes, end - offset);
      vkCmdUpdateBuffer(c, shared_[kParticlesBuffer].buffer, offset, n, bytes + offset);
      offset += n;
    }
  }

  // Mesa's lavapipe ends every loop of a shader invocation once their iterations add up to 65535 (gallivm's
  // LP_MAX_TGSI_LOOP_ITERATIONS), silently. Warn when a frame's worst pixel could need more: every step of every ray,
  // each visiting every object group once (the full workload's loops). With culling that is no bound: a group entered
  // adds its eight objects' iterations in the fast kernel (the strict kernels fold a group without a loop), but a step
  // enters few, and a test requires the fast kernel's image of Extreme's heaviest frames with the savings to equal the
  // full workload's.
  void warnAboutLoopCap(const shade::FrameParams& f) {
    if (warnedLoopCap_ || ctx_->info.driverName.find("llvmpipe") == std::string::npos) return;
    const std::uint64_t evals = std::uint64_t{f.maxSteps} + 4 + std::uint64_t{1 + f.lightCount} * f.shadowSteps;
    const std::uint64_t perEval = 1 + BRICK_LOOP_ITERATIONS + f.debrisCount / 8 + 7 + 3;
    const std::uint64_t worst = evals * perEval;
    if (worst <= 65535) return;
    warnedLoopCap_ = true;
    std::fprintf(stderr, "radiance: warning: lavapipe stops shader loops after 65535 iterations per pixel; this frame "
                 "may need up to %llu (%u steps, %u shadow steps, %u debris): every pixel that needs more is cut short "
                 "and differs from the CPU reference, which at %.0fx the limit can be most of the frame. Real GPUs have "
                 "no such limit.\n",
                 static_cast<unsigned long long>(worst), f.maxSteps, f.shadowSteps, f.debrisCount,
                 static_cast<double>(worst) / 65535.0);
  }

  // One frame into `s`: the ticks since the previous frame (CPU and GPU physics), shapes, a profile's extra renders,
  // the render bands, bloom, composite and the copies the host will read. False when the source has no more frames
  // (nothing recorded).
  Result<bool> recordFrame(Slot& s, frame::FrameSource& frames, const frame::RenderOptions& options) {
    s.used = 0;
    s.queriesUsed = 0;
    s.queryBudget = queriesNeeded(options);
    PendingFrame& p = s.what;
    p = PendingFrame{};
    auto c = beginCommands(s);
    if (!c) return c.error();
    auto advanced = recordTicks(s, c->cmd, frames);
    if (!advanced) return advanced.error();
    if (*advanced == frame::Advance::End) {
      VK_CHECK(vkEndCommandBuffer(c->cmd));
      s.used = 0;
      return false;
    }
    const std::uint32_t ticked = stamp(s, c->cmd);
    p.pass(frame::Pass::Physics).push_back({c->start, ticked});
    const sim::State& state = frames.state();
    const frame::PackedScene scene = frame::packScene(state, frames.settings(), options);
    warnAboutLoopCap(scene.data.frame);
    uploadScene(s, scene, options.profile);
    const FrameSize size{options.width, options.height};
    if (auto e = recordShapes(s, c->cmd, state, size); !e) return e.error();
    auto first = endCommands(s, *c);
    if (!first) return first.error();
    p.pass(frame::Pass::Shapes).push_back({ticked, first->to});
    p.commands.push_back(*first);
    if (options.profile) {
      if (auto e = recordProfile(s, scene.data.frame, size, options.profileRepeats); !e) return e.error();
    }
    const Variant real = renderVariant(scene.data.frame, options.profile);
    auto bands = recordBands(s, size, real);
    if (!bands) return bands.error();
    if (options.profile) {
      auto kernel = pipeline(kRender, real);
      if (!kernel) return kernel.error();
      p.renderKernel = *kernel;
    }
    p.commands.insert(p.commands.end(), bands->begin(), bands->end());
    p.pass(frame::Pass::Render) = std::move(*bands);
    if (auto e = recordPost(s, scene.data.frame, size, options); !e) return e.error();

    frame::Frame& f = p.frame;
    f.tick = state.game.tick;
    f.width = size.width;
    f.height = size.height;
    f.counts = scene.counts;
    f.maxSteps = scene.data.frame.maxSteps;
    return true;
  }

  // Advances the source: each tick it steps, the physics kernel steps the same surviving particles on the GPU and
  // the tick's new particles are appended. After a jump the GPU's particles are replaced by the state's.
  Result<frame::Advance> recordTicks(Slot& s, VkCommandBuffer c, frame::FrameSource& frames) {
    auto advanced = frames.advance([&](const sim::State& after, const sim::TickReport& report) -> Status {
      if (report.debrisKept > 0) {
        barrier(c);
        const Push push = physicsPush(report.debrisKept, report.debrisPaddleX);
        if (auto e = dispatch(c, s, kPhysics, Variant{}, push, groups(report.debrisKept, 64), 1); !e) return e;
      }
      if (after.debris.size() > report.debrisKept) {
        barrier(c);
        appendParticles(c, after.debris, report.debrisKept);
      }
      ++s.what.ticks;
      return success();
    });
    if (advanced && *advanced == frame::Advance::Jump) {
      barrier(c);
      appendParticles(c, frames.state().debris, 0);
    }
    return advanced;
  }

  // The slot's previous frame is complete: its host-visible inputs can be overwritten (and a profile's counts
  // cleared: the counting kernel adds to them).
  static void uploadScene(Slot& s, const frame::PackedScene& scene, bool profile) {
    std::memcpy(s.own[kSceneBuffer].mapped, &scene.data, sizeof scene.data);
    std::memcpy(s.own[kCullBuffer].mapped, scene.cull.data(), scene.cull.size() * sizeof(shade::CullBounds));
    std::memcpy(s.own[kGridBuffer].mapped, scene.grid.data(), scene.grid.size() * sizeof(std::uint32_t));
    if (profile) std::memset(s.own[kProfileBuffer].mapped, 0, kProfileBytes);
  }

  // Debris shapes from the GPU's own particles (the physics kernel's output), and a copy of those particles for the
  // check against the CPU sim.
  Status recordShapes(Slot& s, VkCommandBuffer c, const sim::State& state, FrameSize size) {
    PendingFrame& p = s.what;
    const auto particles = static_cast<std::uint32_t>(state.debris.size());
    p.debris = particles;
    barrier(c);
    if (particles == 0) return success();
    if (auto e = dispatch(c, s, kShapes, Variant{}, shapesPush(particles), groups(particles, 64), 1); !e) return e;
    p.checkPhysics = true;
    const VkBufferCopy region{0, ReadbackLayout(size.pixels()).debris, particles * kParticleBytes};
    vkCmdCopyBuffer(c, shared_[kParticlesBuffer].buffer, s.readback.buffer, 1, &region);
    p.expectedDebrisHash = sim::hashDebris(state.debris);
    return success();
  }

  // A profile's variants all keep their statistics (where the device reports them), so that its last truncated
  // kernel (the whole one) is the real render's pipeline, compiled once.
  Variant renderVariant(const shade::FrameParams& f, bool profile) const {
    Variant v;
    v.culling = shade::cullingAllowed(f);
    v.captureStatistics = profile && ctx_->info.kernelStatistics;
    return v;
  }

  Variant truncatedAfter(const shade::FrameParams& f, std::uint32_t stage) {
    Variant v = renderVariant(f, true);
    v.stopAfter = stage;
    return v;
  }

  // The render kernel in bands of whole workgroups, one command buffer each: their spans.
  Result<Spans> recordBands(Slot& s, FrameSize size, Variant variant) {
    Spans spans;
    const Workgroup& wg = options_.workgroup;
    for (std::uint32_t row = 0; row < size.height; row += bandRows_) {
      auto band = beginCommands(s);
      if (!band) return band.error();
      const std::uint32_t rows = std::min(bandRows_, size.height - row);
      if (auto e = dispatch(band->cmd, s, kRender, variant, bandPush(row, rows), groups(size.width, wg.width), groups(rows, wg.height));
          !e) {
        return e.error();
      }
      auto span = endCommands(s, *band);
      if (!span) return span.error();
      spans.push_back(*span);
    }
    return spans;
  }

  // lavapipe compiles a pipeline's machine code at its first dispatch, inside that dispatch's timestamps (seconds
  // for the render kernel): a profile runs each render variant it times over one workgroup first, untimed.
  Status warmUp(Slot& s, Variant variant) {
    auto c = beginCommands(s);
    if (!c) return c.error();
    if (auto e = dispatch(c->cmd, s, kRender, variant, bandPush(0, options_.workgroup.height), 1, 1); !e) return e;
    auto span = endCommands(s, *c);  // belongs to no pass and not to the frame's time
    if (!span) return span.error();
    return success();
  }

  // A profile's extra renders of the frame, recorded before the real one (which then overwrites their images): for
  // each stage the frame has, `repeats` renders with the kernel truncated after it (the last stage's: the whole
  // kernel), taken in turns (stage after stage, then again) so that a slow spell of a shared device slows every
  // stage alike; then one render counting the work of every stage (into the profile buffer, which uploadScene
  // cleared; its time is not reported, so it needs no warm-up).
  Status recordProfile(Slot& s, const shade::FrameParams& f, FrameSize size, std::uint32_t repeats) {
    std::vector<TruncatedRun>& runs = s.what.truncated;
    for (std::uint32_t stage = 0; stage < shade::PROFILE_STAGES; ++stage) {
      if (!frame::stageExists(stage, f.lightCount)) continue;
      runs.push_back({stage, {}});
      if (auto e = warmUp(s, truncatedAfter(f, stage)); !e) return e;
    }
    for (std::uint32_t r = 0; r < repeats; ++r) {
      for (TruncatedRun& run : runs) {
        auto bands = recordBands(s, size, truncatedAfter(f, run.stage));
        if (!bands) return bands.error();
        run.repeats.push_back(std::move(*bands));
      }
    }
    Variant counting = renderVariant(f, true);
    counting.countWork = true;
    auto bands = recordBands(s, size, counting);
    if (!bands) return bands.error();
    s.what.profiled = true;
    return success();
  }

  // Bloom (when the frame needs it), composite, and the copies of the images the host reads.
  // Each pass's span runs from the previous pass's end stamp (the first from the command buffer's start) to its own.
  Status recordPost(Slot& s, const shade::FrameParams& f, FrameSize size, const frame::RenderOptions& options) {
    auto begun = beginCommands(s);
    if (!begun) return begun.error();
    const VkCommandBuffer post = begun->cmd;
    PendingFrame& p = s.what;
    std::uint32_t from = begun->start;
    const std::uint32_t hw = shade::halfSize(size.width), hh = shade::halfSize(size.height);
    const bool bloom = shade::bloomPassesNeeded(f);
    if (bloom) {
      for (auto [k, pass] : {std::pair{kBloomDown, frame::Pass::BloomDown}, std::pair{kBlurX, frame::Pass::BlurX},
                             std::pair{kBlurY, frame::Pass::BlurY}}) {
        if (auto e = dispatch(post, s, k, Variant{}, kPostPush, groups(hw, 8), groups(hh, 8)); !e) return e;
        barrier(post);
        const std::uint32_t to = stamp(s, post);
        p.pass(pass).push_back({from, to});
        from = to;
      }
    }
    Variant composite;
    composite.bloom = bloom;
    if (auto e = dispatch(post, s, kComposite, composite, kPostPush, groups(size.width, 8), groups(size.height, 8));
        !e) {
      return e;
    }
    p.pass(frame::Pass::Composite).push_back({from, stamp(s, post)});
    p.images = options.images;
    p.displayOnly = options.displayOnly;
    p.diagnostics = options.diagnostics && !options.displayOnly;
    if (p.images) {
      barrier(post);
      const ReadbackLayout layout(size.pixels());
      const VkDeviceSize pixels = size.pixels();
      const VkBufferCopy hdr{0, layout.hdr, pixels * 16}, diag{0, layout.diag, pixels * 16},
          display{0, layout.display, pixels * 4};
      if (!p.displayOnly) {
        vkCmdCopyBuffer(post, s.own[kHdrBuffer].buffer, s.readback.buffer, 1, &hdr);
        vkCmdCopyBuffer(post, s.own[kDiagBuffer].buffer, s.readback.buffer, 1, &diag);
      }
      vkCmdCopyBuffer(post, s.own[kDisplayBuffer].buffer, s.readback.buffer, 1, &display);
    }
    VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    toHost.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
    toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(post, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0, nullptr, 0, nullptr);
    auto span = endCommands(s, *begun);
    if (!span) return span.error();
    p.commands.push_back(*span);
    return success();
  }

  // Each command buffer is its own submission (a watchdog judges submissions); the fence follows the last.
  Status submit(Slot& s) {
    std::vector<VkSubmitInfo> infos(s.used, VkSubmitInfo{VK_STRUCTURE_TYPE_SUBMIT_INFO});
    for (std::uint32_t i = 0; i < s.used; ++i) {
      infos[i].commandBufferCount = 1;
      infos[i].pCommandBuffers = &s.cmds[i];
    }
    submitted_ = true;  // before the call: a submit that fails (a lost device) may still have reached the queue
    VK_CHECK(vkQueueSubmit(ctx_->queue, s.used, infos.data(), s.fence));
    s.pending = true;
    return success();
  }

  // ---- Completion --------------------------------------------------------------------------------------------------

  Status waitFor(Slot& s) {
    s.pending = false;
    const VkResult waited = vkWaitForFences(dev(), 1, &s.fence, VK_TRUE, kFenceTimeoutNs);
    if (waited == VK_TIMEOUT) return environmentError("the GPU did not finish a frame within 120 s");
    VK_CHECK(waited);
    VK_CHECK(vkResetFences(dev(), 1, &s.fence));
    return success();
  }

  // The GPU time of the spans, in ms.
  double spanMs(const Spans& spans) const {
    double total = 0.0;
    for (const Span& sp : spans) total += static_cast<double>(stamps_[sp.to] - stamps_[sp.from]);
    return total * ctx_->info.timestampPeriodNs / 1.0e6;
  }

  // Keep each submission well inside a watchdog: shrink bands of heavy frames, grow bands of light ones.
  void adaptBands(const Spans& bands) {
    double slowest = 0.0;
    for (const Span& band : bands) slowest = std::max(slowest, spanMs({band}));
    if (slowest > kBandTargetMs && bandRows_ > minBandRows()) bandRows_ = std::max(minBandRows(), bandRows_ / 2);
    else if (slowest < kBandTargetMs / 4 && bandRows_ < 4096) bandRows_ *= 2;
  }

  // Bands of at least 8 rows (kMaxBands), and whole workgroups: both are powers of two, and so is bandRows_.
  std::uint32_t minBandRows() const { return std::max(8u, options_.workgroup.height); }

  // The frame's times: the sum of its own command buffers, each pass's spans, and the GPU clock at its start and end.
  void timeFrame(PendingFrame& p) {
    frame::Frame& f = p.frame;
    f.milliseconds = spanMs(p.commands);
    for (std::size_t k = 0; k < frame::kPassCount; ++k) f.passMs[k] = spanMs(p.passes[k]);
    const double period = ctx_->info.timestampPeriodNs / 1.0e6;
    f.startedMs = static_cast<double>(stamps_[p.commands.front().from]) * period;
    f.finishedMs = static_cast<double>(stamps_[p.commands.back().to]) * period;
  }

  // The profile: each stage's truncated render time (the fastest repeat: interference only ever adds time) and its
  // difference from the stage before, and the counting render's 64-bit sums.
  frame::Profile profileOf(const PendingFrame& p, const Slot& s) const {
    frame::Profile out;
    out.timed = true;
    for (const TruncatedRun& run : p.truncated) {
      double fastest = spanMs(run.repeats.front());
      for (const Spans& bands : run.repeats) fastest = std::min(fastest, spanMs(bands));
      out.truncatedMs[run.stage] = fastest;
    }
    double previous = 0.0;
    for (std::uint32_t stage = 0; stage < shade::PROFILE_STAGES; ++stage) {
      if (!frame::stageExists(stage, p.frame.counts.lights)) {
        out.truncatedMs[stage] = previous;  // a stage the frame does not have costs nothing
        continue;
      }
      out.stageMs[stage] = out.truncatedMs[stage] - previous;
      previous = out.truncatedMs[stage];
    }
    const auto* words = static_cast<const std::uint32_t*>(s.own[kProfileBuffer].mapped);
    for (std::uint32_t stage = 0; stage < shade::PROFILE_STAGES; ++stage) {
      for (std::uint32_t c = 0; c < shade::PROFILE_COUNTERS; ++c) {
        const std::uint32_t w = shade::profileWord(stage, c);
        out.work[stage][c] = std::uint64_t{words[w]} | std::uint64_t{words[w + 1]} << 32;
      }
    }
    return out;
  }

  // What the driver reports about a pipeline's compiled code (VK_KHR_pipeline_executable_properties), every
  // executable's statistics by name; nothing where the device does not report them.
  Result<std::vector<frame::KernelStatistic>> kernelStatistics(VkPipeline pipeline) const {
    std::vector<frame::KernelStatistic> out;
    if (!ctx_->info.kernelStatistics || pipeline == VK_NULL_HANDLE) return out;
    const auto properties = reinterpret_cast<PFN_vkGetPipelineExecutablePropertiesKHR>(
        vkGetDeviceProcAddr(dev(), "vkGetPipelineExecutablePropertiesKHR"));
    const auto statistics = reinterpret_cast<PFN_vkGetPipelineExecutableStatisticsKHR>(
        vkGetDeviceProcAddr(dev(), "vkGetPipelineExecutableStatisticsKHR"));
    if (properties == nullptr || statistics == nullptr) return out;
    VkPipelineInfoKHR info{VK_STRUCTURE_TYPE_PIPELINE_INFO_KHR};
    info.pipeline = pipeline;
    std::uint32_t executables = 0;
    VK_CHECK(properties(dev(), &info, &executables, nullptr));
    std::vector<VkPipelineExecutablePropertiesKHR> names(executables, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_PROPERTIES_KHR});
    VK_CHECK(properties(dev(), &info, &executables, names.data()));
    for (std::uint32_t e = 0; e < executables; ++e) {
      VkPipelineExecutableInfoKHR which{VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_INFO_KHR};
      which.pipeline = pipeline;
      which.executableIndex = e;
      std::uint32_t n = 0;
      VK_CHECK(statistics(dev(), &which, &n, nullptr));
      std::vector<VkPipelineExecutableStatisticKHR> stats(n, {VK_STRUCTURE_TYPE_PIPELINE_EXECUTABLE_STATISTIC_KHR});
      VK_CHECK(statistics(dev(), &which, &n, stats.data()));
      const std::string prefix = executables > 1 ? fmt::format("{}: ", names[e].name) : std::string();
      for (const VkPipelineExecutableStatisticKHR& st : stats) {
        out.push_back({prefix + st.name, statisticText(st), st.description});
      }
    }
    return out;
  }

  static std::string statisticText(const VkPipelineExecutableStatisticKHR& st) {
    switch (st.format) {
      case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_BOOL32_KHR: return st.value.b32 ? "true" : "false";
      case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_INT64_KHR: return fmt::format("{}", st.value.i64);
      case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_UINT64_KHR: return fmt::format("{}", st.value.u64);
      case VK_PIPELINE_EXECUTABLE_STATISTIC_FORMAT_FLOAT64_KHR: return fmt::format("{:g}", st.value.f64);
      default: return "?";
    }
  }

  Status complete(Slot& s, const frame::FrameSink& sink) {
    if (auto w = waitFor(s); !w) return w;
    PendingFrame& p = s.what;
    stamps_.resize(s.queriesUsed);
    VK_CHECK(vkGetQueryPoolResults(dev(), s.queries, 0, s.queriesUsed, sizeof(std::uint64_t) * s.queriesUsed,
                                   stamps_.data(), sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    adaptBands(p.pass(frame::Pass::Render));
    timeFrame(p);
    if (p.profiled) {
      p.frame.profile = profileOf(p, s);
      auto statistics = kernelStatistics(p.renderKernel);
      if (!statistics) return statistics.error();
      p.frame.profile->kernel = std::move(*statistics);
    }

    const ReadbackLayout layout(VkDeviceSize{p.frame.width} * p.frame.height);
    const auto* bytes = static_cast<const std::uint8_t*>(s.readback.mapped);
    if (p.checkPhysics) {
      const auto* gpu = reinterpret_cast<const sim::Particle*>(bytes + layout.debris);
      const std::uint64_t gpuHash = sim::hashDebris({gpu, p.debris});
      if (gpuHash != p.expectedDebrisHash) {
        return checkFailed(fmt::format("GPU physics diverged from the CPU sim by tick {}: debris hash {:#018x} on {}, "
                                       "{:#018x} on the CPU", p.frame.tick, gpuHash, ctx_->info.name, p.expectedDebrisHash));
      }
    }
    physicsTicks_ += p.ticks;
    if (p.images) readBack(bytes, layout, p);
    return sink(p.frame);
  }

  void readBack(const std::uint8_t* bytes, const ReadbackLayout& layout, PendingFrame& p) {
    frame::Frame& f = p.frame;
    const std::size_t n = std::size_t{f.width} * f.height;
    const auto* display = reinterpret_cast<const std::uint32_t*>(bytes + layout.display);
    f.display.resize(n * 3);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t c = 0; c < 3; ++c) f.display[3 * i + c] = static_cast<std::uint8_t>(shade::channelOf(display[i], c));
    }
    if (p.displayOnly) return;
    const auto* hdr = reinterpret_cast<const float*>(bytes + layout.hdr);
    const auto* diag = reinterpret_cast<const shade::uvec4*>(bytes + layout.diag);
    f.hdr.resize(n * 3);
    if (p.diagnostics) {
      f.depth.resize(n);
      f.material.resize(n);
      f.steps.resize(n);
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) f.hdr[3 * i + c] = hdr[4 * i + c];
      const shade::uvec4 d = diag[i];
      f.rays += shade::diagRays(d);
      f.evals += d.w;
      if (p.diagnostics) {
        f.depth[i] = shade::uintBitsToFloat(d.x);
        f.material[i] = static_cast<std::uint8_t>(shade::diagMaterial(d));
        f.steps[i] = static_cast<std::uint16_t>(d.z);
      }
    }
  }

  // After an error: let every submitted frame finish (nothing may be destroyed or reused while in flight).
  Status drain(Status error) {
    for (Slot& s : slots_) {
      if (s.pending) (void)waitFor(s);
    }
    return error;
  }

  void destroy() {
    if (ctx_ == nullptr || dev() == VK_NULL_HANDLE) return;
    // Only a renderer that submitted work waits for it: one that only compiled kernels, or failed to start, need not
    // (and a driver's null device, which compiles but cannot run, cannot even wait).
    if (submitted_) vkDeviceWaitIdle(dev());
    for (const auto& [key, p] : pipelines_) {
      if (p != VK_NULL_HANDLE) vkDestroyPipeline(dev(), p, nullptr);
    }
    for (Buffer& b : shared_) ctx_->destroyBuffer(b);
    for (Slot& s : slots_) {
      for (Buffer& b : s.own) ctx_->destroyBuffer(b);
      ctx_->destroyBuffer(s.readback);
      if (s.queries != VK_NULL_HANDLE) vkDestroyQueryPool(dev(), s.queries, nullptr);
      if (s.fence != VK_NULL_HANDLE) vkDestroyFence(dev(), s.fence, nullptr);
    }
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
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  std::map<std::uint64_t, VkPipeline> pipelines_;  // by variant, kernel and mode (strict, fast): see pipeline()
  std::vector<std::uint64_t> stamps_;               // the completing frame's timestamps
  std::array<Buffer, kBindings> shared_{};  // the shared bindings (shapes, particles, bloom)
  std::array<Slot, kFramesInFlight> slots_{};
  std::uint32_t width_ = 0, height_ = 0;
  std::uint32_t bandRows_ = 64;
  std::uint64_t physicsTicks_ = 0;
  Accuracy accuracy_ = Accuracy::Strict;  // of the frames being rendered (the pipelines of that mode)
  bool warnedLoopCap_ = false;
  bool submitted_ = false;  // any work reached the queue (destroy() waits for it)
};

}  // namespace

Result<Workgroup> parseWorkgroup(const std::string& text) {
  const auto usage = [&] {
    return badInput(fmt::format("workgroup '{}': expected WxH, each side a power of two up to {}, {} to {} invocations "
                                "(default {}x{})", text, limits::kMaxWorkgroupSide, limits::kMinWorkgroupInvocations,
                                limits::kMaxWorkgroupInvocations, limits::kDefaultWorkgroupWidth,
                                limits::kDefaultWorkgroupHeight));
  };
  // Digits only (no signs, spaces or wrap-around): from_chars, and nothing may be left over.
  const char* const end = text.data() + text.size();
  std::uint32_t w = 0, h = 0;
  const auto [afterW, errW] = std::from_chars(text.data(), end, w);
  if (errW != std::errc{} || afterW == end || *afterW != 'x') return usage();
  const auto [afterH, errH] = std::from_chars(afterW + 1, end, h);
  if (errH != std::errc{} || afterH != end) return usage();
  const auto side = [](std::uint32_t v) { return v >= 1 && v <= limits::kMaxWorkgroupSide && (v & (v - 1)) == 0; };
  if (!side(w) || !side(h) || w * h < limits::kMinWorkgroupInvocations || w * h > limits::kMaxWorkgroupInvocations) {
    return usage();
  }
  return Workgroup{w, h};
}

Result<CompiledKernels> compileRenderKernels(const GpuOptions& options) {
  auto ctx = GpuContext::create(options.device);
  if (!ctx) return ctx.error();
  if (!(*ctx)->info.kernelStatistics) {
    return environmentError(fmt::format(
        "{} reports no statistics of its compiled kernels (VK_KHR_pipeline_executable_properties; `radiance devices` "
        "says which devices do)",
        (*ctx)->info.name));
  }
  VulkanRenderer renderer(std::move(*ctx), options);
  if (auto s = renderer.initLayouts(); !s) return s.error();
  const Status strict = strictModeAllowed(renderer.device());
  auto kernels = renderer.compileRenderKernels(strict.ok());
  if (!kernels) return kernels.error();
  return CompiledKernels{renderer.device(), std::move(*kernels), strict ? std::string() : strict.error().message};
}

Result<std::unique_ptr<GpuRenderer>> makeGpuRenderer(const GpuOptions& options) {
  auto ctx = GpuContext::create(options.device);
  if (!ctx) return ctx.error();
  if (!(*ctx)->info.runs) {
    return environmentError(fmt::format(
        "{} is a driver's null device: it compiles kernels (`radiance kernels`) but runs nothing; choose another "
        "device, or unset RADV_FORCE_FAMILY", (*ctx)->info.name));
  }
  auto renderer = std::make_unique<VulkanRenderer>(std::move(*ctx), options);
  if (auto s = renderer->init(); !s) return s.error();
  return std::unique_ptr<GpuRenderer>(std::move(renderer));
}

}  // namespace rad::render_gpu
