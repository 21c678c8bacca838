// tools/cmd_render.cpp — `radiance render`: frames of a trace to OpenEXR (linear HDR) and PNG (display), diagnostic
// images on request, and render.json with per-frame hashes, timings and scene counts; with --profile, each frame's
// time per pass and per render stage and the work counted per stage, as a table and in render.json.
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>

#include "base/text.h"
#include "cli.h"
#include "images.h"
#include "render_args.h"
#include "shade/contract.h"

namespace rad::cli {
namespace {

using nlohmann::json;

struct RenderCommandArgs {
  RenderArgs render;
  bool diagnostics = false;
  bool noExr = false;
  bool profile = false;
  std::uint32_t profileRepeats = limits::kProfileRepeats;
  std::string output = std::string(kDefaultOutputRoot) + "/render";
};

// Diagnostic images. Fixed mappings (not per-frame normalisation) so that images of different frames compare.
std::vector<std::uint8_t> depthImage(const frame::Frame& f) {
  std::vector<std::uint8_t> g(f.depth.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const float v = 1.0f - (f.depth[i] - 30.0f) / 60.0f;  // near (30 units) white, far (90) black
    g[i] = static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
  }
  return g;
}

std::vector<std::uint8_t> materialImage(const frame::Frame& f) {
  static constexpr std::uint8_t kPalette[shade::MATERIAL_COUNT][3] = {
      {0, 0, 0}, {40, 80, 160}, {90, 90, 110}, {255, 255, 255}, {80, 220, 255}, {255, 120, 40}, {200, 60, 220}};
  std::vector<std::uint8_t> rgb(f.material.size() * 3);
  for (std::size_t i = 0; i < f.material.size(); ++i) {
    const std::uint8_t m = std::min<std::uint8_t>(f.material[i], shade::MATERIAL_COUNT - 1);
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = kPalette[m][c];
  }
  return rgb;
}

// Steps as a fraction of the budget: black, blue, magenta, orange, white.
std::vector<std::uint8_t> stepsImage(const frame::Frame& f) {
  static constexpr float kRamp[5][3] = {{0, 0, 0}, {20, 40, 200}, {200, 30, 160}, {255, 150, 20}, {255, 255, 255}};
  std::vector<std::uint8_t> rgb(f.steps.size() * 3);
  for (std::size_t i = 0; i < f.steps.size(); ++i) {
    const float t = std::clamp(static_cast<float>(f.steps[i]) / static_cast<float>(std::max(f.maxSteps, 1u)), 0.0f, 1.0f) * 4.0f;
    const int k = std::min(static_cast<int>(t), 3);
    const float w = t - static_cast<float>(k);
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = static_cast<std::uint8_t>(kRamp[k][c] + (kRamp[k + 1][c] - kRamp[k][c]) * w + 0.5f);
  }
  return rgb;
}

// Frame files in dir (frame_NNNNNN*) that this render did not write: an earlier render's, kept (nothing a user put
// there is deleted), but named so that nobody takes them for this one's.
std::size_t countOlderFrameFiles(const std::string& dir, const json& frames) {
  std::set<std::string> written;
  for (const json& f : frames) {
    for (const json& name : f["files"]) written.insert(name.get<std::string>());
  }
  std::size_t older = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && name.rfind("frame_", 0) == 0 && !written.count(name)) ++older;
  }
  return older;
}

// The files a frame gets (its stem frame_NNNNNN + suffix), in the order they are written.
struct FrameFile {
  const char* suffix;
  bool exr;          // skipped with --no-exr
  bool diagnostic;   // only with --diagnostics
  Status (*write)(const std::string& path, const frame::Frame& f);
};
using FramePath = const std::string&;
using FrameIn = const frame::Frame&;
constexpr FrameFile kFrameFiles[] = {
    {".exr", true, false, [](FramePath p, FrameIn f) { return images::writeExr(p, f.width, f.height, 3, f.hdr); }},
    {".png", false, false, [](FramePath p, FrameIn f) { return images::writePng(p, f.width, f.height, 3, f.display); }},
    {"_depth.exr", true, true,
     [](FramePath p, FrameIn f) { return images::writeExr(p, f.width, f.height, 1, f.depth); }},
    {"_depth.png", false, true,
     [](FramePath p, FrameIn f) { return images::writePng(p, f.width, f.height, 1, depthImage(f)); }},
    {"_material.png", false, true,
     [](FramePath p, FrameIn f) { return images::writePng(p, f.width, f.height, 3, materialImage(f)); }},
    {"_steps.png", false, true,
     [](FramePath p, FrameIn f) { return images::writePng(p, f.width, f.height, 3, stepsImage(f)); }},
};

