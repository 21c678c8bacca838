// tools/cmd_accuracy.cpp — `radiance accuracy`: what accuracy costs in time. Sweeps one knob at a time (march steps,
// shadow steps, hit epsilon, strict/fast, debris for cost) over frames of a trace and writes accuracy.json and
// accuracy.html (error against time, the reference beside a cheap setting and their difference).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli.h"
#include "images.h"
#include "render_args.h"
#include "tools/bench/bench.h"

namespace rad::cli {
namespace {

struct AccuracyArgs {
  std::string trace = "traces/bench_2.rtrace";
  std::string frames = "1000:2000:500";
  std::string size = "128x72";
  std::string knobs = "all";
  std::string mode;
  std::uint32_t repeats = 3;
  std::uint32_t debris = 0;  // 0: the trace's own cap
  std::string backend = "gpu";
  std::string device;
  std::string output = std::string(kDefaultOutputRoot) + "/accuracy";
};

std::string base64(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0u, b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0u;
    const std::uint32_t v = b0 << 16 | b1 << 8 | b2;
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

Result<std::vector<std::string>> splitKnobs(const std::string& list) {
  if (list == "all") return bench::accuracyKnobs();
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string knob = list.substr(start, comma - start);
    const std::vector<std::string> known = bench::accuracyKnobs();
    if (std::find(known.begin(), known.end(), knob) == known.end()) {
      return badInput(fmt::format("unknown knob '{}': choose all or a comma list of steps, shadow-steps, epsilon, mode, "
                                  "debris, effects", knob));
    }
    out.push_back(knob);
    start = comma + 1;
  }
  return out;
}

// The effects knob's bottom line: what each saving saves against the full workload, alone and all together.
void printSavings(const std::vector<bench::AccuracyPoint>& points) {
  const auto full = std::find_if(points.begin(), points.end(),
                                 [](const bench::AccuracyPoint& p) { return p.knob == "effects" && p.value == 0.0; });
  if (full == points.end() || full->msPerFrame <= 0.0) return;
  for (const bench::AccuracyPoint& p : points) {
    if (p.knob != "effects" || &p == &*full || p.msPerFrame <= 0.0) continue;
    const double saved = full->msPerFrame - p.msPerFrame;
    fmt::print("{:<28} {} {:>9.2f} ms/frame of {:.2f}: {:.2f}x the speed\n", p.label, saved >= 0.0 ? "saves" : "costs",
               std::abs(saved), full->msPerFrame, full->msPerFrame / p.msPerFrame);
  }
}

Exit runAccuracy(const AccuracyArgs& a) {
  auto knobs = splitKnobs(a.knobs);
  if (!knobs) return report(knobs.error());
  // The default trace is found from anywhere, as `bench` finds the canonical traces.
  std::string tracePath = a.trace;
  if (tracePath == "traces/bench_2.rtrace" && !std::filesystem::exists(tracePath)) {
    tracePath = std::string(RADIANCE_SOURCE_TRACES) + "/bench_2.rtrace";
  }
  auto trace = replay::readTraceFile(tracePath);
  if (!trace) return report(trace.error());
  if (a.debris != 0) *trace = replay::withDebrisCap(*trace, a.debris);
  auto frames = frame::parseFrames(a.frames, trace->meta.ticks);
  if (!frames) return report(frames.error());
  auto size = frame::parseSize(a.size);
  if (!size) return report(size.error());
  if (a.repeats < 1 || a.repeats > 100) return report(badInput("--repeats must be 1..100"));
  auto renderer = makeRenderer(a.backend, a.device);
  if (!renderer) return report(renderer.error());
  auto reference = makeRenderer("cpu", "");
  if (!reference) return report(reference.error());
  if (auto s = makeOutputDirectory(a.output); !s) return report(s.error());

  bench::AccuracyConfig config;
  config.width = size->width;
  config.height = size->height;
  config.ticks = frames->ticks;
  config.repeats = a.repeats;
  config.knobs = *knobs;
  // The CPU renders strict only; a GPU's everyday mode is fast.
  const std::string mode = a.mode.empty() ? (a.backend == "cpu" ? "strict" : "fast") : a.mode;
  config.baseMode = mode == "strict" ? frame::Accuracy::Strict : frame::Accuracy::Fast;

  auto interrupt = std::make_unique<InterruptWatch>();
  std::string lastPhase;
  bench::RunHooks hooks{[&](const bench::Progress& p) {
                          if (p.phase == lastPhase) return;
                          lastPhase = p.phase;
                          std::fprintf(stderr, "accuracy: %s\n", p.phase.c_str());
                        },
                        interrupt->stop()};
  auto result = bench::runAccuracySweep(config, *trace, **renderer, **reference, hooks);
  interrupt.reset();
  if (!result) return report(result.error());

  std::vector<std::string> encoded;
  for (const bench::Picture& p : result->pictures) {
    auto png = images::encodePng(p.width, p.height, 3, p.rgb);
    if (!png) return report(png.error());
    encoded.push_back(base64(*png));
  }
  if (auto s = writeTextFile(a.output + "/accuracy.json", bench::accuracyJson(*result)); !s) return report(s.error());
  if (auto s = writeTextFile(a.output + "/accuracy.html", bench::accuracyHtml(*result, encoded)); !s) return report(s.error());

  fmt::print("{:<22} {:>10} {:>12} {:>10} {:>8} {:>9} {:>9}\n", "setting", "ms/frame", "HDR mean|e|", "disp mean",
             "disp max", "> 1 lvl", "PSNR dB");
  for (const bench::AccuracyPoint& p : result->points) {
    if (p.costOnly) {
      fmt::print("{:<22} {:>10.2f}   (cost only)\n", p.label, p.msPerFrame);
      continue;
    }
    const bench::ImageError& e = p.error;
    fmt::print("{:<22} {:>10.2f} {:>12.3g} {:>10.3f} {:>8} {:>8.2f}% {:>9}\n", p.label, p.msPerFrame, e.hdrMeanAbs,
               e.displayMeanLevels, e.displayMaxLevels, 100.0 * e.shareOverOneLevel,
               std::isfinite(e.psnr) ? fmt::format("{:.1f}", e.psnr) : "identical");
  }
  printSavings(result->points);
  const std::string ref = result->referenceMs > 0.0
                              ? fmt::format("reference (CPU, {} steps, strict): {:.0f} ms/frame", limits::kReferenceRaySteps, result->referenceMs)
                              : std::string("no reference needed for these knobs (debris is cost only; effects compare with \"effects all\")");
  fmt::print("{}; {:.1f} s in all{}\nwrote {}/accuracy.json and {}/accuracy.html\n", ref, result->wallSeconds,
             result->complete ? "" : " (INCOMPLETE: stopped early)", a.output, a.output);
  return result->complete ? Exit::Ok : Exit::CheckFailed;
}

}  // namespace

void addAccuracyCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<AccuracyArgs>();
  CLI::App* cmd = app.add_subcommand("accuracy", "What accuracy costs in time: sweep one knob at a time against a "
                                                 "1024-step strict reference; JSON + HTML");
  cmd->add_option("--trace", args->trace, "Trace file")->capture_default_str();
  cmd->add_option("--frames", args->frames, "Ticks to render: A, or A:B[:STEP]")->capture_default_str();
  cmd->add_option("--size", args->size, "WxH or a preset (480p, 720p, ...)")->capture_default_str();
  cmd->add_option("--knobs", args->knobs, "all, or a comma list of steps, shadow-steps, epsilon, mode, debris, effects "
                                          "(effects: the time each saving saves; the images stay identical)")
      ->capture_default_str();
  cmd->add_option("--debris", args->debris, fmt::format("Re-simulate the trace with this debris cap ({}..{}; 640 for Extreme)",
                                                        limits::kMinDebrisCap, limits::kMaxDebrisCap))
      ->check(CLI::Range(limits::kMinDebrisCap, limits::kMaxDebrisCap));
  cmd->add_option("--mode", args->mode, "Mode of every setting but the mode knob's (default: fast on the GPU, strict on the CPU)")
      ->check(CLI::IsMember({"strict", "fast"}));
  cmd->add_option("--repeats", args->repeats, "Renders per setting; the time is their median")->capture_default_str();
  cmd->add_option("--backend", args->backend, "gpu or cpu")->check(CLI::IsMember({"cpu", "gpu"}))->capture_default_str();
  cmd->add_option("--device", args->device, "GPU device: index, name or UUID");
  cmd->add_option("-o,--output", args->output, "Output directory for accuracy.json and accuracy.html (created if missing)")
      ->capture_default_str();
  cmd->callback([&run, args] { run = [args] { return runAccuracy(*args); }; });
}

}  // namespace rad::cli
