// tools/bench/protocol.cpp — presets and the run protocol of docs/RULES.md ("The benchmark").
//
//   Presets .......... the four named workloads
//   Traces ........... the canonical traces, verified before anything is timed
//   Runs ............. warm-up (discarded), then the measured runs: frames -> 0.1 s samples
//   Verification ..... a few strict frames per run, back end under test against the CPU reference
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>

#include <fmt/format.h>
#include <xxhash.h>

#include "base/clock.h"
#include "base/limits.h"
#include "base/text.h"
#include "bench.h"
#include "render_with_hooks.h"

namespace rad::bench {

// ---- Presets -----------------------------------------------------------------------------------------------------

namespace {

struct Preset {
  const char* name;
  const char* alias;
  Settings settings;
};

Settings make(const char* name, std::uint32_t w, std::uint32_t h, std::uint32_t debris, std::uint32_t frameStep) {
  Settings s;
  s.preset = name;
  s.width = w;
  s.height = h;
  s.debris = debris;
  s.frameStep = frameStep;
  return s;
}

// Default and "RTX 5090" render every tick; Extreme renders one frame per 0.1 s sample (it is 20x the work of
// Default per frame). The quick preset is sized to finish in about three minutes on 2 cores with lavapipe.
const Preset kPresets[] = {
    {"default", "Default", make("default", limits::kDefaultWidth, limits::kDefaultHeight, limits::kDefaultDebrisCap, 1)},
    {"rtx5090", "RTX 5090", make("rtx5090", 1280, 720, limits::kDefaultDebrisCap, 1)},
    {"extreme", "Extreme", make("extreme", 1920, 1080, 640, 6)},
    {"quick", "Quick", make("quick", 96, 54, limits::kDefaultDebrisCap, 6)},
};

}  // namespace

Result<Settings> presetSettings(std::string_view name) {
  const std::string typed = lowercase(name);  // "Extreme", "EXTREME" and "rtx 5090" name their presets too
  for (const Preset& p : kPresets) {
    if (typed == p.name || typed == lowercase(p.alias)) return p.settings;
  }
  return badInput(fmt::format("unknown preset '{}': choose default, rtx5090 (\"RTX 5090\"), extreme or quick", name));
}

std::vector<std::string> presetChanges(const Settings& s) {
  std::vector<std::string> changes;
  auto preset = presetSettings(s.preset);
  if (!preset) return changes;  // re-scored telemetry names its file, not a preset
  if (s.width != preset->width || s.height != preset->height) changes.push_back("size");
  if (s.debris != preset->debris) changes.push_back("debris");
  if (s.steps != preset->steps) changes.push_back("steps");
  if (s.frameStep != preset->frameStep) changes.push_back("frame step");
  return changes;
}

std::string presetLabel(const Settings& s) {
  std::string changed;
  for (const std::string& c : presetChanges(s)) changed += (changed.empty() ? "" : ", ") + c;
  return changed.empty() ? s.preset : fmt::format("{} (changed: {})", s.preset, changed);
}

Status checkSettings(const Settings& s) {
  if (s.runs != 1 && s.runs != 4) return badInput(fmt::format("--runs must be 1 or 4, not {}", s.runs));
  if (s.frameStep == 0 || (kTicksPerSample % s.frameStep != 0)) {
    return badInput(fmt::format("frame step {} must divide {} (each 0.1 s sample needs whole frames)", s.frameStep,
                                kTicksPerSample));
  }
  if (!limits::isDebrisSetting(s.debris)) {
    return badInput(fmt::format("--debris must be 0 or {}..{}, not {}", sim::kMinDebrisCap, sim::kMaxDebrisCap, s.debris));
  }
  frame::RenderOptions o;
  o.width = s.width;
  o.height = s.height;
  o.steps = s.steps;
  return frame::checkOptions(o);
}

bool BenchResult::verified() const {
  if (!reference.agrees()) return false;
  if (verifications.empty()) return reference.state == ReferenceCheck::State::Compared && reference.compared > 0;
  for (const Verification& v : verifications) {
    if (!v.identical()) return false;
  }
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ---- Traces ------------------------------------------------------------------------------------------------------

struct CanonicalTrace {
  const char* name;
  std::uint64_t finalHash;
};
constexpr CanonicalTrace kCanonicalTraces[] = {
    {"bench_warmup", 0x130f8d2d4e8ad8e9}, {"bench_1", 0x6f72d79ca485f39b}, {"bench_2", 0xaae4677cd628008d},
    {"bench_3", 0xe2a6cde8b4e84b34},      {"bench_4", 0x86b8f159f282ec38},
};

struct LoadedTrace {
  TraceInfo info;
  replay::Trace trace;
};

Result<LoadedTrace> loadCanonical(const std::string& dir, const std::string& name, std::uint32_t debris) {
  const std::string path = dir + "/" + name + ".rtrace";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return badInput(fmt::format("cannot open canonical trace {} (use --traces DIR to say where traces/ is)", path));
  }
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
  auto trace = replay::decodeTrace({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, path);
  if (!trace) return trace.error();
  // A trace that does not replay means this build's sim is not the one that recorded it: nothing would compare.
  auto verified = replay::verify(*trace);
  if (!verified) return verified.error();
  if (verified->divergence) {
    return checkFailed(fmt::format("canonical trace {} does not replay on this build: {}", path,
                                   replay::describe(*verified->divergence)));
  }
  if (verified->finalHash != canonicalFinalHash(name)) {
    return badInput(fmt::format("{} is not the canonical {}: it ends in state {:#018x}, the benchmark's in {:#018x} "
                                "(scores compare only over the shipped traces)",
                                path, name, verified->finalHash, canonicalFinalHash(name)));
  }
  LoadedTrace out;
  out.info = {name, XXH3_64bits(bytes.data(), bytes.size()), verified->finalHash, trace->meta.ticks};
  out.trace = traceWithDebris(*trace, debris);
  return out;
}

frame::FrameSet runFrames(std::uint32_t firstTick, std::uint32_t lastTick, std::uint32_t step) {
  frame::FrameSet set;
  for (std::uint32_t t = firstTick; t <= lastTick; t += step) set.ticks.push_back(t);
  return set;
}

}  // namespace

std::uint64_t canonicalFinalHash(std::string_view name) {
  for (const CanonicalTrace& t : kCanonicalTraces) {
    if (name == t.name) return t.finalHash;
  }
  return 0;
}

replay::Trace traceWithDebris(const replay::Trace& trace, std::uint32_t debris) {
  if (debris != 0) return replay::withDebrisCap(trace, debris);
  // No debris at all: the same inputs with debris switched off from the first tick.
  replay::Script script{trace.inputs, trace.events};
  script.inputs.front().buttons = static_cast<std::uint16_t>(script.inputs.front().buttons | sim::kToggleDebris);
  return replay::record(trace.meta, script);
}

Result<bool> renderTimed(frame::Renderer& renderer, const replay::Trace& trace, const frame::FrameSet& frames,
                         const frame::RenderOptions& options, const RunHooks& hooks, const std::string& phase,
                         const std::function<void(const frame::Frame&)>& onFrame) {
  bool stopped = false;
  std::uint32_t done = 0;
  const Clock::time_point start = Clock::now();
  const Status s = renderer.render(trace, frames, options, [&](const frame::Frame& f) -> Status {
    onFrame(f);
    ++done;
    if (hooks.progress) {
      hooks.progress({phase, done, static_cast<std::uint32_t>(frames.ticks.size()), done / secondsSince(start)});
    }
    if (hooks.stop != nullptr && hooks.stop->load()) {
      stopped = true;
      return checkFailed("stopped");
    }
    return success();
  });
  if (stopped) return false;
  if (!s) return s.error();
  return true;
}

namespace {

// ---- Runs --------------------------------------------------------------------------------------------------------

// Frames -> 0.1 s samples. A sample's FPS is its frames over the time from the previous sample's last frame
// finishing to its own last frame finishing, on the back end's clock (GPU timestamps: the frames in flight finish
// when the GPU says, not when the host notices).
class RunRecorder {
 public:
  RunRecorder(std::uint32_t run, std::uint32_t frameStep, std::vector<Sample>& out,
              const std::function<void(const Sample&)>& onSample)
      : run_(run), framesPerSample_(kTicksPerSample / frameStep), out_(out), onSample_(onSample) {}

