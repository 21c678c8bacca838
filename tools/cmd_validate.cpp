// tools/cmd_validate.cpp — `radiance validate`: render frames on the CPU reference and on the GPU and compare them.
//
// Strict mode's tolerance is zero: every HDR bit and every display byte must match. Fast mode (native GPU arithmetic)
// passes within documented bounds: no NaN or infinity, at most 1 % of pixels off by more than one 8-bit level, and a
// mean error of at most 0.5 levels. Exit status 1 when a frame is out of tolerance, or when Ctrl-C (SIGTERM, SIGHUP)
// stopped the comparison early: what was compared is reported and written, marked incomplete.
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include <unistd.h>

#include "base/text.h"
#include "cli.h"
#include "images.h"
#include "render_args.h"

namespace rad::cli {
namespace {

using nlohmann::json;

struct ValidateArgs {
  RenderArgs render;
  std::string jsonPath;
  std::string heatmaps;
};

bool withinTolerance(const frame::FrameDiff& d, frame::Accuracy mode) {
  if (mode == frame::Accuracy::Strict) return d.identical();
  const double share = d.pixels ? static_cast<double>(d.displayOverOneLevel) / static_cast<double>(d.pixels) : 0.0;
  return d.nonFinite == 0 && share <= limits::kFastMaxShareOverOneLevel && d.displayMeanLevels <= limits::kFastMaxMeanLevels;
}

Exit runValidate(const ValidateArgs& a) {
  auto job = prepareRenderJob(a.render);
  if (!job) return report(job.error());
  warnIfDesync(job->desync, a.render.trace);  // the renderers still compare: both show the same (this build's) game
  job->options.diagnostics = true;  // depth, material and steps tell a march divergence from a shading one
  std::optional<OutputDirectory> heatmapsDir;  // removed again if the run fails before writing into it
  if (!a.heatmaps.empty()) {
    auto made = makeOutputDirectory(a.heatmaps);
    if (!made) return report(made.error());
    heatmapsDir.emplace(std::move(*made));
  }
  if (!a.jsonPath.empty()) {  // before rendering (and after the heat maps' folder, which it may lie in)
    if (auto s = checkOutputFile(a.jsonPath); !s) return report(s.error());
  }
  auto cpu = makeRenderer("cpu", "");
  if (!cpu) return report(cpu.error());
  auto gpu = makeRenderer("gpu", a.render.device);
  if (!gpu) return report(gpu.error());

  // Ctrl-C, SIGTERM or SIGHUP: the frame in hand is finished, no later one is rendered, and the summary (and --json)
  // covers the frames compared so far, marked incomplete.
  InterruptWatch interrupt;
  const std::size_t total = job->frames.ticks.size();
  const auto stopRequested = [&](std::size_t done) { return interrupt.stop()->load() && done < total; };
  bool stoppedByUser = false;
  std::map<std::uint32_t, frame::Frame> reference;
  frame::RenderOptions cpuOptions = job->options;
  cpuOptions.accuracy = frame::Accuracy::Strict;  // the reference is always strict
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (auto s = (*cpu)->render(job->trace, job->frames, cpuOptions, [&](const frame::Frame& f) -> Status {
        reference.emplace(f.tick, f);
        if (tty) std::fprintf(stderr, "\rCPU reference: frame %zu/%zu (tick %u)   ", reference.size(), total, f.tick);
        if (tty && reference.size() == total) std::fprintf(stderr, "\n");
        if (stopRequested(reference.size())) return checkFailed("stopped");
        return success();
      }); !s) {
    if (!interrupt.stop()->load()) return report(s.error());
    stoppedByUser = true;
  }

  const frame::Accuracy mode = job->options.accuracy;
  json frames = json::array();
  int failures = 0;
  const Status rendered = stoppedByUser ? success() :
      (*gpu)->render(job->trace, job->frames, job->options, [&](const frame::Frame& f) -> Status {
    const frame::FrameDiff d = frame::compareFrames(reference.at(f.tick), f);
    const bool ok = withinTolerance(d, mode);
    failures += ok ? 0 : 1;
    fmt::print("tick {:>5}: {} of {} pixels differ (HDR max |d| {:.3g}, max {} ulp, {} non-finite; display max {} "
               "levels, mean {:.3f}, {} over one level) {}\n",
               f.tick, d.hdrDifferingPixels, d.pixels, d.hdrMaxAbs, d.hdrMaxUlp, d.nonFinite, d.displayMaxLevels,
               d.displayMeanLevels, d.displayOverOneLevel, ok ? (d.identical() ? "bit-exact" : "within bounds") : "FAIL");
    if (!d.identical()) {
      fmt::print("            first differing pixel (HDR) ({}, {}); primary rays: {} differ in steps, {} in material, {} in "
                 "depth\n",
                 d.firstDifferingPixel % f.width, d.firstDifferingPixel / f.width, d.stepsDiffering, d.materialDiffering,
                 d.depthDiffering);
    }
    json files = json::array();
    if (!a.heatmaps.empty()) {
      const std::string path = fmt::format("{}/diff_{:06}.png", a.heatmaps, f.tick);
      if (auto s = images::writePng(path, f.width, f.height, 3, frame::ulpHeatmap(d.ulpMap)); !s) return s;
      files.push_back(path);
    }
    frames.push_back({{"tick", f.tick}, {"pixels", d.pixels}, {"hdr_differing_pixels", d.hdrDifferingPixels},
                      {"hdr_max_abs", d.hdrMaxAbs}, {"hdr_max_ulp", d.hdrMaxUlp}, {"non_finite", d.nonFinite},
                      {"display_differing_pixels", d.displayDifferingPixels}, {"display_max_levels", d.displayMaxLevels},
                      {"display_mean_levels", d.displayMeanLevels}, {"display_over_one_level", d.displayOverOneLevel},
                      {"steps_differing", d.stepsDiffering}, {"material_differing", d.materialDiffering},
                      {"depth_differing", d.depthDiffering},
                      {"cpu_hdr_hash", hex(frame::hashHdr(reference.at(f.tick)))}, {"gpu_hdr_hash", hex(frame::hashHdr(f))},
                      {"cpu_ms", reference.at(f.tick).milliseconds}, {"gpu_ms", f.milliseconds},
                      {"within_tolerance", ok}, {"heatmaps", files}});
    if (stopRequested(frames.size())) return checkFailed("stopped");
    return success();
  });
  if (!rendered && !interrupt.stop()->load()) return report(rendered.error());
  stoppedByUser = stoppedByUser || !rendered;

  const json summary = {{"trace", a.render.trace}, {"mode", frame::accuracyName(mode)}, {"reference", (*cpu)->name()},
                        {"device", (*gpu)->name()}, {"width", job->options.width}, {"height", job->options.height},
                        {"frames", frames}, {"failures", failures}, {"passed", failures == 0 && !stoppedByUser},
                        {"complete", !stoppedByUser},
                        {"fast_bounds", {{"max_share_over_one_level", limits::kFastMaxShareOverOneLevel},
                                         {"max_mean_levels", limits::kFastMaxMeanLevels}}}};
  if (!a.jsonPath.empty()) {
    const std::string text = summary.dump(2) + "\n";
    if (auto s = writeTextFile(a.jsonPath, text); !s) {
      return report(s.error());
    }
  }
  const std::string verdict = failures > 0 ?
      fmt::format("FAIL ({} out of tolerance)", counted(static_cast<std::size_t>(failures), "frame")) :
      !stoppedByUser ? std::string("PASS") :
      frames.empty() ? std::string("NOT FINISHED (no frame compared)") :
                       std::string("NOT FINISHED (every frame compared is within tolerance)");
  fmt::print("{}: {}, {} mode on {}: {}\n", a.render.trace, counted(frames.size(), "frame"), frame::accuracyName(mode),
             (*gpu)->name(), verdict);
  if (!a.heatmaps.empty() && !frames.empty()) fmt::print("heat maps in {}/\n", a.heatmaps);
  if (!a.jsonPath.empty()) fmt::print("wrote {}\n", a.jsonPath);
  if (stoppedByUser && frames.empty()) {
    if (tty) std::fprintf(stderr, "\n");
    fmt::print(stderr, "radiance: stopped ({}) while the CPU reference rendered ({} of {}): no frame compared\n",
               interrupt.reason(), counted(reference.size(), "frame"), total);
    return Exit::CheckFailed;
  }
  if (stoppedByUser) {
    fmt::print(stderr, "radiance: stopped ({}) after {} of {} compared\n", interrupt.reason(),
               counted(frames.size(), "frame"), total);
    return Exit::CheckFailed;
  }
  return failures == 0 ? Exit::Ok : Exit::CheckFailed;
}

}  // namespace

void addValidateCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Render frames on the CPU reference and the GPU and compare them (strict: zero differing bits)");
  cmd->footer(exitStatuses("a frame is out of tolerance, or stopped early"));
  addRenderOptions(cmd, args->render);
  cmd->add_option("--device", args->render.device, "GPU device: index, name or UUID (see `radiance devices`)");
  cmd->add_option("--json", args->jsonPath, "Write a JSON summary here");
  cmd->add_option("--heatmaps", args->heatmaps, fmt::format("Write per-frame difference heat maps (PNG) into this "
                                                            "directory (given without one: {}/heatmaps)", kDefaultOutputRoot))
      ->expected(0, 1)
      ->default_str(std::string(kDefaultOutputRoot) + "/heatmaps");
  cmd->callback([&run, args] { run = [args] { return runValidate(*args); }; });
}

}  // namespace rad::cli
