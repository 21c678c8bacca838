// tools/cmd_accuracy.cpp — `radiance accuracy`: what accuracy costs in time. Sweeps one knob at a time (march steps,
// shadow steps, hit epsilon, strict/fast, debris for cost, the savings) over frames of a trace, timing each knob's
// settings in interleaved rounds, and writes accuracy.json and accuracy.html (the verdicts, error against time with
// the Pareto frontier, error and time per knob, the reference beside the frontier's knee).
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
  bench::TimingPlan timing;
  std::uint32_t debris = 0;  // 0: the trace's own cap
  std::string backend = "gpu";
  std::string device;
  std::string output = std::string(kDefaultOutputRoot) + "/accuracy";
};

// On the CPU back end there is no fast mode to set against strict: "all" leaves the mode knob out, and naming it is a
// usage error.
Result<std::vector<std::string>> splitKnobs(const std::string& list, const std::string& backend) {
  const bool cpu = backend == "cpu";
  if (list == "all") {
    std::vector<std::string> all = bench::accuracyKnobs();
    if (cpu) all.erase(std::remove(all.begin(), all.end(), "mode"), all.end());
    return all;
  }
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
    if (std::find(out.begin(), out.end(), knob) != out.end()) return badInput(fmt::format("knob '{}' is named twice", knob));
    if (cpu && knob == "mode") return badInput("the mode knob needs --backend gpu: the CPU reference renders strict only");
    out.push_back(knob);
    start = comma + 1;
  }
  return out;
}

// The effects knob's bottom line: what each saving saves against the full workload, alone and all together.
void printSavings(const std::vector<bench::AccuracyPoint>& points) {
  const auto full = std::find_if(points.begin(), points.end(),
                                 [](const bench::AccuracyPoint& p) { return p.knob == "effects" && p.value == 0.0; });
  if (full == points.end() || full->ms.median <= 0.0) return;
  for (const bench::AccuracyPoint& p : points) {
    if (p.knob != "effects" || &p == &*full || p.ms.median <= 0.0) continue;
    const double saved = full->ms.median - p.ms.median;
    const std::string noise = bench::indistinguishable(p.ms, full->ms) ? fmt::format(" ({})", bench::sameTimeWords(p.ms, full->ms)) : "";
    fmt::print("{:<28} {} {:>9.2f} ms/frame of {:.2f}: {:.2f}x the speed{}\n", p.label, saved >= 0.0 ? "saves" : "costs",
               std::abs(saved), full->ms.median, full->ms.median / p.ms.median, noise);
  }
}

// Every setting: time (median, min-max, IQR / median, rounds) and error, then the savings and one verdict per knob.
void printTable(const bench::AccuracyReport& r) {
  fmt::print("{:<28} {:>10} {:>17} {:>6} {:>4} {:>12} {:>10} {:>4} {:>8} {:>9} {:>9}\n", "setting", "ms/frame",
             "min-max", "IQR%", "rnd", "HDR mean|e|", "disp mean", "P99", "disp max", "> 1 lvl", "PSNR dB");
  for (const bench::AccuracyPoint& p : r.points) {
    const bench::TimeSpread& t = p.ms;
    const std::string times = fmt::format("{:<28} {:>10.2f} {:>17} {:>5.1f}% {:>4}", p.label, t.median,
                                          fmt::format("{:.2f}-{:.2f}", t.min, t.max), 100.0 * t.spread(), t.ms.size());
    if (p.costOnly) {
      fmt::print("{}   (cost only)\n", times);
      continue;
    }
    const bench::ImageError& e = p.error;
    fmt::print("{} {:>12.3g} {:>10.3f} {:>4} {:>8} {:>8.2f}% {:>9}\n", times, e.hdrMeanAbs, e.displayMeanLevels,
               e.displayP99Levels, e.displayMaxLevels, 100.0 * e.shareOverOneLevel,
               std::isfinite(e.psnr) ? fmt::format("{:.1f}", e.psnr) : "identical");
  }
}