  void add(const frame::Frame& f) {
    if (!started_) {
      windowStart_ = f.startedMs;
      started_ = true;
    }
    gpuMs_ += f.milliseconds;
    for (std::size_t k = 0; k < frame::kPassCount; ++k) passMs_[k] += f.passMs[k];
    if (++frames_ < framesPerSample_) return;
    Sample s;
    s.run = run_;
    s.timeS = static_cast<double>(f.tick) / static_cast<double>(sim::kTicksPerSecond);
    s.fps = static_cast<double>(frames_) * 1000.0 / std::max(f.finishedMs - windowStart_, 1.0e-6);
    s.gpuMs = gpuMs_ / static_cast<double>(frames_);
    for (std::size_t k = 0; k < frame::kPassCount; ++k) s.passMs[k] = passMs_[k] / static_cast<double>(frames_);
    s.bricks = f.counts.bricks;
    s.debris = f.counts.debris;
    s.balls = f.counts.balls;
    s.frames = frames_;
    out_.push_back(s);
    if (onSample_) onSample_(s);
    windowStart_ = f.finishedMs;
    frames_ = 0;
    gpuMs_ = 0.0;
    passMs_ = {};
  }

 private:
  std::uint32_t run_, framesPerSample_;
  std::vector<Sample>& out_;
  const std::function<void(const Sample&)>& onSample_;
  bool started_ = false;
  double windowStart_ = 0.0;
  std::uint32_t frames_ = 0;
  double gpuMs_ = 0.0;
  frame::PassTimes passMs_{};
};

// ---- Verification ------------------------------------------------------------------------------------------------

// `count` ticks spread evenly over the run, on its frame grid (every tick it renders, where count reaches that many).
std::vector<std::uint32_t> verifyTicks(std::uint32_t lastTick, std::uint32_t step, std::uint32_t count) {
  std::vector<std::uint32_t> ticks;
  if (const std::uint32_t rendered = lastTick / step; count >= rendered) {  // as many as the run renders: all of them
    for (std::uint32_t k = 1; k <= rendered; ++k) ticks.push_back(k * step);
    return ticks;
  }
  for (std::uint32_t i = 1; i <= count; ++i) {
    std::uint32_t t = static_cast<std::uint32_t>(std::uint64_t{lastTick} * i / (count + 1));
    t = std::max(step, t / step * step);
    if (ticks.empty() || ticks.back() != t) ticks.push_back(t);
  }
  return ticks;
}

Result<bool> verifyRun(const Settings& s, std::uint32_t run, const replay::Trace& trace, frame::Renderer& renderer,
                       frame::Renderer& reference, const RunHooks& hooks, std::vector<Verification>& out) {
  frame::FrameSet frames{verifyTicks(trace.meta.ticks, s.frameStep, s.verifyFrames)};
  if (frames.ticks.empty()) return true;
  frame::RenderOptions o;
  o.width = std::min(s.width, s.verifyWidth);
  o.height = std::min(s.height, s.verifyHeight);
  o.steps = s.steps;
  o.accuracy = frame::Accuracy::Strict;
  std::vector<std::uint64_t> expected;
  const std::string phase = fmt::format("verify run {}", run);
  auto ref = renderTimed(reference, trace, frames, o, hooks, phase + " (CPU reference)",
                         [&](const frame::Frame& f) { expected.push_back(frame::hashHdr(f) ^ frame::hashDisplay(f)); });
  if (!ref || !*ref) return ref;
  std::size_t i = 0;
  return renderTimed(renderer, trace, frames, o, hooks, phase, [&](const frame::Frame& f) {
    out.push_back({run, f.tick, expected[i++], frame::hashHdr(f) ^ frame::hashDisplay(f)});
  });
}


}  // namespace

Result<BenchResult> runBenchmark(const Settings& settings, const std::string& tracesDir, frame::Renderer& renderer,
                                 frame::Renderer& reference, const RunHooks& hooks,
                                 const std::function<void(const Sample&)>& onSample) {
  if (auto s = checkSettings(settings); !s) return s.error();
  BenchResult result;
  result.settings = settings;
  // More strict frames than a run renders means all of them: the result records how many that is.
  result.settings.verifyFrames = std::min(settings.verifyFrames, settings.framesPerRun());
  result.environment.backend = renderer.name();
  result.environment.gpuClock = renderer.timesOnGpu();
  result.started = formatNow("%Y-%m-%d %H:%M:%S");
  const Clock::time_point began = Clock::now();

  auto warmup = loadCanonical(tracesDir, "bench_warmup", settings.debris);
  if (!warmup) return warmup.error();
  std::vector<LoadedTrace> runs;
  for (std::uint32_t r = 1; r <= settings.runs; ++r) {
    auto t = loadCanonical(tracesDir, fmt::format("bench_{}", r), settings.debris);
    if (!t) return t.error();
    result.traces.push_back(t->info);
    runs.push_back(std::move(*t));
  }

  frame::RenderOptions options;
  options.width = settings.width;
  options.height = settings.height;
  options.steps = settings.steps;
  options.accuracy = settings.accuracy;
  options.savings = settings.savings;
  options.images = hashesFrames(settings);  // strict: every frame read back and hashed (reference.h)

  // Warm-up: pipelines built, caches and clocks up; nothing recorded.
  const std::uint32_t warmupLast = std::min(settings.warmupTicks, warmup->trace.meta.ticks);
  auto warmed = renderTimed(renderer, warmup->trace, runFrames(settings.frameStep, warmupLast, settings.frameStep),
                            options, hooks, "warm-up", [](const frame::Frame&) {});
  if (!warmed) return warmed.error();
  result.complete = *warmed;

  for (std::uint32_t r = 1; r <= settings.runs && result.complete; ++r) {
    const replay::Trace& trace = runs[r - 1].trace;
    const frame::FrameSet frames = runFrames(settings.frameStep, trace.meta.ticks, settings.frameStep);
    RunRecorder recorder(r, settings.frameStep, result.samples, onSample);
    auto measured = renderTimed(renderer, trace, frames, options, hooks, fmt::format("run {}/{}", r, settings.runs),
                                [&](const frame::Frame& f) {
                                  recorder.add(f);
                                  recordFrameHash(result, r, f);
                                });
    if (!measured) return measured.error();
    result.complete = *measured;
    if (!result.complete || settings.verifyFrames == 0) continue;
    auto verified = verifyRun(settings, r, trace, renderer, reference, hooks, result.verifications);
    if (!verified) return verified.error();
    result.complete = *verified;
  }
  result.reference = checkReference(result, tracesDir);
  result.scored = scoreSamples(result.samples, settings.width, settings.height);
  result.wallSeconds = secondsSince(began);
  return result;
}

std::string resultBaseName(const BenchResult& r) {
  std::string stamp = r.started;  // "YYYY-MM-DD HH:MM:SS"
  std::string out = "benchmark_";
  for (std::size_t i = 0; i < stamp.size(); ++i) {
    if (stamp[i] == ' ') out += '_';
    else if (stamp[i] != ':') out += stamp[i];
  }
  return out;
}

}  // namespace rad::bench
