// tools/bench/accuracy.cpp — what accuracy costs in time: one knob at a time, every other setting at its default,
// against a reference rendered by the CPU in strict mode with 1024 march steps and 160 shadow steps.
//
//   Error ............ HDR and display errors of a frame against the reference, PSNR, the 99th percentile
//   Sweep ............ the knobs and their settings, timed in interleaved rounds (interleave.cpp); the pictures
// What the page says and draws is accuracy_page.cpp.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/clock.h"
#include "bench.h"
#include "render_with_hooks.h"
#include "html.h"

namespace rad::bench {

// ---- Error -------------------------------------------------------------------------------------------------------

namespace {

// The smallest level that at least `share` of the `total` pixels are within (nearest rank, so an integer level).
int nearestRank(const std::array<std::uint64_t, 256>& pixelsAtLevel, std::size_t total, double share) {
  const double needed = std::ceil(share * static_cast<double>(total));
  std::uint64_t within = 0;
  for (std::size_t level = 0; level < pixelsAtLevel.size(); ++level) {
    within += pixelsAtLevel[level];
    if (static_cast<double>(within) >= needed) return static_cast<int>(level);
  }
  return 255;
}

}  // namespace

bool invisible(const ImageError& e) { return e.nonFinite == 0 && e.displayP99Levels <= limits::kInvisibleLevels; }

ImageError imageError(const frame::Frame& reference, const frame::Frame& test) {
  ImageError e;
  const std::size_t n = std::min(reference.hdr.size(), test.hdr.size());
  double hdrSum = 0.0, squares = 0.0;
  std::uint64_t levelSum = 0, overOne = 0;
  std::array<std::uint64_t, 256> pixelsAtLevel{};  // by the pixel's worst channel, for the percentile
  for (std::size_t i = 0; i < n; ++i) {
    const float t = test.hdr[i];
    if (!std::isfinite(t)) {
      ++e.nonFinite;
      continue;
    }
    const double d = std::fabs(static_cast<double>(t) - static_cast<double>(reference.hdr[i]));
    hdrSum += d;
    e.hdrMaxAbs = std::max(e.hdrMaxAbs, d);
  }
  const std::size_t pixels = std::min(reference.display.size(), test.display.size()) / 3;
  for (std::size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int{reference.display[3 * p + c]} - int{test.display[3 * p + c]});
      levelSum += static_cast<std::uint64_t>(d);
      squares += static_cast<double>(d) * d;
      worst = std::max(worst, d);
    }
    e.displayMaxLevels = std::max(e.displayMaxLevels, worst);
    overOne += worst > 1 ? 1 : 0;
    ++pixelsAtLevel[static_cast<std::size_t>(worst)];
  }
  e.displayP99Levels = nearestRank(pixelsAtLevel, pixels, limits::kInvisibleShare);
  e.hdrMeanAbs = n ? hdrSum / static_cast<double>(n) : 0.0;
  const double channels = static_cast<double>(pixels * 3);
  e.displayMeanLevels = pixels ? static_cast<double>(levelSum) / channels : 0.0;
  e.shareOverOneLevel = pixels ? static_cast<double>(overOne) / static_cast<double>(pixels) : 0.0;
  const double mse = pixels ? squares / channels : 0.0;
  e.psnr = mse == 0.0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / mse);
  return e;
}

// ---- Sweep -------------------------------------------------------------------------------------------------------