bool writesFile(const FrameFile& file, const RenderCommandArgs& a) {
  return !(file.exr && a.noExr) && !(file.diagnostic && !a.diagnostics);
}

std::string frameStem(const std::string& dir, std::uint32_t tick) { return fmt::format("{}/frame_{:06}", dir, tick); }

// A folder where a frame's file or render.json goes would fail the render midway: refuse it before the work.
Status checkOutputPaths(const std::string& dir, const std::vector<std::uint32_t>& ticks,
                           const RenderCommandArgs& a) {
  for (std::uint32_t tick : ticks) {
    for (const FrameFile& file : kFrameFiles) {
      if (!writesFile(file, a)) continue;
      if (auto s = checkNotAFolder(frameStem(dir, tick) + file.suffix); !s) return s;
    }
  }
  return checkNotAFolder(dir + "/render.json");
}

Status writeFrameFiles(const std::string& dir, const frame::Frame& f, const RenderCommandArgs& a, json& files) {
  for (const FrameFile& file : kFrameFiles) {
    if (!writesFile(file, a)) continue;
    const std::string path = frameStem(dir, f.tick) + file.suffix;
    if (auto s = file.write(path, f); !s) return s;
    files.push_back(std::filesystem::path(path).filename().string());
  }
  return success();
}

// ---- Profile -------------------------------------------------------------------------------------------------------

constexpr const char* kStageTimesNote =
    "stage ms: differences between renders of the frame with the render kernel truncated after each stage (the "
    "fastest of --profile-repeats renders each; the last stage's kernel is the whole one), not in-kernel timestamps, "
    "so a small stage can come out negative (the timer noise of two renders; more --profile-repeats narrow it). "
    "Counts are exact; objects = bricks + debris + balls tested";

std::uint64_t objectsTested(const frame::StageWork& w) {
  return w[shade::COUNT_BRICKS] + w[shade::COUNT_DEBRIS] + w[shade::COUNT_BALLS];
}

// The stages the frame has, each with its times (null where not measured) and counts.
json profileJson(const frame::Profile& p, std::uint32_t lights) {
  json stages = json::array();
  for (std::uint32_t s = 0; s < shade::PROFILE_STAGES; ++s) {
    if (!frame::stageExists(s, lights)) continue;
    json st = {{"stage", frame::stageName(s)},
               {"truncated_ms", p.timed ? json(p.truncatedMs[s]) : json(nullptr)},
               {"ms", p.timed ? json(p.stageMs[s]) : json(nullptr)},
               {"objects_tested", objectsTested(p.work[s])}};
    for (std::uint32_t c = 0; c < shade::PROFILE_COUNTERS; ++c) st[std::string(frame::counterName(c))] = p.work[s][c];
    stages.push_back(st);
  }
  return stages;
}

std::string msText(bool timed, double ms) { return timed ? fmt::format("{:.3f}", ms) : "-"; }

