// tools/render_args.cpp — shared rendering options and the back-end factory.
#include "render_args.h"

#include "cli.h"

#include <fmt/format.h>

#include "render_cpu/render_cpu.h"
#include "render_gpu/render_gpu.h"

namespace rad::cli {

CLI::Validator modeChoice() { return oneOf(frame::accuracyNames()); }
CLI::Validator effectsChoice() { return oneOf(frame::effectsNames()); }
CLI::Validator backendChoice() { return oneOf({"cpu", "gpu"}); }

void addRenderOptions(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--trace", a.trace, "Trace file (.rtrace)")->required();
  cmd->add_option("--frames", a.frames, "Ticks to render: A, or A:B[:STEP] inclusive (tick t = state after t ticks)")
      ->capture_default_str();
  cmd->add_option("--size", a.size, fmt::format("WxH (1x1..{}x{}) or 480p, 720p, 1080p, 2.5k, 4k", limits::kMaxWidth,
                                                limits::kMaxHeight))->capture_default_str();
  cmd->add_option("--steps", a.steps, fmt::format("Primary-ray march steps, {}..{} (default: the trace's setting, {})",
                                                  limits::kMinRaySteps, limits::kMaxRaySteps, limits::kDefaultRaySteps))
      ->check(CLI::Range(limits::kMinRaySteps, limits::kMaxRaySteps));
  cmd->add_option("--shadow-steps", a.shadowSteps, fmt::format("Soft-shadow march steps, 1..{}", limits::kMaxShadowSteps))
      ->check(CLI::Range(1u, limits::kMaxShadowSteps))
      ->capture_default_str();
  cmd->add_option("--hit-epsilon", a.hitEpsilon, fmt::format("Scene distance below which a ray hits, {}..{}",
                                                             limits::kMinHitEpsilon, limits::kMaxHitEpsilon))
      ->capture_default_str();
  cmd->add_option("--mode", a.mode, "Accuracy: strict (bit-exact everywhere) or fast (native GPU arithmetic; the CPU reference always renders strict)")
      ->transform(modeChoice())
      ->capture_default_str();
  addThreadsOption(cmd, a.threads, "CPU threads");
  cmd->add_option("--effects", a.effects, "needed (skip work that cannot change a bit of the frame) or all (disables "
                                         "every saving: the full reference workload); the images are identical")
      ->transform(effectsChoice())
      ->capture_default_str();
  cmd->add_option("--debris-cap", a.debrisCap,
                  fmt::format("Re-simulate the trace's inputs with this debris cap ({}..{}); balls and bricks play out "
                              "the same", limits::kMinDebrisCap, limits::kMaxDebrisCap))
      ->check(CLI::Range(limits::kMinDebrisCap, limits::kMaxDebrisCap));
}

void addThreadsOption(CLI::App* cmd, unsigned& threads, const std::string& what) {
  cmd->add_option("--threads", threads, fmt::format("{}, 0..{} (0: every core)", what, limits::kMaxCpuThreads))
      ->check(CLI::Range(0u, limits::kMaxCpuThreads))
      ->capture_default_str();
}

void addBackendOptions(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option("--backend", a.backend, "cpu (reference) or gpu (Vulkan compute)")
      ->transform(backendChoice())
      ->capture_default_str();
  cmd->add_option("--device", a.device, "GPU back end: device index, name or UUID (see `radiance devices`)");
  addWorkgroupOption(cmd, a.workgroup);
}

void addWorkgroupOption(CLI::App* cmd, std::string& workgroup) {
  cmd->add_option("--workgroup", workgroup,
                  fmt::format("GPU back end: the render kernel's workgroup WxH (default {}x{}; sides powers of two up to "
                              "{}, {} to {} invocations); the images are identical, only the speed changes",
                              limits::kDefaultWorkgroupWidth, limits::kDefaultWorkgroupHeight, limits::kMaxWorkgroupSide,
                              limits::kMinWorkgroupInvocations, limits::kMaxWorkgroupInvocations));
}

Result<render_gpu::GpuOptions> gpuOptions(const std::string& device, const std::string& workgroup) {
  render_gpu::GpuOptions options;
  options.device = device;
  if (!workgroup.empty()) {
    auto wg = render_gpu::parseWorkgroup(workgroup);
    if (!wg) return wg.error();
    options.workgroup = *wg;
  }
  return options;
}

Result<TraceToRender> readTraceToRender(const std::string& path, const std::string& frames, std::uint32_t debrisCap) {
  auto trace = replay::readTraceFile(path);
  if (!trace) return trace.error();
  auto set = frame::parseFrames(frames, trace->meta.ticks);
  if (!set) return set.error();
  // Up to the last frame, and before a cap re-simulates the trace: milliseconds for a canonical trace.
  auto verified = replay::verify(*trace, set->ticks.empty() ? 0 : set->ticks.back());
  if (!verified) return verified.error();
  if (debrisCap != 0) *trace = replay::withDebrisCap(*trace, debrisCap);
  return TraceToRender{std::move(*trace), std::move(*set), verified->divergence};
}

void warnIfDesync(const std::optional<replay::Divergence>& desync, const std::string& tracePath) {
  if (!desync) return;
  fmt::print(stderr,
             "warning: {} does not replay as recorded on this build, {}; frames from tick {} on show this build's "
             "game, not the recorder's (`radiance trace verify` tells more)\n",
             tracePath, replay::describe(*desync), desync->tick);
}

Result<RenderJob> prepareRenderJob(const RenderArgs& a) {
  auto read = readTraceToRender(a.trace, a.frames, a.debrisCap);
  if (!read) return read.error();
  auto size = frame::parseSize(a.size);
  if (!size) return size.error();
  RenderJob job{std::move(read->trace), std::move(read->frames), {}, read->desync};
  frame::RenderOptions& o = job.options;
  o.width = size->width;
  o.height = size->height;
  if (a.steps != 0) o.steps = a.steps;
  o.shadowSteps = a.shadowSteps;
  o.hitEpsilon = a.hitEpsilon;
  o.accuracy = a.mode == "fast" ? frame::Accuracy::Fast : frame::Accuracy::Strict;
  o.threads = a.threads;
  o.savings = frame::savingsOf(a.effects);
  if (auto s = frame::checkOptions(o); !s) return s.error();
  return job;
}

Status checkCpuMode(const std::string& backend, const std::string& mode) {
  if (backend == "cpu" && mode == "fast") {
    return badInput("--mode fast: the CPU reference renders strict only (use --backend gpu for fast mode)");
  }
  return success();
}

Result<render_gpu::GpuOptions> checkBackendChoice(const std::string& backend, const std::string& device,
                                                  const std::string& workgroup) {
  auto options = gpuOptions(device, workgroup);
  if (!options) return options.error();
  if (backend == "cpu") {
    if (!device.empty()) return badInput("--device applies to the gpu back end only");
    if (!workgroup.empty()) return badInput("--workgroup applies to the gpu back end only");
  }
  return options;
}

Result<std::unique_ptr<frame::Renderer>> makeRenderer(const std::string& backend, const std::string& device,
                                                      const std::string& workgroup) {
  auto options = checkBackendChoice(backend, device, workgroup);
  if (!options) return options.error();
  if (backend == "cpu") return render_cpu::makeCpuRenderer();
  auto gpu = render_gpu::makeGpuRenderer(*options);
  if (!gpu) return gpu.error();
  return std::unique_ptr<frame::Renderer>(std::move(*gpu));
}

}  // namespace rad::cli
