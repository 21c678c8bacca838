// tools/render_args.h — options shared by every command that renders (render, validate, bench, accuracy), and the
// back-end factory: commands ask for "cpu" or "gpu" and get a frame::Renderer.
#pragma once
#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>

#include "frame/frame.h"
#include "render_gpu/render_gpu.h"

namespace rad::cli {

struct RenderArgs {
  std::string trace;
  std::string frames = "0";
  std::string size = "480p";
  std::uint32_t steps = 0;  // 0 (not given): the trace's setting
  std::uint32_t shadowSteps = limits::kMaxShadowSteps;
  float hitEpsilon = limits::kHitEpsilon;
  std::string mode = "strict";
  unsigned threads = 0;
  std::uint32_t debrisCap = 0;  // 0: the trace's own cap; else the trace's inputs re-simulated with this cap
  std::string effects = "needed";  // "all": the full reference workload, no savings
  std::string backend = "cpu";
  std::string device;
  std::string workgroup;  // the GPU render kernel's WxH; empty: base/limits.h's default
};

// The choices the rendering commands share, each spelled once (any case, cli::oneOf): --mode {strict,fast} and
// --effects {needed,all} as frame names them (play's window takes the same names), --backend {cpu,gpu}.
CLI::Validator modeChoice();
CLI::Validator effectsChoice();
CLI::Validator backendChoice();

// Registers --trace, --frames, --size, --steps, --shadow-steps, --hit-epsilon, --mode and --threads.
void addRenderOptions(CLI::App* cmd, RenderArgs& args);
void addBackendOptions(CLI::App* cmd, RenderArgs& args);  // --backend, --device, --workgroup
// --threads for the CPU reference: 0 (every core) to limits::kMaxCpuThreads.
void addThreadsOption(CLI::App* cmd, unsigned& threads, const std::string& what);
void addWorkgroupOption(CLI::App* cmd, std::string& workgroup);

// A trace to render and its frames (`--frames`): the trace as read (with --debris-cap's re-simulation), and where,
// at or before the last frame, it stops replaying as recorded on this build (verified up to that frame alone). The
// frames still render, but from there on they show this build's game: not what the recorder saw.
struct TraceToRender {
  replay::Trace trace;
  frame::FrameSet frames;
  std::optional<replay::Divergence> desync;
};
Result<TraceToRender> readTraceToRender(const std::string& path, const std::string& frames, std::uint32_t debrisCap);
// A warning on stderr when a frame lies at or after a desync; nothing otherwise.
void warnIfDesync(const std::optional<replay::Divergence>& desync, const std::string& tracePath);

struct RenderJob {
  replay::Trace trace;
  frame::FrameSet frames;
  frame::RenderOptions options;
  std::optional<replay::Divergence> desync;  // at or before the last frame
};
Result<RenderJob> prepareRenderJob(const RenderArgs& args);

// "cpu" or "gpu" (with an optional device index, name or UUID, and the render kernel's workgroup shape).
Result<std::unique_ptr<frame::Renderer>> makeRenderer(const std::string& backend, const std::string& device,
                                                      const std::string& workgroup = {});
// The CPU reference renders strict only: --mode fast with the cpu back end is a usage error (render, report create,
// bench, accuracy), not a strict render labelled fast.
Status checkCpuMode(const std::string& backend, const std::string& mode);
// The options of the GPU back end; a usage error for a bad --workgroup.
Result<render_gpu::GpuOptions> gpuOptions(const std::string& device, const std::string& workgroup);
// The GPU options, after refusing GPU-only options (--device, --workgroup) given with the cpu back end: a usage
// error a command can report before it writes anything.
Result<render_gpu::GpuOptions> checkBackendChoice(const std::string& backend, const std::string& device,
                                                  const std::string& workgroup);

}  // namespace rad::cli