void printProfile(const frame::Frame& f) {
  fmt::print("tick {}: {:.3f} ms;", f.tick, f.milliseconds);
  for (std::size_t k = 0; k < frame::kPassCount; ++k) {
    fmt::print(" {} {:.3f}", frame::passName(static_cast<frame::Pass>(k)), f.passMs[k]);
  }
  fmt::print("\n  {:<13}{:>13}{:>11}{:>9}{:>13}{:>14}{:>12}{:>12}{:>10}{:>13}{:>12}\n", "stage", "truncated ms", "stage ms",
             "rays", "scene evals", "objects", "bricks", "debris", "balls", "cull groups", "grid words");
  const frame::Profile& p = *f.profile;
  for (std::uint32_t s = 0; s < shade::PROFILE_STAGES; ++s) {
    if (!frame::stageExists(s, f.counts.lights)) continue;
    const frame::StageWork& w = p.work[s];
    fmt::print("  {:<13}{:>13}{:>11}{:>9}{:>13}{:>14}{:>12}{:>12}{:>10}{:>13}{:>12}\n", frame::stageName(s),
               msText(p.timed, p.truncatedMs[s]), msText(p.timed, p.stageMs[s]), w[shade::COUNT_RAYS],
               w[shade::COUNT_SCENE_EVALS], objectsTested(w), w[shade::COUNT_BRICKS], w[shade::COUNT_DEBRIS],
               w[shade::COUNT_BALLS], w[shade::COUNT_CULL_GROUPS], w[shade::COUNT_GRID_WORDS]);
  }
  if (!p.kernel.empty()) {
    fmt::print("  render kernel, as the driver compiled it:");
    for (const frame::KernelStatistic& k : p.kernel) fmt::print(" {} {};", k.name, k.value);
    fmt::print("\n");
  }
}

