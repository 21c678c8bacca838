// tools/bench/accuracy.cpp — what accuracy costs in time: one knob at a time, every other setting at its default,
// against a reference rendered by the CPU in strict mode with 1024 march steps and 160 shadow steps.
//
//   Error ............ HDR and display errors of a frame against the reference, PSNR
//   Sweep ............ the knobs and their settings; timing is the median of repeats
//   Results .......... JSON and the HTML page (error against time per knob, images side by side)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bench.h"
#include "render_with_hooks.h"
#include "html.h"

namespace rad::bench {

// ---- Error -------------------------------------------------------------------------------------------------------

ImageError imageError(const frame::Frame& reference, const frame::Frame& test) {
  ImageError e;
  const std::size_t n = std::min(reference.hdr.size(), test.hdr.size());
  double hdrSum = 0.0, squares = 0.0;
  std::uint64_t levelSum = 0, overOne = 0;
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
  }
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
  std::uint32_t debris = 0;  // debris knob only
};

std::vector<Setting> settingsFor(const std::string& knob, const frame::RenderOptions& base) {
  std::vector<Setting> out;
  const auto add = [&](std::string label, double value, frame::RenderOptions o, std::uint32_t debris = 0) {
    out.push_back({knob, std::move(label), value, o, debris});
  };
  if (knob == "steps") {
    for (std::uint32_t s : {8u, 16u, 24u, 32u, 48u, 72u, 96u, 128u, 256u, 512u, 1024u}) {
      frame::RenderOptions o = base;
      o.steps = s;
      add(fmt::format("steps {}", s), s, o);
    }
  } else if (knob == "shadow-steps") {
    for (std::uint32_t s : {8u, 16u, 32u, 48u, 64u, 96u, 128u, 160u}) {
      frame::RenderOptions o = base;
      o.shadowSteps = s;
      add(fmt::format("shadow steps {}", s), s, o);
    }
  } else if (knob == "epsilon") {
    for (float eps : {0.0001f, 0.0003f, 0.001f, 0.003f, 0.01f, 0.03f, 0.1f}) {
      frame::RenderOptions o = base;
      o.hitEpsilon = eps;
      add(fmt::format("epsilon {}", eps), eps, o);
    }
  } else if (knob == "mode") {
    for (frame::Accuracy a : {frame::Accuracy::Strict, frame::Accuracy::Fast}) {
      frame::RenderOptions o = base;
      o.accuracy = a;
      add(std::string(frame::accuracyName(a)), a == frame::Accuracy::Strict ? 0.0 : 1.0, o);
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
      add(label, savings, o);
    }
  } else if (knob == "debris") {
    for (std::uint32_t d : {0u, 80u, 320u, 640u}) add(fmt::format("debris {}", d), d, base, d);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2.0;
}

// Mean of the frames' errors; the maxima are maxima and the PSNR the worst frame's.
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

}  // namespace

std::vector<std::string> accuracyKnobs() { return {"steps", "shadow-steps", "epsilon", "mode", "debris", "effects"}; }

