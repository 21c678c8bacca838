// tools/bench/results.cpp — the result files: JSON (every number), and the self-contained HTML report.
//
//   JSON ............. settings, environment, traces, per-run and overall statistics, score, verification
//   Report ........... tables rendered here (readable without script); charts drawn by Chart.js, inlined
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bench.h"
#include "base/text.h"
#include "html.h"
#include "reference_json.h"

namespace rad::bench {
namespace {

using nlohmann::json;

std::string hex(std::uint64_t v) { return fmt::format("{:#018x}", v); }

std::string workloadName(const Settings& s) {
  return s.savings == 0 ? "full reference workload (--effects all: every effect evaluated)"
                        : "engine with savings (--effects needed: identical images, skipped work)";
}

// `passes`: the per-pass medians, which only measured samples carry (a re-scored CSV has no pass times).
// A frame never takes 0 ms: all zero means the samples carried no times (a telemetry CSV without gpu_ms).
bool hasGpuTimes(const Stats& s) { return s.gpuMsP99 > 0.0; }

json statsJson(const Stats& s, bool passes) {
  json j = {{"run", s.run}, {"samples", s.samples}, {"outliers", s.outliers}, {"score", s.score},
            {"avg_fps", s.avgFps}, {"median_fps", s.medianFps}, {"min_fps", s.minFps}, {"max_fps", s.maxFps},
            {"cleaned_avg_fps", s.cleanedAvgFps}, {"cleaned_min_fps", s.cleanedMinFps},
            {"cleaned_max_fps", s.cleanedMaxFps}, {"low_1pct_fps", s.low1Fps}, {"low_0_1pct_fps", s.low01Fps},
            {"gpu_ms_p50", s.gpuMsP50}, {"gpu_ms_p95", s.gpuMsP95}, {"gpu_ms_p99", s.gpuMsP99}};
  if (passes) j["pass_ms_p50"] = frame::byPassName(s.passMsP50);
  if (!hasGpuTimes(s)) {
    for (const char* key : {"gpu_ms_p50", "gpu_ms_p95", "gpu_ms_p99"}) j[key] = nullptr;
  }
  return j;
}

std::vector<std::string> warnings(const BenchResult& r) {
  std::vector<std::string> out;
  if (!r.complete) out.push_back("Incomplete: the benchmark was stopped before every run finished; the score covers what was measured.");
  for (std::string& w : scoreWarnings(r.scored)) out.push_back(std::move(w));
  if (!r.reference.agrees()) out.push_back("Strict frames: " + referenceSummary(r).front());
  for (const Verification& v : r.verifications) {
    if (!v.identical()) {
      out.push_back(fmt::format("Run {} tick {}: the strict frame differs from the CPU reference (HDR/display hash {} vs {}).",
                                v.run, v.tick, hex(v.testHash), hex(v.referenceHash)));
    }
  }
  return out;
}

}  // namespace

std::string verificationText(const BenchResult& r) {
  if (r.rescored) return "re-scored telemetry: verification is not part of the file";
  if (r.verifications.empty()) {
    return r.settings.verifyFrames == 0 ? "not verified (--verify-frames 0: no strict frames were checked)"
                                        : "not verified (no strict frames were checked)";
  }
  if (std::all_of(r.verifications.begin(), r.verifications.end(), [](const Verification& v) { return v.identical(); })) {
    return fmt::format("verified ({} bit-identical to the CPU reference)", counted(r.verifications.size(), "strict frame"));
  }
  std::string ticks;
  for (const Verification& v : r.verifications) {
    if (!v.identical()) ticks += fmt::format("{}run {} tick {}", ticks.empty() ? "" : ", ", v.run, v.tick);
  }
  return "NOT verified: differs from the CPU reference at " + ticks;
}

std::vector<std::string> scoreWarnings(const Scored& s) {
  std::vector<std::string> out;
  if (s.fallingRunOverRun) {
    out.push_back(fmt::format("Performance fell run over run (stability {:.3f}): the device may be throttling (heat or power).",
                              s.stability));
  }
  if (s.manyOutliers) {
    out.push_back(fmt::format("{} of {} samples ({:.1f} %) are outliers, more than 10 %: close background work and run again.",
                              s.overall.outliers, s.overall.samples,
                              100.0 * static_cast<double>(s.overall.outliers) / static_cast<double>(s.overall.samples)));
  }
  return out;
}

std::string stabilityText(const Scored& s) {
  return s.runs.size() < 2 ? std::string("n/a (one run)") : fmt::format("{:.3f}", s.stability);
}

namespace {

json resultObject(const BenchResult& r) {
  const Settings& s = r.settings;
  json runs = json::array();
  for (std::size_t i = 0; i < r.scored.runs.size(); ++i) {
    json st = statsJson(r.scored.runs[i], !r.rescored);
    const std::uint32_t run = r.scored.runs[i].run;
    if (run >= 1 && run <= r.traces.size()) st["trace"] = r.traces[run - 1].name;
    runs.push_back(st);
  }
  json traces = json::array();
  for (const TraceInfo& t : r.traces) {
    traces.push_back({{"name", t.name}, {"file_hash", hex(t.fileHash)}, {"final_state_hash", hex(t.finalHash)},
                      {"ticks", t.ticks}});
  }
  json checks = json::array();
  for (const Verification& v : r.verifications) {
    checks.push_back({{"run", v.run}, {"tick", v.tick}, {"reference_hash", hex(v.referenceHash)},
                      {"test_hash", hex(v.testHash)}, {"identical", v.identical()}});
  }
  json outliers = json::array();
  for (std::size_t i = 0; i < r.scored.flags.size(); ++i) {
    if (r.scored.flags[i] != 0) outliers.push_back(i);
  }
  return {
      {"format", "radiance-benchmark-1"},
      {"complete", r.complete},
      {"started", r.started},
      {"wall_seconds", r.wallSeconds},
      // Re-scored telemetry knows its size (given) and its runs (counted), nothing else of how it was measured: the
      // rest is null rather than a default that would read as a fact.
      {"workload", r.rescored ? json(nullptr) : json(workloadName(s))},
      {"settings", r.rescored ? json{{"preset", s.preset}, {"width", s.width}, {"height", s.height}, {"runs", s.runs}}
                              : json{{"preset", s.preset}, {"preset_changes", presetChanges(s)}, {"width", s.width},
                                     {"height", s.height}, {"debris", s.debris}, {"steps", s.steps},
                                     {"frame_step", s.frameStep}, {"runs", s.runs}, {"warmup_ticks", s.warmupTicks},
                                     {"mode", frame::accuracyName(s.accuracy)}, {"verify_frames_per_run", s.verifyFrames},
                                     {"verify_size", fmt::format("{}x{}", std::min(s.width, s.verifyWidth),
                                                                 std::min(s.height, s.verifyHeight))}}},
      {"environment", {{"backend", r.environment.backend}, {"device", r.environment.device},
                       {"driver", r.environment.driver}, {"vulkan", r.environment.vulkanVersion},
                       {"build", r.environment.build}, {"machine", r.environment.machine}}},
      {"traces", traces},
      {"score", r.scored.overall.score},
      {"samples", r.scored.overall.samples},
      {"cleaned_avg_fps", r.scored.overall.cleanedAvgFps},
      {"outliers", outliers},
      {"overall", statsJson(r.scored.overall, !r.rescored)},
      {"runs", runs},
      {"stability", r.scored.stability},
      {"warnings", warnings(r)},
      {"verification", {{"verified", r.verified()}, {"summary", verificationText(r) + referenceText(r)}, {"frames", checks}}},
  };
}

// ---- Report ------------------------------------------------------------------------------------------------------

std::string num(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "–"; }

// No times at all (a telemetry CSV without gpu_ms): a dash, as the JSON's null, not 0.00.
std::string gpuMs(const Stats& s, double ms) { return hasGpuTimes(s) ? num(ms, 2) : "–"; }

std::string statsRow(const Stats& s, const std::string& label) {
  return fmt::format("<tr><th>{}</th><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
                     "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{} / {} / {}</td><td><b>{}</b></td></tr>\n",
                     escapeHtml(label), s.samples, num(s.avgFps, 2), num(s.medianFps, 2), num(s.minFps, 2),
                     num(s.maxFps, 2), num(s.cleanedMinFps, 2), num(s.cleanedMaxFps, 2), s.outliers, num(s.low1Fps, 2),
                     num(s.low01Fps, 2), num(s.cleanedAvgFps, 2), gpuMs(s, s.gpuMsP50), gpuMs(s, s.gpuMsP95),
                     gpuMs(s, s.gpuMsP99), num(s.score, 0));
}

constexpr const char* kStyle = R"(
body{margin:0;background:#0b0d17;color:#d8dcf0;font:14px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif}
main{max-width:1200px;margin:0 auto;padding:24px}
h1{margin:0;font-size:22px;letter-spacing:.04em;color:#8fe9ff}
h2{font-size:16px;margin:28px 0 8px;color:#b9c2ff}
.top{display:flex;gap:24px;align-items:stretch;flex-wrap:wrap;margin-top:16px}
.score{background:linear-gradient(135deg,#1c2350,#311a4d);border:1px solid #4b55a8;border-radius:10px;padding:16px 28px;min-width:220px}
.score .v{font-size:52px;font-weight:700;color:#fff;text-shadow:0 0 18px #6fd3ff}
.score .l{color:#9aa3d6;text-transform:uppercase;font-size:12px;letter-spacing:.12em}
.cfg{flex:1;display:grid;grid-template-columns:repeat(auto-fill,minmax(260px,1fr));gap:4px 18px;align-content:start}
.cfg div span{color:#8088b8}
.ok{color:#6cff9e}.bad{color:#ff6b6b}.unverified{color:#c9cbe0}
.warn{background:#3a2a10;border:1px solid #a8781e;color:#ffd48a;border-radius:6px;padding:8px 12px;margin:10px 0}
table{border-collapse:collapse;width:100%;font-variant-numeric:tabular-nums}
th,td{padding:5px 8px;border-bottom:1px solid #23284a;text-align:right}
th:first-child{text-align:left}
thead th{color:#9aa3d6;font-weight:600;border-bottom:1px solid #4b55a8}
.chart{background:#11142a;border:1px solid #23284a;border-radius:8px;padding:10px;margin:10px 0;position:relative;height:300px}
.chart.tall{height:380px}
.bar{display:flex;justify-content:space-between;align-items:center;color:#8088b8;font-size:12px}
button{background:#23284a;color:#d8dcf0;border:1px solid #4b55a8;border-radius:4px;padding:2px 10px;cursor:pointer}
#errors{white-space:pre-wrap;background:#401018;border:1px solid #ff6b6b;color:#ffb3b3;padding:8px;border-radius:6px}
footer{color:#666c94;font-size:12px;margin-top:28px}
code{color:#b9c2ff}
)";

// Draws the charts from the embedded data. Every canvas gets data-rendered once its chart exists, and the FPS chart
// data-outliers with the number of outliers it marked (the browser test reads both).
constexpr const char* kScript = R"(
(function () {
  const fail = window.reportError_;
  if (typeof Chart === 'undefined') { fail('the charting library did not load'); return; }
  const data = JSON.parse(document.getElementById('bench-data').textContent);
  const samples = data.samples;
  const runs = [...new Set(samples.map(s => s.run))];
  const colours = ['#35c8ff', '#ffb020', '#8cff5a', '#ff5ca8'];
  Chart.defaults.color = '#aab2e0';
  Chart.defaults.borderColor = '#23284a';
  Chart.defaults.animation = false;
  const fmt = (v, d) => (v === null || v === undefined) ? '–' : Number(v).toFixed(d);
  function describe(s) {
    return ['run ' + s.run + ' · t = ' + fmt(s.t, 1) + ' s', 'FPS ' + fmt(s.fps, 2) + ' · GPU ' + fmt(s.gpu, 2) + ' ms',
            'bricks ' + s.bricks + ' · debris ' + s.debris + ' · balls ' + s.balls,
            s.flag ? 'OUTLIER (' + s.reason + '): excluded from the score' : 'kept in the score'];
  }
  const tooltip = { callbacks: { label: ctx => describe(ctx.raw.s) } };
  // parsing: false means Chart.js takes the data as sorted by x (it reads a dataset's range from its ends): sort it.
  const byX = points => points.sort((a, b) => a.x - b.x);
  // Whether the x axis spans every point (the page's self-check; the tests read it).
  function coversData(chart) {
    const xs = chart.data.datasets.flatMap(d => d.data.map(p => p.x));
    const lo = xs.reduce((a, b) => Math.min(a, b), Infinity), hi = xs.reduce((a, b) => Math.max(a, b), -Infinity);
    return xs.length === 0 || (chart.scales.x.min <= lo && chart.scales.x.max >= hi);
  }
  const zoom = { zoom: { wheel: { enabled: true }, pinch: { enabled: true }, drag: { enabled: true, modifierKey: 'shift' }, mode: 'x' },
                 pan: { enabled: true, mode: 'x' }, limits: { x: { min: 'original', max: 'original' } } };
  const charts = [];
  function timeline(id, key, label, withOutliers) {
    const sets = runs.map((r, i) => ({
      label: 'run ' + r, data: byX(samples.filter(s => s.run === r).map(s => ({ x: s.t, y: s[key], s: s }))),
      showLine: true, borderColor: colours[i % 4], backgroundColor: colours[i % 4], borderWidth: 1.5, pointRadius: 0,
      pointHitRadius: 6 }));
    let marked = 0;
    if (withOutliers) {
      const flagged = byX(samples.filter(s => s.flag).map(s => ({ x: s.t, y: s[key], s: s })));
      marked = flagged.length;
      sets.push({ label: 'outliers (' + marked + ')', data: flagged, showLine: false, pointStyle: 'rect', pointRadius: 7,
                  pointHoverRadius: 9, backgroundColor: 'rgba(40,110,255,0.9)', borderColor: '#9cc0ff', borderWidth: 1 });
    }
    const canvas = document.getElementById(id);
    const chart = new Chart(canvas, { type: 'scatter', data: { datasets: sets },
      options: { maintainAspectRatio: false, parsing: false,
        scales: { x: { title: { display: true, text: 'trace time (s)' } }, y: { title: { display: true, text: label }, beginAtZero: key !== 'fps' } },
        plugins: { tooltip: tooltip, zoom: zoom, legend: { labels: { usePointStyle: true } } } } });
    canvas.dataset.outliers = String(marked);
    charts.push(chart);
  }
  timeline('fps-chart', 'fps', 'FPS', true);
  timeline('bricks-chart', 'bricks', 'bricks', false);
  timeline('debris-chart', 'debris', 'debris', false);
  // Scene complexity: the score's own load factors.
  const complexity = s => (1 + s.debris / 320) * (1 + (s.balls - 1) / 4) * (1 + s.bricks / 80);
  const point = s => ({ x: complexity(s), y: s.fps, s: s });
  const scatterSets = runs.map((r, i) => ({ label: 'run ' + r, data: byX(samples.filter(s => s.run === r && !s.flag).map(point)),
    backgroundColor: colours[i % 4] + 'aa', borderColor: colours[i % 4], pointRadius: 2.5 }));
  const crossed = byX(samples.filter(s => s.flag).map(point));
  scatterSets.push({ label: 'outliers (' + crossed.length + ')', data: crossed, pointStyle: 'crossRot', pointRadius: 8,
    borderColor: '#ff2bd6', backgroundColor: '#ff2bd6', borderWidth: 3 });
  const scatterCanvas = document.getElementById('scatter-chart');
  charts.push(new Chart(scatterCanvas, { type: 'scatter', data: { datasets: scatterSets },
    options: { maintainAspectRatio: false, parsing: false,
      scales: { x: { title: { display: true, text: 'scene complexity (1+debris/320)(1+(balls-1)/4)(1+bricks/80)' } },
                y: { title: { display: true, text: 'FPS' } } },
      plugins: { tooltip: tooltip, zoom: { zoom: { wheel: { enabled: true }, drag: { enabled: true, modifierKey: 'shift' }, mode: 'xy' }, pan: { enabled: true, mode: 'xy' } },
                 legend: { labels: { usePointStyle: true } } } } }));
  scatterCanvas.dataset.outliers = String(crossed.length);
  document.querySelectorAll('button[data-reset]').forEach((b, i) => b.addEventListener('click', () => charts[i].resetZoom()));
  charts.forEach(c => {
    c.canvas.dataset.rendered = c.width > 0 && c.height > 0 ? 'yes' : 'no';
    c.canvas.dataset.covers = coversData(c) ? 'yes' : 'no';
  });
  document.body.dataset.charts = String(charts.length);
})();
)";

std::string chartBlock(const char* id, const char* title, bool tall) {
  return fmt::format("<div class=\"bar\"><span>{}</span><button data-reset>reset zoom</button></div>"
                     "<div class=\"chart{}\"><canvas id=\"{}\"></canvas></div>\n", title, tall ? " tall" : "", id);
}

}  // namespace

std::string resultJson(const BenchResult& r) {
  json o = resultObject(r);
  if (hashesFrames(r.settings)) o["strict_frames"] = referenceJson(r);  // every frame's hashes (reference.h)
  return o.dump(2) + "\n";
}

std::string reportHtml(const BenchResult& r) {
  const json result = resultObject(r);
  json samples = json::array();
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const Sample& s = r.samples[i];
    const std::uint8_t flag = i < r.scored.flags.size() ? r.scored.flags[i] : 0;
    samples.push_back({{"run", s.run}, {"t", s.timeS}, {"fps", s.fps}, {"gpu", s.gpuMs}, {"bricks", s.bricks},
                       {"debris", s.debris}, {"balls", s.balls}, {"flag", flag}, {"reason", outlierReason(flag)}});
  }
  const std::string data = html::scriptJson(json{{"result", result}, {"samples", samples}}.dump());

  const Settings& s = r.settings;
  const Environment& e = r.environment;
  std::string warningsHtml;
  for (const std::string& w : warnings(r)) warningsHtml += "<div class=\"warn\">" + escapeHtml(w) + "</div>\n";
  std::string rows;
  for (const Stats& st : r.scored.runs) {
    const std::string trace = st.run >= 1 && st.run <= r.traces.size() ? " (" + r.traces[st.run - 1].name + ")" : "";
    rows += statsRow(st, fmt::format("run {}{}", st.run, trace));
  }
  rows += statsRow(r.scored.overall, "overall");
  std::string traces;
  for (const TraceInfo& t : r.traces) {
    traces += fmt::format("<tr><th>{}</th><td>{}</td><td><code>{}</code></td><td><code>{}</code></td></tr>\n",
                          escapeHtml(t.name), t.ticks, hex(t.fileHash), hex(t.finalHash));
  }
  const auto cfg = [](const char* k, const std::string& v) {
    return fmt::format("<div><span>{}:</span> {}</div>", k, escapeHtml(v.empty() ? "–" : v));
  };
  const std::string config = r.rescored ?
      cfg("source", s.preset) + cfg("resolution", fmt::format("{}x{}", s.width, s.height)) +
      cfg("runs", std::to_string(r.scored.runs.size())) + cfg("samples", std::to_string(r.samples.size())) :
      cfg("preset", presetLabel(s)) + cfg("resolution", fmt::format("{}x{}", s.width, s.height)) +
      cfg("debris", std::to_string(s.debris)) + cfg("march steps", std::to_string(s.steps)) +
      cfg("frames", s.frameStep == 1 ? "every tick" : fmt::format("every {}th tick", s.frameStep)) +
      cfg("runs", fmt::format("{} measured + warm-up", s.runs)) + cfg("mode", std::string(frame::accuracyName(s.accuracy))) +
      cfg("workload", workloadName(s)) + cfg("device", e.device) + cfg("driver", e.driver) +
      cfg("Vulkan", e.vulkanVersion) + cfg("back end", e.backend) + cfg("build", e.build) + cfg("machine", e.machine) +
      cfg("started", r.started) + cfg("wall time", fmt::format("{:.1f} s", r.wallSeconds));

  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  page += fmt::format("<title>Radiance benchmark{}{} — score {}</title>\n", r.started.empty() ? "" : " ",
                      escapeHtml(r.started), num(r.scored.overall.score, 0));
  page += fmt::format("<style>{}</style>\n</head><body>\n<main>\n", kStyle);
  page += "<h1>RADIANCE · benchmark report</h1>\n";
  page += html::kErrorBox;
  page += fmt::format("<div class=\"top\"><div class=\"score\"><div class=\"l\">score{}</div><div class=\"v\">{}</div>"
                      "<div class=\"l\">cleaned avg {} FPS · stability {}</div><div class=\"{}\">{}</div></div>"
                      "<div class=\"cfg\">{}</div></div>\n",
                      r.complete ? "" : " (incomplete)", num(r.scored.overall.score, 0),
                      num(r.scored.overall.cleanedAvgFps, 2), escapeHtml(stabilityText(r.scored)), r.rescored ? "unverified" : r.verified() ? "ok" : "bad",
                      escapeHtml(verificationText(r) + referenceText(r)), config);
  page += warningsHtml;
  page += "<h2>Statistics</h2>\n<table><thead><tr><th></th><th>samples</th><th>avg FPS</th><th>median</th><th>min</th>"
          "<th>max</th><th>cleaned min</th><th>cleaned max</th><th>outliers</th><th>1 % low</th><th>0.1 % low</th>"
          "<th>cleaned avg</th><th>GPU ms p50 / p95 / p99</th><th>score</th></tr></thead><tbody>\n" + rows + "</tbody></table>\n";
  page += "<h2>Timelines</h2>\n<p>Scroll to zoom, drag to pan, shift-drag to zoom to a range. Outliers: large blue squares; "
          "hover a point for its sample.</p>\n";
  page += chartBlock("fps-chart", "FPS per 0.1 s sample", true);
  page += chartBlock("bricks-chart", "bricks remaining", false);
  page += chartBlock("debris-chart", "debris in flight", false);
  page += "<h2>FPS against scene complexity</h2>\n<p>Outliers: magenta crosses.</p>\n";
  page += chartBlock("scatter-chart", "one point per sample", true);
  page += "<h2>Traces</h2>\n<table><thead><tr><th>trace</th><th>ticks</th><th>file hash</th><th>final state hash</th></tr>"
          "</thead><tbody>\n" + traces + "</tbody></table>\n";
  page += "<footer>Score per sample = sqrt(W·H) · FPS · (1 + debris/320) · (1 + (balls−1)/4) · (1 + bricks/80) / 64; the "
          "score is the mean over the non-outlier samples of every measured run. Re-score the telemetry CSV with "
          "<code>radiance score --telemetry FILE.csv --size WxH</code>. Charts: Chart.js 4.5.1 with chartjs-plugin-zoom "
          "2.2.0 and Hammer.js 2.0.8 (MIT), inlined.</footer>\n</main>\n";
  page += "<script id=\"bench-data\" type=\"application/json\">" + data + "</script>\n";
  page += html::chartLibrary();
  page += fmt::format("<script>{}</script>\n</body></html>\n", kScript);
  return page;
}

}  // namespace rad::bench
