// tools/cmd_bench.cpp — `radiance bench` (the benchmark of docs/RULES.md ("The benchmark")) and `radiance score` (re-scores any telemetry
// CSV with the same rules).
//
// bench: a progress line while it runs, a one-screen summary at the end, and three files in the output directory
// (benchmark_<time>.json, .csv, .html). Ctrl-C stops after the current frame and still writes them, marked
// incomplete; a second Ctrl-C ends the process at once. Exit statuses: cli::exitStatuses where the command is declared
// (below), and runBench's last line.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

#include "base/text.h"
#include "tools/bench/bench.h"
#include "tools/play/play.h"
#include "cli.h"
#include "render_args.h"
#include "render_cpu/render_cpu.h"
#include "render_gpu/render_gpu.h"

namespace rad::cli {
namespace {

// ---- bench -------------------------------------------------------------------------------------------------------

struct BenchArgs {
  std::string preset = "default";
  std::string size;
  // Given or not: a preset's value stands unless the option names another.
  std::optional<std::int64_t> debris, steps, runs, frameStep, verifyFrames;
  std::string backend = "gpu";
  std::string device;
  std::string workgroup;
  std::string mode;  // empty: fast on the GPU; the CPU reference renders strict only
  std::string effects = "all";
  std::string traces = "traces";
  std::string writeReference;  // strict: write the run's frame hashes as a reference list (tools/bench/reference.h)
  std::string output = kDefaultOutputRoot;
};

// A count given on the command line replaces the preset's; a negative one is refused (checkSettings bounds the rest).
Status overrideCount(const std::optional<std::int64_t>& given, const char* option, std::uint32_t& value) {
  if (!given) return success();
  if (*given < 0) return badInput(fmt::format("{} must be a whole number, 0 or more, not {}", option, *given));
  if (*given > std::int64_t{UINT32_MAX}) {
    return badInput(fmt::format("{} must be a whole number below 2^32, not {}", option, *given));
  }
  value = static_cast<std::uint32_t>(*given);
  return success();
}

Result<bench::Settings> settingsFrom(const BenchArgs& a) {
  auto s = bench::presetSettings(a.preset);
  if (!s) return s.error();
  if (!a.size.empty()) {
    auto size = frame::parseSize(a.size);
    if (!size) return size.error();
    s->width = size->width;
    s->height = size->height;
  }
  if (auto st = overrideCount(a.debris, "--debris", s->debris); !st) return st.error();
  if (auto st = overrideCount(a.steps, "--steps", s->steps); !st) return st.error();
  if (auto st = overrideCount(a.runs, "--runs", s->runs); !st) return st.error();
  if (auto st = overrideCount(a.frameStep, "--frame-step", s->frameStep); !st) return st.error();
  if (auto st = overrideCount(a.verifyFrames, "--verify-frames", s->verifyFrames); !st) return st.error();
  if (auto st = checkCpuMode(a.backend, a.mode); !st) return st.error();
  const bool strict = a.mode == "strict" || (a.mode.empty() && a.backend == "cpu");
  s->accuracy = strict ? frame::Accuracy::Strict : frame::Accuracy::Fast;
  s->savings = frame::savingsOf(a.effects);
  if (auto st = bench::checkSettings(*s); !st) return st.error();
  return s;
}

// Progress on one rewritten line on a terminal; elsewhere (CI logs) a line every 10 s and at every phase change.
class ProgressLine {
 public:
  ProgressLine() : tty_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(const bench::Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    const bool newPhase = p.phase != phase_;
    if (!tty_ && !newPhase && p.frame != p.frames && now - last_ < std::chrono::seconds(10)) return;
    last_ = now;
    phase_ = p.phase;
    std::fprintf(stderr, "%s%-34s frame %5u/%-5u %8.2f FPS%s", tty_ ? "\r" : "", p.phase.c_str(), p.frame, p.frames,
                 p.fpsSoFar, tty_ ? "   " : "\n");
    std::fflush(stderr);
  }
  void finish() {
    if (tty_ && !phase_.empty()) std::fprintf(stderr, "\n");
  }