namespace {

// One sweep in progress: what every step reads, and the report it fills. A step returns false when Ctrl-C stopped it
// (the report is then marked incomplete and returned as far as it got).
struct Sweep {
  const AccuracyConfig& config;
  const replay::Trace& trace;
  frame::Renderer& renderer;
  frame::Renderer& reference;
  const RunHooks& hooks;
  const frame::FrameSet frames;
  AccuracyReport report;
  std::vector<frame::Frame> refFrames;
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

// One untimed pass first, so that the first setting timed does not also pay for a cold device (clocks, caches).
Result<bool> warmUp(Sweep& w, frame::RenderOptions o) {
  o.images = false;
  return renderTimed(w.renderer, w.trace, w.frames, o, w.hooks, "warm-up (untimed)", [](const frame::Frame&) {});
}

// One setting: `repeats` timed renders (the first also keeps its images for the error), the median per frame.
Result<bool> measureSetting(Sweep& w, const std::string& knob, const Setting& setting,
                            std::vector<frame::Frame>& effectsBase) {
  const bool costOnly = knob == "debris";
  const replay::Trace resimulated = costOnly ? traceWithDebris(w.trace, setting.debris) : replay::Trace{};
  const replay::Trace& used = costOnly ? resimulated : w.trace;
  const std::size_t n = w.frames.ticks.size();
  AccuracyPoint point{knob, setting.label, setting.value, costOnly, 0.0, {}, {}};
  std::vector<std::vector<double>> perFrame(n);
  std::vector<ImageError> errors;
  for (std::uint32_t r = 0; r < w.config.repeats; ++r) {
    frame::RenderOptions o = setting.options;
    o.images = r == 0 && !costOnly;
    std::size_t i = 0;
    double sum = 0.0;
    const std::string phase = fmt::format("{} ({}/{})", setting.label, r + 1, w.config.repeats);
    auto done = renderTimed(w.renderer, used, w.frames, o, w.hooks, phase, [&](const frame::Frame& f) {
      perFrame[i].push_back(f.milliseconds);
      sum += f.milliseconds;
      if (o.images && knob == "effects") {
        if (effectsBase.size() < n) effectsBase.push_back(f);
        errors.push_back(imageError(effectsBase[i], f));
      } else if (o.images) {
        errors.push_back(imageError(w.refFrames[i], f));
        if (i == 0 && setting.label == w.config.cheapLabel) {
          w.report.pictures.push_back(pictureOf(setting.label + " (" + w.report.backend + ")", f));
          w.report.pictures.push_back(differenceOf("difference x8", w.refFrames[i], f));
        }
      }
      ++i;
    });
    if (!done) return done.error();
    if (!*done) return false;
    point.msRepeats.push_back(sum / static_cast<double>(n));
  }
  for (const std::vector<double>& ms : perFrame) point.msPerFrame += median(ms) / static_cast<double>(perFrame.size());
  point.error = combine(errors);
  w.report.points.push_back(point);
  return true;
}

// Every setting of one knob, in order.
Result<bool> measureKnob(Sweep& w, const std::string& knob, const frame::RenderOptions& base) {
  const std::vector<Setting> settings = settingsFor(knob, base);
  if (settings.empty()) {
    return badInput(fmt::format("unknown knob '{}': choose steps, shadow-steps, epsilon, mode, debris, effects", knob));
  }
  std::vector<frame::Frame> effectsBase;  // the effects knob: "effects all" is what every saving must equal
  for (const Setting& setting : settings) {
    auto done = measureSetting(w, knob, setting, effectsBase);
    if (!done || !*done) return done;
  }
  return true;
}

}  // namespace

Result<AccuracyReport> runAccuracySweep(const AccuracyConfig& config, const replay::Trace& trace,
                                        frame::Renderer& renderer, frame::Renderer& reference,
                                        const RunHooks& hooks) {
  if (config.ticks.empty()) return badInput("the accuracy sweep needs at least one frame");
  if (config.repeats == 0 || config.repeats > 100) return badInput("--repeats must be 1..100");
  const auto began = std::chrono::steady_clock::now();
  Sweep w{config, trace, renderer, reference, hooks, frame::FrameSet{config.ticks}, {}, {}};
  w.report.config = config;
  w.report.traceName = trace.meta.name;
  w.report.backend = renderer.name();
  w.report.reference = reference.name();
  w.report.started = localTime("%Y-%m-%d %H:%M:%S");

  frame::RenderOptions base;
  base.width = config.width;
  base.height = config.height;
  base.steps = limits::kDefaultRaySteps;
  base.accuracy = config.baseMode;
  if (auto s = frame::checkOptions(base); !s) return s.error();

  const auto finish = [&](bool complete) {
    w.report.complete = complete;
    w.report.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    return w.report;
  };
  auto done = renderReference(w, base);
  if (done && *done) done = warmUp(w, base);
  for (std::size_t k = 0; done && *done && k < config.knobs.size(); ++k) done = measureKnob(w, config.knobs[k], base);
  if (!done) return done.error();
  return finish(*done);
}

// ---- Results -----------------------------------------------------------------------------------------------------

namespace {

using nlohmann::json;

json errorJson(const AccuracyPoint& p) {
  if (p.costOnly) return nullptr;
  const ImageError& e = p.error;
  return {{"hdr_mean_abs", e.hdrMeanAbs}, {"hdr_max_abs", e.hdrMaxAbs}, {"display_mean_levels", e.displayMeanLevels},
          {"display_max_levels", e.displayMaxLevels}, {"display_share_over_one_level", e.shareOverOneLevel},
          {"psnr_db", std::isfinite(e.psnr) ? json(e.psnr) : json("identical")}, {"non_finite", e.nonFinite}};
}

json reportObject(const AccuracyReport& r) {
  json points = json::array();
  for (const AccuracyPoint& p : r.points) {
    points.push_back({{"knob", p.knob}, {"setting", p.label}, {"value", p.value}, {"ms_per_frame", p.msPerFrame},
                      {"ms_per_repeat", p.msRepeats}, {"cost_only", p.costOnly}, {"error", errorJson(p)}});
  }
  return {{"format", "radiance-accuracy-1"}, {"trace", r.traceName}, {"ticks", r.config.ticks},
          {"width", r.config.width}, {"height", r.config.height}, {"repeats", r.config.repeats},
          {"base", {{"steps", limits::kDefaultRaySteps}, {"shadow_steps", limits::kMaxShadowSteps}, {"hit_epsilon", limits::kHitEpsilon}, {"mode", frame::accuracyName(r.config.baseMode)},
                    {"debris", "the trace's own"}}},
          {"reference", {{"renderer", r.reference}, {"steps", limits::kReferenceRaySteps}, {"shadow_steps", limits::kMaxShadowSteps}, {"mode", "strict"},
                         {"ms_per_frame", r.referenceMs}}},
          {"backend", r.backend}, {"started", r.started}, {"wall_seconds", r.wallSeconds}, {"complete", r.complete},
          {"points", points}};
}

constexpr const char* kAccuracyScript = R"(
(function () {
  const fail = window.reportError_;
  if (typeof Chart === 'undefined') { fail('the charting library did not load'); return; }
  const data = JSON.parse(document.getElementById('accuracy-data').textContent);
  Chart.defaults.color = '#aab2e0';
  Chart.defaults.borderColor = '#23284a';
  Chart.defaults.animation = false;
  const colours = { 'steps': '#35c8ff', 'shadow-steps': '#ffb020', 'epsilon': '#8cff5a', 'mode': '#ff5ca8', 'debris': '#c9a0ff', 'effects': '#7fe0c0' };
  const charts = [];
  document.querySelectorAll('canvas[data-knob]').forEach(canvas => {
    const knob = canvas.dataset.knob;
    const points = data.points.filter(p => p.knob === knob);
    if (knob === 'effects') {  // the images are identical by contract: only the time differs, one bar per setting
      const chart = new Chart(canvas, { type: 'bar',
        data: { labels: points.map(p => p.setting), datasets: [{ label: 'ms per frame', data: points.map(p => p.ms_per_frame), backgroundColor: colours[knob] }] },
        options: { maintainAspectRatio: false, indexAxis: 'y', plugins: { legend: { display: false } },
          scales: { x: { title: { display: true, text: 'ms per frame (median)' } } } } });
      canvas.dataset.rendered = chart.width > 0 && chart.height > 0 ? 'yes' : 'no';
      charts.push(chart);
      return;
    }
    const costOnly = points.length > 0 && points[0].cost_only;
    const xy = points.map(p => costOnly ? { x: p.value, y: p.ms_per_frame, p: p } : { x: p.ms_per_frame, y: Math.max(p.error.display_mean_levels, 1e-4), p: p });
    const chart = new Chart(canvas, { type: 'scatter',
      data: { datasets: [{ label: knob, data: xy, showLine: true, borderColor: colours[knob], backgroundColor: colours[knob], pointRadius: 4 }] },
      options: { maintainAspectRatio: false, parsing: false,
        scales: costOnly ? { x: { title: { display: true, text: 'debris' } }, y: { title: { display: true, text: 'ms per frame' } } }
                         : { x: { type: 'linear', title: { display: true, text: 'ms per frame (median)' } },
                             y: { type: 'logarithmic', title: { display: true, text: 'mean display error (8-bit levels)' } } },
        plugins: { legend: { display: false },
          tooltip: { callbacks: { label: ctx => {
            const p = ctx.raw.p;
            const lines = [p.setting + ': ' + p.ms_per_frame.toFixed(2) + ' ms/frame'];
            if (p.error) lines.push('display mean ' + p.error.display_mean_levels.toFixed(3) + ' / max ' + p.error.display_max_levels +
                                    ' levels, ' + (100 * p.error.display_share_over_one_level).toFixed(2) + ' % > 1 level, PSNR ' +
                                    (typeof p.error.psnr_db === 'number' ? p.error.psnr_db.toFixed(1) + ' dB' : p.error.psnr_db));
            return lines; } } },
          zoom: { zoom: { wheel: { enabled: true }, drag: { enabled: true, modifierKey: 'shift' }, mode: 'xy' }, pan: { enabled: true, mode: 'xy' } } } } });
    canvas.dataset.rendered = chart.width > 0 && chart.height > 0 ? 'yes' : 'no';
    charts.push(chart);
  });
  document.body.dataset.charts = String(charts.length);
})();
)";

std::string cell(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "identical"; }

}  // namespace