Exit runAccuracy(const AccuracyArgs& a) {
  if (auto s = checkCpuMode(a.backend, a.mode); !s) return report(s.error());
  auto knobs = splitKnobs(a.knobs, a.backend);
  if (!knobs) return report(knobs.error());
  // The default trace is found from anywhere, as `bench` finds the canonical traces.
  std::string tracePath = a.trace;
  if (tracePath == "traces/bench_2.rtrace" && !std::filesystem::exists(tracePath)) {
    tracePath = std::string(RADIANCE_SOURCE_TRACES) + "/bench_2.rtrace";
  }
  auto read = readTraceToRender(tracePath, a.frames, a.debris);
  if (!read) return report(read.error());
  const replay::Trace& trace = read->trace;
  const frame::FrameSet& frames = read->frames;
  auto size = frame::parseSize(a.size);
  if (!size) return report(size.error());
  if (auto s = bench::checkTimingPlan(a.timing); !s) return report(s.error());
  auto renderer = makeRenderer(a.backend, a.device);
  if (!renderer) return report(renderer.error());
  auto reference = makeRenderer("cpu", "");
  if (!reference) return report(reference.error());
  auto outputDir = makeOutputDirectory(a.output);
  if (!outputDir) return report(outputDir.error());
  for (const char* file : {"/accuracy.json", "/accuracy.html"}) {  // a folder in the way fails now, not after the sweep
    if (auto s = checkNotAFolder(a.output + file); !s) return report(s.error());
  }
  warnIfDesync(read->desync, tracePath);

  bench::AccuracyConfig config;
  config.width = size->width;
  config.height = size->height;
  config.ticks = frames.ticks;
  config.timing = a.timing;
  config.knobs = *knobs;
  // The CPU renders strict only; a GPU's everyday mode is fast.
  const std::string mode = a.mode.empty() ? (a.backend == "cpu" ? "strict" : "fast") : a.mode;
  config.baseMode = mode == "strict" ? frame::Accuracy::Strict : frame::Accuracy::Fast;

  InterruptWatch interrupt;  // to the end: a signal while the files are written must not kill the process midway
  std::string lastPhase;
  bench::RunHooks hooks{[&](const bench::Progress& p) {
                          if (p.phase == lastPhase) return;
                          lastPhase = p.phase;
                          std::fprintf(stderr, "accuracy: %s\n", p.phase.c_str());
                        },
                        interrupt.stop()};
  auto result = bench::runAccuracySweep(config, trace, **renderer, **reference, hooks);
  if (!result) return report(result.error());
  result->traceFile = std::filesystem::absolute(tracePath).lexically_normal().string();

  std::vector<std::string> encoded;
  for (const bench::Picture& p : result->pictures) {
    auto png = images::encodePng(p.width, p.height, 3, p.rgb);
    if (!png) return report(png.error());
    encoded.push_back(images::base64(*png));
  }
  // The table is printed whatever the disk says, so that a sweep's numbers are never lost to a write error.
  Status written = writeTextFile(a.output + "/accuracy.json", bench::accuracyJson(*result));
  if (written) written = writeTextFile(a.output + "/accuracy.html", bench::accuracyHtml(*result, encoded));

  printTable(*result);
  printSavings(result->points);
  for (const bench::KnobSummary& k : bench::summarizeAccuracy(*result).knobs) fmt::print("{}\n", k.verdict);
  const std::string ref = result->referenceMs > 0.0
                              ? fmt::format("reference (CPU, {} steps, strict): {:.0f} ms/frame", limits::kReferenceRaySteps, result->referenceMs)
                              : std::string("no reference needed for these knobs (debris is cost only; effects compare with \"effects all\")");
  fmt::print("{}; {:.1f} s in all{}\n", ref, result->wallSeconds, result->complete ? "" : " (INCOMPLETE: stopped early)");
  if (!written) return report(written.error());
  fmt::print("wrote {}/accuracy.json and {}/accuracy.html\n", a.output, a.output);
  return result->complete ? Exit::Ok : Exit::CheckFailed;
}

}  // namespace

void addAccuracyCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<AccuracyArgs>();
  CLI::App* cmd = app.add_subcommand("accuracy", "What accuracy costs in time: sweep one knob at a time against a "
                                                 "1024-step strict reference; JSON + HTML");
  cmd->footer(exitStatuses("stopped early"));
  cmd->add_option("--trace", args->trace, "Trace file (the default, bench_2, is ./traces' or else the source tree's; "
                                          "accuracy.json names the file read)")
      ->capture_default_str();
  cmd->add_option("--frames", args->frames, "Ticks to render: A, or A:B[:STEP]")->capture_default_str();
  cmd->add_option("--size", args->size, "WxH or a preset (480p, 720p, ...)")->capture_default_str();
  cmd->add_option("--knobs", args->knobs, "all, or a comma list of steps, shadow-steps, epsilon, mode, debris, effects "
                                          "(effects: the time each saving saves; the images stay identical)")
      ->capture_default_str();
  cmd->add_option("--debris", args->debris, fmt::format("Re-simulate the trace with this debris cap ({}..{}; 640 for Extreme)",
                                                        limits::kMinDebrisCap, limits::kMaxDebrisCap))
      ->check(CLI::Range(limits::kMinDebrisCap, limits::kMaxDebrisCap));
  cmd->add_option("--mode", args->mode, "Mode of every setting but the mode knob's (default: fast on the GPU, strict on the CPU)")
      ->transform(modeChoice());
  cmd->add_option("--repeats", args->timing.minRounds,
                  fmt::format("Timed rounds at least, 1..{}: each round renders every setting of a knob once, in "
                              "turn (ABC ABC ...), after one untimed pass per setting; the time is the median of the "
                              "rounds", limits::kAccuracyRoundsLimit))
      ->capture_default_str();
  cmd->add_option("--max-repeats", args->timing.maxRounds,
                  fmt::format("Timed rounds at most: --repeats..{}", limits::kAccuracyRoundsLimit))
      ->capture_default_str();
  cmd->add_option("--target-spread", args->timing.targetSpread,
                  "Stop adding rounds once every setting's interquartile range is at most this share of its median: "
                  "above 0, at most 1")
      ->capture_default_str();
  cmd->add_option("--time-limit", args->timing.timeLimitS,
                  fmt::format("Seconds of timed rounds per knob after which no round is added, 0..{} (0: exactly "
                              "--repeats rounds)", limits::kAccuracyMaxTimeLimitS))
      ->capture_default_str();
  cmd->add_option("--backend", args->backend, "gpu or cpu")->transform(backendChoice())->capture_default_str();
  cmd->add_option("--device", args->device, "GPU device: index, name or UUID");
  cmd->add_option("-o,--output", args->output, "Output directory for accuracy.json and accuracy.html (created if missing)")
      ->capture_default_str();
  cmd->callback([&run, args] { run = [args] { return runAccuracy(*args); }; });
}

}  // namespace rad::cli