Exit runRender(const RenderCommandArgs& a) {
  if (auto s = checkCpuMode(a.render.backend, a.render.mode); !s) return report(s.error());
  auto job = prepareRenderJob(a.render);
  if (!job) return report(job.error());
  job->options.diagnostics = a.diagnostics;
  job->options.profile = a.profile;
  job->options.profileRepeats = a.profileRepeats;
  auto renderer = makeRenderer(a.render.backend, a.render.device, a.render.workgroup);
  if (!renderer) return report(renderer.error());
  auto outputDir = makeOutputDirectory(a.output);
  if (!outputDir) return report(outputDir.error());
  if (auto s = checkOutputPaths(a.output, job->frames.ticks, a); !s) return report(s.error());
  warnIfDesync(job->desync, a.render.trace);

  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const std::size_t total = job->frames.ticks.size();
  json frames = json::array();
  double totalMs = 0.0;
  const auto start = std::chrono::steady_clock::now();
  if (a.profile) fmt::print("{}\n", kStageTimesNote);
  // Ctrl-C: the frame in hand is written, then the render stops and render.json lists what was written.
  InterruptWatch interrupt;
  bool stoppedByUser = false;
  const Status rendered = (*renderer)->render(job->trace, job->frames, job->options, [&](const frame::Frame& f) -> Status {
    json files = json::array();
    if (auto s = writeFrameFiles(a.output, f, a, files); !s) return s;
    totalMs += f.milliseconds;
    frames.push_back({{"tick", f.tick}, {"hdr_hash", hex(frame::hashHdr(f))}, {"display_hash", hex(frame::hashDisplay(f))},
                      {"ms", f.milliseconds}, {"rays", f.rays}, {"scene_evals", f.evals}, {"max_steps", f.maxSteps},
                      {"bricks", f.counts.bricks}, {"balls", f.counts.balls}, {"debris", f.counts.debris},
                      {"ball_lights", f.counts.lights}, {"files", files}});
    if (f.profile) {
      frames.back()["passes_ms"] = frame::byPassName(f.passMs);
      frames.back()["stages"] = profileJson(*f.profile, f.counts.lights);
      json kernel = json::array();
      for (const frame::KernelStatistic& k : f.profile->kernel) {
        kernel.push_back({{"name", k.name}, {"value", k.value}, {"description", k.description}});
      }
      frames.back()["kernel_statistics"] = kernel;
      if (tty) std::fprintf(stderr, "\r");
      printProfile(f);
    }
    if (tty) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double perFrame = elapsed / static_cast<double>(frames.size());
      std::fprintf(stderr, "\rframe %zu/%zu (tick %u): %.0f ms, ETA %.0f s   ", frames.size(), total, f.tick,
                   f.milliseconds, perFrame * static_cast<double>(total - frames.size()));
      std::fflush(stderr);
    }
    if (interrupt.stop()->load() && frames.size() < total) {
      stoppedByUser = true;
      return checkFailed(fmt::format("stopped ({})", interrupt.reason()));
    }
    return success();
  });
  if (tty) std::fprintf(stderr, "\n");
  // A render that failed midway (a file that could not be written, a device lost) still lists what it wrote.
  const bool failed = !rendered && !stoppedByUser;

  const auto& o = job->options;
  const json summary = {
      {"trace", a.render.trace},
      {"trace_name", job->trace.meta.name},
      {"final_hash", job->trace.hashes.empty() ? std::string() : hex(job->trace.hashes.back().whole)},
      {"trace_desync", job->desync ? json(replay::describe(*job->desync)) : json(nullptr)},
      {"backend", (*renderer)->name()},
      {"mode", frame::accuracyName(o.accuracy)},
      {"width", o.width},
      {"height", o.height},
      {"steps", o.steps ? json(*o.steps) : json("trace")},
      {"shadow_steps", o.shadowSteps},
      {"hit_epsilon", o.hitEpsilon},
      {"effects", frame::effectsName(o.savings)},
      {"profile", a.profile ? json(kStageTimesNote) : json(nullptr)},
      {"frames", frames},
      {"complete", rendered.ok()},
      {"total_ms", totalMs},
      {"build", {{"version", RADIANCE_VERSION}, {"type", RADIANCE_BUILD_TYPE}}},
  };
  const std::string text = summary.dump(2) + "\n";
  const Status written = writeTextFile(a.output + "/render.json", text);
  if (failed) {
    if (written) {
      fmt::print(stderr, "radiance: {}/render.json lists the {} written before the error\n", a.output,
                 counted(frames.size(), "frame"));
    }
    return report(rendered.error());
  }
  if (!written) return report(written.error());
  if (stoppedByUser) {
    fmt::print(stderr, "radiance: stopped ({}) after {} of {}; {}/render.json lists them\n", interrupt.reason(),
               counted(frames.size(), "frame"), total, a.output);
    return Exit::CheckFailed;
  }
  // The frames' own times (GPU timestamps, or the CPU's render passes), not the command's wall time, which also
  // holds start-up, simulation, profile renders and file writing.
  fmt::print("rendered {} of {} at {}x{} on {}: {:.1f} ms/frame of {} time ({:.2f} s in all); wrote {}/render.json\n",
             counted(total, "frame"), withoutControls(job->trace.meta.name), o.width, o.height, (*renderer)->name(),
             total ? totalMs / static_cast<double>(total) : 0.0, (*renderer)->timesOnGpu() ? "GPU" : "render",
             totalMs / 1000.0, a.output);
  if (const std::size_t older = countOlderFrameFiles(a.output, frames)) {
    fmt::print(stderr, "note: {} holds {} from an earlier render, kept; render.json lists this render's\n", a.output,
               counted(older, "frame file"));
  }
  return Exit::Ok;
}

}  // namespace

void addRenderCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<RenderCommandArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render frames of a trace to OpenEXR (HDR) and PNG, with render.json");
  cmd->footer(exitStatuses("stopped early (the frames written are listed)"));
  addRenderOptions(cmd, args->render);
  addBackendOptions(cmd, args->render);
  cmd->add_flag("--diagnostics", args->diagnostics, "Also write depth, material and march-step heat-map images");
  cmd->add_flag("--no-exr", args->noExr, "Skip the OpenEXR files (PNG and JSON only)");
  CLI::Option* profile = cmd->add_flag("--profile", args->profile,
                                       "Time every pass and every stage of the render kernel, count each stage's "
                                       "work; print a table per frame and add it to render.json (see docs/PERFORMANCE.md)");
  cmd->add_option("--profile-repeats", args->profileRepeats, "With --profile: renders per truncated kernel (the fastest counts)")
      ->check(CLI::Range(1u, limits::kMaxProfileRepeats))
      ->needs(profile)  // alone it would change nothing, silently
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "Output directory (created if missing)")->capture_default_str();
  cmd->callback([&run, args] { run = [args] { return runRender(*args); }; });
}

}  // namespace rad::cli