std::string accuracyJson(const AccuracyReport& r) { return reportObject(r).dump(2) + "\n"; }

std::string accuracyHtml(const AccuracyReport& r, std::span<const std::string> pngBase64) {
  const std::string data = html::scriptJson(reportObject(r).dump());
  std::string rows;
  for (const AccuracyPoint& p : r.points) {
    const ImageError& e = p.error;
    rows += p.costOnly
                ? fmt::format("<tr><th>{}</th><td>{:.2f}</td><td colspan=\"6\">cost only (a different scene)</td></tr>\n", p.label, p.msPerFrame)
                : fmt::format("<tr><th>{}</th><td>{:.2f}</td><td>{:.3g}</td><td>{:.3g}</td><td>{:.3f}</td><td>{}</td><td>{:.2f} %</td><td>{}</td></tr>\n",
                              p.label, p.msPerFrame, e.hdrMeanAbs, e.hdrMaxAbs, e.displayMeanLevels, e.displayMaxLevels,
                              100.0 * e.shareOverOneLevel, cell(e.psnr, 1));
  }
  std::string charts;
  for (const std::string& knob : r.config.knobs) {
    charts += fmt::format("<h2>{}</h2>\n<div class=\"chart\"><canvas data-knob=\"{}\"></canvas></div>\n",
                          knob == "debris"    ? "debris (cost only)"
                          : knob == "effects" ? "effects: time per frame (images identical to effects all)"
                                              : knob + ": error against time",
                          knob);
  }
  std::string pictures;
  for (std::size_t i = 0; i < r.pictures.size() && i < pngBase64.size(); ++i) {
    // Three side by side in the page's width: small frames scale up (pixelated), large ones down.
    pictures += fmt::format("<figure><img alt=\"{0}\" src=\"data:image/png;base64,{1}\" width=\"360\"><figcaption>{0}</figcaption></figure>\n",
                            r.pictures[i].title, pngBase64[i]);
  }
  std::string ticks;
  for (std::uint32_t t : r.config.ticks) ticks += fmt::format("{}{}", ticks.empty() ? "" : ", ", t);
  std::string page = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Radiance accuracy sweep</title>\n<style>";
  page += R"(body{margin:0;background:#0b0d17;color:#d8dcf0;font:14px/1.45 system-ui,sans-serif}main{max-width:1200px;margin:0 auto;padding:24px}
h1{margin:0;font-size:22px;color:#8fe9ff}h2{font-size:16px;margin:24px 0 8px;color:#b9c2ff}
table{border-collapse:collapse;width:100%;font-variant-numeric:tabular-nums}th,td{padding:4px 8px;border-bottom:1px solid #23284a;text-align:right}
th:first-child{text-align:left}thead th{color:#9aa3d6}.chart{background:#11142a;border:1px solid #23284a;border-radius:8px;padding:10px;height:300px}
figure{display:inline-block;margin:8px;width:360px;vertical-align:top}img{image-rendering:pixelated;border:1px solid #23284a}figcaption{color:#9aa3d6;font-size:12px}
#errors{white-space:pre-wrap;background:#401018;border:1px solid #ff6b6b;color:#ffb3b3;padding:8px}.meta span{color:#8088b8})";
  page += "</style></head><body><main>\n<h1>RADIANCE · what accuracy costs</h1>\n";
  page += html::kErrorBox;
  page += fmt::format("<p class=\"meta\"><span>trace</span> {} · <span>frames</span> {} · <span>size</span> {}x{} · "
                      "<span>repeats</span> {} (median) · <span>measured on</span> {} · <span>reference</span> {} "
                      "({} steps, {} shadow steps, strict; {:.0f} ms/frame) · <span>defaults</span> {} steps, {} "
                      "shadow steps, epsilon {}, {} mode · <span>started</span> {}{}</p>\n",
                      r.traceName, ticks, r.config.width, r.config.height, r.config.repeats, r.backend, r.reference,
                      limits::kReferenceRaySteps, limits::kMaxShadowSteps, r.referenceMs, limits::kDefaultRaySteps,
                      limits::kMaxShadowSteps, limits::kHitEpsilon, frame::accuracyName(r.config.baseMode), r.started,
                      r.complete ? "" : " · <b>INCOMPLETE</b>");
  page += "<h2>Reference, a cheap setting, and where they differ</h2>\n" + pictures;
  page += charts;
  page += "<h2>Every setting</h2>\n<table><thead><tr><th>setting</th><th>ms/frame</th><th>HDR mean |e|</th>"
          "<th>HDR max |e|</th><th>display mean (levels)</th><th>display max</th><th>&gt; 1 level</th><th>PSNR (dB)</th>"
          "</tr></thead><tbody>\n" + rows + "</tbody></table>\n</main>\n";
  page += "<script id=\"accuracy-data\" type=\"application/json\">" + data + "</script>\n";
  page += html::chartLibrary();
  page += fmt::format("<script>{}</script>\n</body></html>\n", kAccuracyScript);
  return page;
}

}  // namespace rad::bench