namespace {

struct Setting {
  std::string knob, label;
  double value;
  frame::RenderOptions options;
  bool isDefault = false;
  std::uint32_t debris = 0;  // debris knob only
};

std::vector<Setting> settingsFor(const std::string& knob, const frame::RenderOptions& base) {
  std::vector<Setting> out;
  const auto add = [&](std::string label, double value, frame::RenderOptions o, bool isDefault, std::uint32_t debris = 0) {
    out.push_back({knob, std::move(label), value, o, isDefault, debris});
  };
  if (knob == "steps") {
    for (std::uint32_t s : {8u, 16u, 24u, 32u, 48u, 72u, 96u, 128u, 256u, 512u, 1024u}) {
      frame::RenderOptions o = base;
      o.steps = s;
      add(fmt::format("steps {}", s), s, o, s == limits::kDefaultRaySteps);
    }
  } else if (knob == "shadow-steps") {
    for (std::uint32_t s : {8u, 16u, 32u, 48u, 64u, 96u, 128u, 160u}) {
      frame::RenderOptions o = base;
      o.shadowSteps = s;
      add(fmt::format("shadow steps {}", s), s, o, s == limits::kMaxShadowSteps);
    }
  } else if (knob == "epsilon") {
    for (float eps : {0.0001f, 0.0003f, 0.001f, 0.003f, 0.01f, 0.03f, 0.1f}) {
      frame::RenderOptions o = base;
      o.hitEpsilon = eps;
      add(fmt::format("epsilon {}", eps), eps, o, eps == limits::kHitEpsilon);
    }
  } else if (knob == "mode") {
    for (frame::Accuracy a : {frame::Accuracy::Strict, frame::Accuracy::Fast}) {
      frame::RenderOptions o = base;
      o.accuracy = a;
      add(std::string(frame::accuracyName(a)), a == frame::Accuracy::Strict ? 0.0 : 1.0, o, a == base.accuracy);
    }
  } else if (knob == "effects") {
    // What each saving is worth: none, each alone, all. The images must be identical (error "identical").
    const std::pair<const char*, std::uint32_t> variants[] = {{"effects all (no savings)", 0u},
                                                              {"cull objects only", shade::SAVE_CULL_OBJECTS},
                                                              {"skip bloom only", shade::SAVE_SKIP_BLOOM},
                                                              {"effects needed (all savings)", shade::SAVE_ALL}};
    for (const auto& [label, savings] : variants) {
      frame::RenderOptions o = base;
      o.savings = savings;
      add(label, savings, o, savings == base.savings);
    }
  } else if (knob == "debris") {
    // Each cap is another scene: no default among them (the other knobs keep the trace's own cap).
    for (std::uint32_t d : {0u, 80u, 320u, 640u}) add(fmt::format("debris {}", d), d, base, false, d);
  }
  return out;
}

// Mean of the frames' errors; the maxima and the P99 are the worst frame's, and so is the PSNR.
ImageError combine(const std::vector<ImageError>& errors) {
  ImageError out;
  if (errors.empty()) return out;
  out.psnr = std::numeric_limits<double>::infinity();
  const double n = static_cast<double>(errors.size());
  for (const ImageError& e : errors) {
    out.hdrMeanAbs += e.hdrMeanAbs / n;
    out.displayMeanLevels += e.displayMeanLevels / n;
    out.shareOverOneLevel += e.shareOverOneLevel / n;
    out.hdrMaxAbs = std::max(out.hdrMaxAbs, e.hdrMaxAbs);
    out.displayMaxLevels = std::max(out.displayMaxLevels, e.displayMaxLevels);
    out.displayP99Levels = std::max(out.displayP99Levels, e.displayP99Levels);
    out.psnr = std::min(out.psnr, e.psnr);
    out.nonFinite += e.nonFinite;
  }
  return out;
}

Picture pictureOf(const std::string& title, const frame::Frame& f) { return {title, f.width, f.height, f.display}; }

// |reference - test| of the display image, amplified 8x: where the cheap setting goes wrong.
Picture differenceOf(const std::string& title, const frame::Frame& reference, const frame::Frame& test) {
  Picture p{title, test.width, test.height, std::vector<std::uint8_t>(test.display.size())};
  for (std::size_t i = 0; i < p.rgb.size() && i < reference.display.size(); ++i) {
    const int d = std::abs(int{reference.display[i]} - int{test.display[i]}) * 8;
    p.rgb[i] = static_cast<std::uint8_t>(std::min(255, d));
  }
  return p;
}

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::vector<std::string> accuracyKnobs() { return {"steps", "shadow-steps", "epsilon", "mode", "debris", "effects"}; }

namespace {

// One sweep in progress: what every step reads, and the report it fills.
struct Sweep {
  const AccuracyConfig& config;
  const replay::Trace& trace;
  frame::Renderer& renderer;
  frame::Renderer& reference;
  const RunHooks& hooks;
  const frame::FrameSet frames;
  AccuracyReport report;
  std::vector<frame::Frame> refFrames;
  std::vector<Setting> measured;  // parallel to report.points: what to render again for the pictures
};

// The reference: strict, 1024 march steps, 160 shadow steps, on the CPU (lavapipe's loop cap would cut it short).
// Debris is cost only, and effects compare against their own "effects all" images: neither needs the reference.
Result<bool> renderReference(Sweep& w, const frame::RenderOptions& base) {
  const bool needed = std::any_of(w.config.knobs.begin(), w.config.knobs.end(),
                                  [](const std::string& k) { return k != "debris" && k != "effects"; });
  if (!needed) return true;
  frame::RenderOptions o = base;
  o.steps = limits::kReferenceRaySteps;
  o.shadowSteps = limits::kMaxShadowSteps;
  o.accuracy = frame::Accuracy::Strict;
  const std::string what = fmt::format("reference ({} steps, strict)", limits::kReferenceRaySteps);
  auto done = renderTimed(w.reference, w.trace, w.frames, o, w.hooks, what,
                          [&](const frame::Frame& f) { w.refFrames.push_back(f); });
  if (!done) return done.error();
  for (const frame::Frame& f : w.refFrames) w.report.referenceMs += f.milliseconds / static_cast<double>(w.refFrames.size());
  if (*done) {
    w.report.pictures.push_back(pictureOf(fmt::format("reference: {} steps, {} shadow steps, strict (CPU)",
                                                      limits::kReferenceRaySteps, limits::kMaxShadowSteps),
                                          w.refFrames.front()));
  }
  return *done;
}

// One knob's settings as the interleaved timer renders them. The untimed pass keeps the images and measures the
// error (so reading images back never counts in a time); the timed passes render without images and return the
// mean time per frame the back end reports (GPU timestamps on a GPU, the render's own time on the CPU).
struct KnobPasses {
  Sweep& w;
  const std::vector<Setting>& settings;
  std::vector<replay::Trace> traces;          // debris: each setting's re-simulated trace
  std::vector<std::vector<ImageError>> errors;
  std::vector<frame::Frame> effectsBase;      // effects: "effects all" is what every saving must equal
  std::vector<std::uint32_t> rounds;