 private:
  bool tty_;
  std::string phase_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

// ---- Shared with the play window's benchmark (declared in tools/play/play.h) ---------------------------------------

std::unique_ptr<frame::Renderer> makeBenchReference() { return render_cpu::makeCpuRenderer(); }

bench::Environment benchEnvironment(const render_gpu::DeviceInfo* gpu) {
  bench::Environment env;
  const replay::BuildInfo build = currentBuild();
  env.build = fmt::format("radiance {} ({}, {})", build.version, build.compiler, build.buildType);
  env.machine = build.machine;
  if (gpu != nullptr) {
    env.device = gpu->name;
    env.driver = fmt::format("{} {}", gpu->driverName, gpu->driverInfo);
    env.vulkanVersion = gpu->apiVersion;
  } else {
    env.device = build.machine;
    env.driver = "CPU reference (oneTBB)";
  }
  return env;
}

void setBenchEnvironment(bench::BenchResult& r, const bench::Environment& env) {
  r.environment.device = env.device;
  r.environment.driver = env.driver;
  r.environment.vulkanVersion = env.vulkanVersion;
  r.environment.build = env.build;
  r.environment.machine = env.machine;
}

std::string benchTracesDir(const std::string& requested) {
  if (requested == "traces" && !std::filesystem::exists("traces/bench_1.rtrace")) return RADIANCE_SOURCE_TRACES;
  return requested;
}

void printBenchSummary(const bench::BenchResult& r, const std::string& reportPath) {
  const bench::Settings& s = r.settings;
  fmt::print("\nRadiance benchmark — preset {}: {}x{}, {} debris, {} steps, {} run{}, {} mode, effects {}{}\n",
             bench::presetLabel(s),
             s.width, s.height, s.debris, s.steps, s.runs, s.runs == 1 ? "" : "s", frame::accuracyName(s.accuracy),
             frame::effectsName(s.savings), r.complete ? "" : "  [INCOMPLETE: stopped early]");
  fmt::print("Device: {}\n", r.environment.backend);
  fmt::print("  {:<18} {:>7} {:>8} {:>8} {:>8} {:>8} {:>9} {:>9} {:>5} {:>8} {:>8}\n", "", "samples", "avg FPS",
             "median", "min", "max", "clean min", "clean max", "outl.", "1% low", "0.1% low");
  const auto row = [](const bench::Stats& st, const std::string& label) {
    fmt::print("  {:<18} {:>7} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.2f} {:>9.2f} {:>5} {:>8.2f} {:>8.2f}\n", label,
               st.samples, st.avgFps, st.medianFps, st.minFps, st.maxFps, st.cleanedMinFps, st.cleanedMaxFps,
               st.outliers, st.low1Fps, st.low01Fps);
  };
  for (const bench::Stats& st : r.scored.runs) {
    const std::string trace = st.run >= 1 && st.run <= r.traces.size() ? r.traces[st.run - 1].name : "";
    row(st, fmt::format("run {} {}", st.run, trace));
  }
  row(r.scored.overall, "overall");
  // The CPU reference's times are wall-clock ms of its passes, not GPU time.
  const char* clock = r.environment.gpuClock ? "GPU" : "CPU";
  fmt::print("{} ms per frame: p50 {:.2f}, p95 {:.2f}, p99 {:.2f}\n", clock, r.scored.overall.gpuMsP50,
             r.scored.overall.gpuMsP95, r.scored.overall.gpuMsP99);
  if (!r.rescored) {
    fmt::print("{} ms per pass (p50):", clock);
    for (std::size_t k = 0; k < frame::kPassCount; ++k) {
      fmt::print(" {} {:.3f}", frame::passName(static_cast<frame::Pass>(k)), r.scored.overall.passMsP50[k]);
    }
    fmt::print("\n");
  }
  fmt::print("Stability (worst run / best run): {}\n", bench::stabilityText(r.scored));
  for (const std::string& w : bench::scoreWarnings(r.scored)) fmt::print("WARNING: {}\n", w);
  if (r.verifications.empty() || r.verified()) {
    fmt::print("Verification: {}\n", bench::verificationText(r));
  } else {  // a line per frame that differs, where the files list them in one
    for (const bench::Verification& v : r.verifications) {
      if (!v.identical()) fmt::print("Verification: run {} tick {} DIFFERS from the CPU reference\n", v.run, v.tick);
    }
  }
  for (const std::string& line : bench::referenceSummary(r)) fmt::print("Verification: {}\n", line);
  fmt::print("SCORE: {:.0f}{}  ({:.1f} s)\n", r.scored.overall.score, r.complete ? "" : " (incomplete)", r.wallSeconds);
  fmt::print("Report: {}\n", reportPath.empty() ? "not written (the error follows)" : reportPath);
}

namespace {
// The result set's name: benchmark_<date>_<time> from the start time, with _2, _3, ... where a benchmark that started
// in the same second (another process into the same folder, or an earlier run) holds it. The name is claimed by
// creating its JSON exclusively, so that two processes cannot both take it; the claim is then replaced whole by the
// real file.
Result<std::string> claimResultName(const std::string& dir, const std::string& stem) {
  for (int n = 1; n < 1000; ++n) {
    const std::string base = n == 1 ? dir + "/" + stem : fmt::format("{}/{}_{}", dir, stem, n);
    std::error_code ec;
    if (std::filesystem::exists(base + ".csv", ec) || std::filesystem::exists(base + ".html", ec)) continue;
    const int fd = ::open((base + ".json").c_str(), O_CREAT | O_EXCL | O_WRONLY, 0644);
    if (fd >= 0) {
      ::close(fd);
      return base;
    }
    if (errno == EEXIST) continue;
    const std::string why = fmt::format("{}.json: cannot write there: {}", base, std::strerror(errno));
    return errno == ENOSPC || errno == EDQUOT ? environmentError(why) : badInput(why);
  }
  return badInput(fmt::format("{}: a thousand benchmarks of the same second are there already", dir));
}
}  // namespace

Status writeBenchResults(const bench::BenchResult& r, const std::string& dir, std::string& reportPath) {
  reportPath.clear();
  // The texts first, so that nothing between the claim and the writes can fail or take long.
  const std::pair<const char*, std::string> texts[] = {{".json", bench::resultJson(r)},
                                                       {".csv", bench::formatTelemetryCsv(r.samples, r.scored.flags)},
                                                       {".html", bench::reportHtml(r)}};
  auto base = claimResultName(dir, bench::resultBaseName(r));
  if (!base) return base.error();
  // The three files are one result: where one cannot be written (a full disk), none is left behind.
  for (const auto& [extension, text] : texts) {
    if (auto s = writeTextFile(*base + extension, text); !s) {
      for (const auto& [written, unused] : texts) std::remove((*base + written).c_str());
      return s;
    }
  }
  reportPath = *base + ".html";
  return success();
}

namespace {

Exit runBench(const BenchArgs& a) {
  auto settings = settingsFrom(a);
  if (!settings) return report(settings.error());
  if (!a.writeReference.empty() && !bench::hashesFrames(*settings)) {
    return report(badInput("--write-reference needs --mode strict (fast frames are not exact)"));
  }
  auto options = checkBackendChoice(a.backend, a.device, a.workgroup);
  if (!options) return report(options.error());
  if (!a.writeReference.empty()) {
    if (auto s = checkOutputFile(a.writeReference); !s) return report(s.error());
  }
  const std::string traces = benchTracesDir(a.traces);
  if (a.writeReference.empty()) {  // a generator replaces the list, so a damaged one does not stop it
    if (auto s = bench::checkReferenceReadable(*settings, traces); !s) return report(s.error());
  }
  auto outputDir = makeOutputDirectory(a.output);
  if (!outputDir) return report(outputDir.error());
  if (const std::uint32_t perRun = settings->framesPerRun(); settings->verifyFrames > perRun) {
    fmt::print(stderr, "note: --verify-frames {} is more than a run renders: all {} of each run are verified\n",
               settings->verifyFrames, counted(perRun, "frame"));
  }
  bench::Environment env;
  std::unique_ptr<frame::Renderer> renderer;
  if (a.backend == "gpu") {
    auto gpu = render_gpu::makeGpuRenderer(*options);
    if (!gpu) return report(gpu.error());
    env = benchEnvironment(&(*gpu)->device());
    // A shape other than the default is a tuning run: the result says so where it names the device.
    if (options->workgroup != render_gpu::Workgroup{}) {
      env.device += fmt::format(" (workgroup {}x{})", options->workgroup.width, options->workgroup.height);
    }
    renderer = std::move(*gpu);
  } else {
    renderer = render_cpu::makeCpuRenderer();
    env = benchEnvironment(nullptr);
  }
  std::unique_ptr<frame::Renderer> reference = makeBenchReference();

  ProgressLine progress;
  InterruptWatch interrupt;  // to the end: a signal while the files are written must not kill the process midway
  bench::RunHooks hooks{[&](const bench::Progress& p) { progress(p); }, interrupt.stop()};
  auto result = bench::runBenchmark(*settings, traces, *renderer, *reference, hooks);
  progress.finish();
  if (!result) return report(result.error());
  setBenchEnvironment(*result, env);

  std::string reportPath;
  const Status written = writeBenchResults(*result, a.output, reportPath);
  printBenchSummary(*result, reportPath);  // a full disk must not hide the score: it is shown, then the error
  std::fflush(stdout);                      // before the error on stderr, also where both go to one file
  if (!written) return report(written.error());
  if (!a.writeReference.empty()) {  // the generator: a GPU's frames are cross-checked on the CPU reference first
    auto list = bench::makeReferenceList(*result, traces, *reference,
                                         {[&](const bench::Progress& p) { progress(p); }, interrupt.stop()},
                                         a.backend == "gpu");
    progress.finish();
    if (!list) return report(list.error());
    if (auto s = writeTextFile(a.writeReference, *list); !s) return report(s.error());
    fmt::print("Reference list: {} ({})\n", a.writeReference, counted(result->frameHashes.size(), "frame"));
  }
  // Exit 1 for a run stopped early or a checked frame that differs. A run without checks (--verify-frames 0 in fast
  // mode, which has no reference list) says "not verified" and exits 0: nothing was found wrong, as asked.
  const bool unchecked = result->settings.verifyFrames == 0 && result->reference.agrees();
  return result->complete && (result->verified() || unchecked || !a.writeReference.empty()) ? Exit::Ok
                                                                                             : Exit::CheckFailed;
}

// ---- score -------------------------------------------------------------------------------------------------------

struct ScoreArgs {
  std::string telemetry, size;
  std::optional<std::string> html;  // given, even as "", means: write one there
  bool json = false;
};

constexpr std::uintmax_t kMaxTelemetryBytes = 256u << 20;

Result<std::string> readText(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) return badInput(fmt::format("{}: cannot read ({})", path, ec.message()));
  if (bytes > kMaxTelemetryBytes) return badInput(fmt::format("{}: {} bytes is too large for a telemetry file", path, bytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) return badInput(fmt::format("{}: cannot open", path));
  return std::string{std::istreambuf_iterator<char>(in), {}};
}

// A size, or a benchmark preset's (quick: 96x54): the telemetry of `bench --preset quick` re-scores with its name.
Result<frame::Size> telemetrySize(const std::string& text) {
  auto size = frame::parseSize(text);
  if (size) return size;
  auto preset = bench::presetSettings(text);
  if (!preset) {
    return badInput(fmt::format("{}, or a benchmark preset (quick, default, rtx5090, extreme)", size.error().message));
  }
  return frame::Size{preset->width, preset->height};
}

Exit runScore(const ScoreArgs& a) {
  auto size = telemetrySize(a.size);
  if (!size) return report(size.error());
  if (a.html) {
    if (auto s = checkOutputFile(*a.html); !s) return report(s.error());
  }
  auto text = readText(a.telemetry);
  if (!text) return report(text.error());
  auto samples = bench::parseTelemetryCsv(*text);
  if (!samples) return report(Error{samples.error().exit, a.telemetry + ": " + samples.error().message});
  bench::BenchResult r;
  r.rescored = true;
  r.settings.preset = "re-scored from " + a.telemetry;
  r.settings.width = size->width;
  r.settings.height = size->height;
  r.samples = std::move(*samples);
  r.scored = bench::scoreSamples(r.samples, size->width, size->height);
  r.settings.runs = static_cast<std::uint32_t>(r.scored.runs.size());
  r.environment.backend = "(from the telemetry file)";
  if (a.html) {
    if (auto s = writeTextFile(*a.html, bench::reportHtml(r)); !s) return report(s.error());
  }
  if (a.json) {
    fmt::print("{}", bench::resultJson(r));
  } else {
    const bench::Stats& o = r.scored.overall;
    fmt::print("{}: {} in {}, {}; cleaned average {:.3f} FPS; stability {}\nscore {:.3f}\n", a.telemetry,
               counted(o.samples, "sample"), counted(r.scored.runs.size(), "run"), counted(o.outliers, "outlier"),
               o.cleanedAvgFps, bench::stabilityText(r.scored), o.score);
    for (const std::string& w : bench::scoreWarnings(r.scored)) fmt::print("WARNING: {}\n", w);
    if (a.html) fmt::print("Report: {}\n", *a.html);
  }
  return Exit::Ok;
}

}  // namespace

void addBenchCommands(CLI::App& app, Runner& run) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "The benchmark: warm-up, 1 or 4 measured runs of the canonical traces, score, JSON + CSV + HTML report");
  cmd->footer(exitStatuses("stopped early, a verified frame differs from the CPU reference or the shipped list, or a "
                           "canonical trace does not replay as recorded"));
  cmd->add_option("--preset", args->preset, "default (480p, 80 debris), rtx5090 (720p), extreme (1080p, 640 debris, "
                                            "every 6th tick) or quick (96x54, about three minutes on lavapipe with 2 cores)")
      ->capture_default_str();
  cmd->add_option("--size", args->size, "Override the preset's size: WxH or 480p, 720p, 1080p, 2.5k, 4k");
  cmd->add_option("--debris", args->debris, fmt::format("Override the debris cap: 0 or {}..{}", limits::kMinDebrisCap,
                                                        limits::kMaxDebrisCap));
  cmd->add_option("--steps", args->steps, fmt::format("Override the march steps: {}..{}", limits::kMinRaySteps,
                                                      limits::kMaxRaySteps));
  cmd->add_option("--runs", args->runs, "Measured runs: 1 (single, the default) or 4 (multi)");
  cmd->add_option("--frame-step", args->frameStep, "Render every k-th tick: 1, 2, 3 or 6 (default: the preset's)");
  cmd->add_option("--verify-frames", args->verifyFrames,
                  fmt::format("Strict frames per run checked against the CPU reference (default {}; 0: none)",
                              limits::kBenchVerifyFrames));
  cmd->add_option("--backend", args->backend, "gpu (Vulkan) or cpu (the reference renderer)")
      ->transform(backendChoice())
      ->capture_default_str();
  cmd->add_option("--device", args->device, "GPU device: index, name or UUID (see `radiance devices`)");
  addWorkgroupOption(cmd, args->workgroup);
  cmd->add_option("--mode", args->mode, "Accuracy of the measured frames: fast (native GPU arithmetic; the GPU's "
                                        "default) or strict (the CPU reference's only mode)")
      ->transform(modeChoice());
  cmd->add_option("--effects", args->effects, "all (the full reference workload, scored by default) or needed (the "
                                              "engine skips work that cannot change a bit; the result says which)")
      ->transform(effectsChoice())
      ->capture_default_str();
  cmd->add_option("--traces", args->traces, "Directory holding bench_warmup.rtrace, bench_1..4.rtrace and reference/ "
                                           "(default: ./traces, else the source tree's traces/)")
      ->capture_default_str();
  cmd->add_option("--write-reference", args->writeReference,
                  "Strict mode: write every frame's hashes as a reference list to FILE (the GPU's cross-checked on "
                  "the CPU reference, one frame in 50); ships as traces/reference/strict_<W>x<H>_debris<D>_steps<S>.hashes");
  cmd->add_option("-o,--output", args->output, "Output directory for the JSON, CSV and HTML files (created if missing)")
      ->capture_default_str();
  cmd->callback([&run, args] { run = [args] { return runBench(*args); }; });

  auto score = std::make_shared<ScoreArgs>();
  CLI::App* sc = app.add_subcommand("score", "Score and outliers of a telemetry CSV, by the benchmark's own rules");
  sc->footer(exitStatuses());
  sc->add_option("--telemetry", score->telemetry, "CSV with a header naming at least time_s,fps,bricks,debris,balls "
                                                  "(optional: run, gpu_ms)")->required();
  sc->add_option("--size", score->size, "The resolution the telemetry was measured at: WxH, a size preset (480p..4k) or a benchmark preset (quick, default, rtx5090, extreme)")->required();
  sc->add_flag("--json", score->json, "Print JSON: score, samples, cleaned_avg_fps, outliers (0-based rows), statistics");
  sc->add_option("--html", score->html, "Also write an HTML report of the re-scored telemetry here");
  sc->callback([&run, score] { run = [score] { return runScore(*score); }; });
}

}  // namespace rad::cli