  const replay::Trace& traceOf(std::size_t i) const { return traces.empty() ? w.trace : traces[i]; }

  void measureError(const Setting& setting, std::size_t i, std::size_t frame, const frame::Frame& f) {
    if (setting.knob == "effects") {
      if (i == 0) effectsBase.push_back(f);
      errors[i].push_back(imageError(effectsBase.at(frame), f));
    } else {
      errors[i].push_back(imageError(w.refFrames.at(frame), f));
    }
  }

  Result<std::optional<double>> operator()(std::size_t i, Pass pass) {
    const Setting& setting = settings[i];
    frame::RenderOptions o = setting.options;
    o.images = pass == Pass::WarmUp && setting.knob != "debris";
    // One progress line per round of the knob, not per render.
    const std::string phase = pass == Pass::WarmUp ? fmt::format("{}: untimed pass (images and error)", setting.knob)
                                                   : fmt::format("{}: round {}", setting.knob, ++rounds[i]);
    std::size_t frame = 0;
    double sum = 0.0;
    auto done = renderTimed(w.renderer, traceOf(i), w.frames, o, w.hooks, phase, [&](const frame::Frame& f) {
      sum += f.milliseconds;
      if (o.images) measureError(setting, i, frame, f);
      ++frame;
    });
    if (!done) return done.error();
    if (!*done) return std::optional<double>{};
    return std::optional<double>{sum / static_cast<double>(w.frames.ticks.size())};
  }
};

// Every setting of one knob, timed interleaved; the points go into the report as far as they were measured.
Result<bool> measureKnob(Sweep& w, const std::string& knob, const frame::RenderOptions& base) {
  const std::vector<Setting> settings = settingsFor(knob, base);
  if (settings.empty()) {
    return badInput(fmt::format("unknown knob '{}': choose steps, shadow-steps, epsilon, mode, debris, effects", knob));
  }
  KnobPasses passes{w, settings, {}, std::vector<std::vector<ImageError>>(settings.size()), {},
                    std::vector<std::uint32_t>(settings.size())};
  if (knob == "debris") {
    for (const Setting& s : settings) passes.traces.push_back(traceWithDebris(w.trace, s.debris));
  }
  auto timed = timeInterleaved(settings.size(), w.config.timing, std::ref(passes), steadySeconds);
  if (!timed) return timed.error();
  for (std::size_t i = 0; i < settings.size(); ++i) {
    if (timed->settings[i].ms.empty()) continue;  // stopped before it was timed
    const Setting& s = settings[i];
    w.report.points.push_back({knob, s.label, s.value, knob == "debris", s.isDefault, timed->settings[i],
                               combine(passes.errors[i])});
    w.measured.push_back(s);
  }
  w.report.timings.push_back({knob, timed->rounds, timed->stoppedBy});
  return timed->complete;
}

// One frame of `setting` with images, for the pictures (which settings they show is known once every time is in).
Result<bool> renderPicture(Sweep& w, const Setting& setting, const std::string& title) {
  frame::RenderOptions o = setting.options;
  o.images = true;
  const frame::FrameSet first{{w.frames.ticks.front()}};
  std::optional<frame::Frame> shown;
  auto done = renderTimed(w.renderer, w.trace, first, o, w.hooks, fmt::format("{} (picture)", setting.label),
                          [&](const frame::Frame& f) { shown = f; });
  if (!done || !*done || !shown) return done;
  w.report.pictures.push_back(pictureOf(fmt::format("{}: {} ({})", title, setting.label, w.report.backend), *shown));
  w.report.pictures.push_back(differenceOf(fmt::format("{} against the reference, difference x8", setting.label),
                                           w.refFrames.front(), *shown));
  return true;
}

// The frontier's knee (the cheapest setting whose error cannot be seen) and the next cheaper setting on it.
Result<bool> renderPictures(Sweep& w) {
  if (w.refFrames.empty()) return true;
  const AccuracySummary summary = summarizeAccuracy(w.report);
  if (summary.knee) {
    auto done = renderPicture(w, w.measured[*summary.knee], "knee (cheapest invisible)");
    if (!done || !*done) return done;
  }
  if (summary.nextCheaper) return renderPicture(w, w.measured[*summary.nextCheaper], "next cheaper (visible)");
  return true;
}

}  // namespace

Result<AccuracyReport> runAccuracySweep(const AccuracyConfig& config, const replay::Trace& trace,
                                        frame::Renderer& renderer, frame::Renderer& reference,
                                        const RunHooks& hooks) {
  if (config.ticks.empty()) return badInput("the accuracy sweep needs at least one frame");
  if (auto s = checkTimingPlan(config.timing); !s) return s.error();
  const auto began = std::chrono::steady_clock::now();
  Sweep w{config, trace, renderer, reference, hooks, frame::FrameSet{config.ticks}, {}, {}, {}};
  w.report.config = config;
  w.report.traceName = trace.meta.name;
  w.report.backend = renderer.name();
  w.report.gpuClock = renderer.timesOnGpu();
  w.report.reference = reference.name();
  w.report.started = formatNow("%Y-%m-%d %H:%M:%S");

  frame::RenderOptions base;
  base.width = config.width;
  base.height = config.height;
  base.steps = limits::kDefaultRaySteps;
  base.accuracy = config.baseMode;
  if (auto s = frame::checkOptions(base); !s) return s.error();

  auto done = renderReference(w, base);
  for (std::size_t k = 0; done && *done && k < config.knobs.size(); ++k) done = measureKnob(w, config.knobs[k], base);
  if (done && *done) done = renderPictures(w);
  if (!done) return done.error();
  w.report.complete = *done;
  w.report.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  return w.report;
}

}  // namespace rad::bench
