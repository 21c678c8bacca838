// tools/bench/accuracy_page.cpp — what the accuracy sweep says, and its files. Everything the page states is computed
// here from the report (and tested on made-up reports): each knob's settings in order, the Pareto frontier of error
// against time, its knee, a verdict per knob in words. The page's script only draws what it is given.
//
//   Summary .......... frontier, knee, per-knob order and verdicts
//   Verdicts ......... one line per knob, from the numbers
//   JSON ............. accuracy.json (format radiance-accuracy-2)
//   Page ............. accuracy.html: one offline file, the charting library inlined
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "bench.h"
#include "base/text.h"
#include "html.h"

namespace rad::bench {

// ---- Summary -----------------------------------------------------------------------------------------------------

namespace {

// Settings whose error is against the 1024-step reference: debris is another scene, effects compare with their own
// "effects all" images.
bool againstReference(const AccuracyPoint& p) { return !p.costOnly && p.knob != "effects"; }

double errorOf(const AccuracyPoint& p) { return p.error.displayMeanLevels; }

// `a` beats `b`: no slower and no less accurate, and better in one of the two.
bool beats(const AccuracyPoint& a, const AccuracyPoint& b) {
  const bool noWorse = a.ms.median <= b.ms.median && errorOf(a) <= errorOf(b);
  return noWorse && (a.ms.median < b.ms.median || errorOf(a) < errorOf(b));
}

std::vector<std::size_t> paretoFrontier(const std::vector<AccuracyPoint>& points) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!againstReference(points[i])) continue;
    const bool beaten = std::any_of(points.begin(), points.end(), [&](const AccuracyPoint& other) {
      return againstReference(other) && beats(other, points[i]);
    });
    if (!beaten) out.push_back(i);
  }
  std::stable_sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) {
    return points[a].ms.median != points[b].ms.median ? points[a].ms.median < points[b].ms.median
                                                      : errorOf(points[a]) < errorOf(points[b]);
  });
  return out;
}

std::vector<std::size_t> knobOrder(const std::vector<AccuracyPoint>& points, const std::string& knob) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].knob == knob) out.push_back(i);
  }
  std::stable_sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) { return points[a].value < points[b].value; });
  return out;
}

// 0, 1, ... one per point: every setting of the sweep as candidates.
std::vector<std::size_t> everyIndex(const std::vector<AccuracyPoint>& points) {
  std::vector<std::size_t> out(points.size());
  std::iota(out.begin(), out.end(), std::size_t{0});
  return out;
}

// `a` asks less work of the renderer than `b`, by the setting alone: fewer steps, a larger hit epsilon. Other knobs'
// settings are not ordered by work.
bool lessWork(const AccuracyPoint& a, const AccuracyPoint& b) {
  if (a.knob != b.knob) return false;
  if (a.knob == "steps" || a.knob == "shadow-steps") return a.value < b.value;
  if (a.knob == "epsilon") return a.value > b.value;
  return false;
}

// Which of the invisible settings among `candidates` whose times cannot be told from `fastest`'s (the fastest
// invisible one by its median) to name the cheapest: the default, if it is one of them (the fastest default by its
// median), else the one of least work of the fastest's knob. Which of two tied settings has the lower median is a
// draw of the noise: a verdict must not send users from the default, or to a dearer setting, on it.
std::size_t settleTie(const std::vector<AccuracyPoint>& points, const std::vector<std::size_t>& candidates,
                      std::size_t fastest) {
  std::optional<std::size_t> byDefault;
  std::size_t leastWork = fastest;
  for (std::size_t i : candidates) {
    const AccuracyPoint& p = points[i];
    if (!againstReference(p) || !invisible(p.error) || !indistinguishable(p.ms, points[fastest].ms)) continue;
    if (p.isDefault && (!byDefault || p.ms.median < points[*byDefault].ms.median)) byDefault = i;
    if (lessWork(p, points[leastWork])) leastWork = i;
  }
  return byDefault.value_or(leastWork);
}

// The cheapest setting of a knob whose error cannot be seen (ties settled as above).
std::optional<std::size_t> cheapestInvisible(const std::vector<AccuracyPoint>& points, const std::vector<std::size_t>& order) {
  std::optional<std::size_t> best;
  for (std::size_t i : order) {
    if (points[i].costOnly || !invisible(points[i].error)) continue;
    if (!best || points[i].ms.median < points[*best].ms.median) best = i;
  }
  if (!best) return best;
  return settleTie(points, order, *best);
}

// The cheapest frontier setting whose error cannot be seen, its ties settled as in each knob's verdict (which of two
// tied settings is on the frontier is a draw of the noise too): the headline may then name a setting off the
// frontier, the default or one of less work whose time cannot be told from the frontier's.
std::optional<std::size_t> frontierKnee(const std::vector<AccuracyPoint>& points, const std::vector<std::size_t>& frontier) {
  const auto first = std::find_if(frontier.begin(), frontier.end(), [&](std::size_t i) { return invisible(points[i].error); });
  if (first == frontier.end()) return std::nullopt;
  return settleTie(points, everyIndex(points), *first);
}

// The frontier setting just cheaper than the knee whose error shows.
std::optional<std::size_t> nextCheaperThan(const std::vector<AccuracyPoint>& points, const std::vector<std::size_t>& frontier,
                                           std::size_t knee) {
  std::optional<std::size_t> out;
  for (std::size_t i : frontier) {
    if (points[i].ms.median < points[knee].ms.median && !invisible(points[i].error)) out = i;
  }
  return out;
}

std::string knobVerdict(const AccuracyReport& r, const KnobSummary& k);

}  // namespace

AccuracySummary summarizeAccuracy(const AccuracyReport& r) {
  AccuracySummary s;
  s.frontier = paretoFrontier(r.points);
  s.knee = frontierKnee(r.points, s.frontier);
  if (s.knee) s.nextCheaper = nextCheaperThan(r.points, s.frontier, *s.knee);
  for (const std::string& knob : r.config.knobs) {
    KnobSummary k;
    k.knob = knob;
    k.order = knobOrder(r.points, knob);
    for (std::size_t i : k.order) {
      if (r.points[i].isDefault && !k.defaultPoint) k.defaultPoint = i;
    }
    k.cheapestInvisible = cheapestInvisible(r.points, k.order);
    k.verdict = knobVerdict(r, k);
    s.knobs.push_back(std::move(k));
  }
  return s;
}

// ---- Verdicts ----------------------------------------------------------------------------------------------------

namespace {

std::string knobName(const std::string& knob) {
  if (knob == "steps") return "ray steps";
  if (knob == "shadow-steps") return "shadow steps";
  if (knob == "epsilon") return "hit epsilon";
  return knob;
}

// "48 steps", "96 shadow steps", "epsilon 0.001", "strict".
std::string settingWords(const AccuracyPoint& p) {
  if (p.knob == "steps") return fmt::format("{:.0f} steps", p.value);
  if (p.knob == "shadow-steps") return fmt::format("{:.0f} shadow steps", p.value);
  return p.label;
}

std::string msText(double ms) {
  if (ms >= 100.0) return fmt::format("{:.0f} ms", ms);
  if (ms >= 10.0) return fmt::format("{:.1f} ms", ms);
  return fmt::format("{:.2f} ms", ms);
}

std::string levelsText(double levels) { return levels == 0.0 ? "0" : fmt::format("{:.2g}", levels); }

std::string percentText(double share) { return fmt::format("{:.2g} %", 100.0 * share); }

// "at 71 % of the default's time (141 against 198 ms)", or that the two cannot be told apart.
std::string timeAgainst(const AccuracyPoint& p, const AccuracyPoint& base, const std::string& whose) {
  const std::string both = fmt::format("{} against {}", msText(p.ms.median), msText(base.ms.median));
  if (indistinguishable(p.ms, base.ms)) return fmt::format("at {} time {} ({})", whose, sameTimeWords(p.ms, base.ms), both);
  return fmt::format("at {:.0f} % of {} time ({})", 100.0 * p.ms.median / base.ms.median, whose, both);
}

const AccuracyPoint* mostAccurate(const AccuracyReport& r, const KnobSummary& k) {
  const AccuracyPoint* best = nullptr;
  for (std::size_t i : k.order) {
    const AccuracyPoint& p = r.points[i];
    // Ties (several settings may match the reference exactly) go to the largest setting: for the step budgets, the
    // most work, which is what "as good as it gets" is measured against.
    if (!best || errorOf(p) <= errorOf(*best)) best = &p;
  }
  return best;
}

// What giving up the chosen setting for a cheaper one would buy, and what it would cost in error. The setting named is
// the least cheaper of those measurably faster; one faster only by the noise of its median is no cheaper setting.
std::string cheaperNote(const AccuracyReport& r, const KnobSummary& k, const AccuracyPoint& chosen) {
  const AccuracyPoint* cheaper = nullptr;
  const AccuracyPoint* byNoise = nullptr;
  for (std::size_t i : k.order) {
    const AccuracyPoint& q = r.points[i];
    if (&q == &chosen || q.ms.median >= chosen.ms.median) continue;
    if (indistinguishable(q.ms, chosen.ms)) {
      if (!byNoise || q.ms.median < byNoise->ms.median) byNoise = &q;
    } else if (!cheaper || q.ms.median > cheaper->ms.median) {
      cheaper = &q;
    }
  }
  if (cheaper) {
    return fmt::format("; {} would save {:.0f} % but its error shows ({} of pixels off by more than one level)",
                       settingWords(*cheaper), 100.0 * (1.0 - cheaper->ms.median / chosen.ms.median),
                       percentText(cheaper->error.shareOverOneLevel));
  }
  if (byNoise) {
    return fmt::format("; no setting measured is faster beyond the noise ({} took {}, {})", settingWords(*byNoise),
                       msText(byNoise->ms.median), sameTimeWords(byNoise->ms, chosen.ms));
  }
  return "; nothing measured is cheaper";
}

// "a", "a and b", "a, b and c".
std::string inWords(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return out;
}

// The other settings among `candidates` whose error cannot be seen either and whose times cannot be told from
// `chosen`'s: which of them is "the cheapest" is then the noise's choice, and the verdict says so.
std::vector<const AccuracyPoint*> asFastAndInvisible(const AccuracyReport& r, const std::vector<std::size_t>& candidates,
                                                     const AccuracyPoint& chosen) {
  std::vector<const AccuracyPoint*> out;
  for (std::size_t i : candidates) {
    const AccuracyPoint& p = r.points[i];
    if (&p != &chosen && againstReference(p) && invisible(p.error) && indistinguishable(p.ms, chosen.ms)) out.push_back(&p);
  }
  return out;
}

// Why a set of ties cannot be told apart: "within the spread" only if every tie had its spread measured.
std::string_view tieWords(const std::vector<std::pair<const TimeSpread*, const TimeSpread*>>& ties) {
  for (const auto& [a, b] : ties) {
    if (!spreadsMeasured(*a, *b)) return sameTimeWords(*a, *b);
  }
  return ties.empty() ? "within the spread" : sameTimeWords(*ties.front().first, *ties.front().second);
}

std::string asFastNote(const std::vector<const AccuracyPoint*>& others, const AccuracyPoint& chosen) {
  if (others.empty()) return "";
  std::vector<std::string> names;
  std::vector<std::pair<const TimeSpread*, const TimeSpread*>> ties;
  bool measured = true;  // every tie's spread: "as fast" only then; from single draws the times were not told apart
  for (const AccuracyPoint* p : others) {
    names.push_back(settingWords(*p));
    ties.emplace_back(&p->ms, &chosen.ms);
    measured = measured && spreadsMeasured(p->ms, chosen.ms);
  }
  if (measured) return fmt::format("; {} {} as fast {}", inWords(names), names.size() == 1 ? "is" : "are", tieWords(ties));
  return fmt::format("; {} could not be told apart from it in time ({})", inWords(names), tieWords(ties));
}

// Steps, shadow steps, epsilon: the cheapest setting whose error cannot be seen, against the most accurate and the
// default.
std::string errorKnobVerdict(const AccuracyReport& r, const KnobSummary& k) {
  const std::string name = knobName(k.knob);
  const AccuracyPoint* best = mostAccurate(r, k);
  if (!k.cheapestInvisible) {
    return fmt::format("{}: no setting keeps 99 % of pixels within one level; the most accurate, {}, is off by {} "
                       "levels on average ({} of pixels by more than one)",
                       name, settingWords(*best), levelsText(errorOf(*best)), percentText(best->error.shareOverOneLevel));
  }
  const AccuracyPoint& chosen = r.points[*k.cheapestInvisible];
  // Tied with the most accurate (several settings may match the reference exactly): no "within" to state.
  std::string line = errorOf(chosen) <= errorOf(*best)
                         ? fmt::format("{}: {} is the cheapest invisible setting (none measured is more accurate)", name,
                                       settingWords(chosen))
                         : fmt::format("{}: {} is within {} levels of {} and invisible (99 % of pixels within one level)",
                                       name, settingWords(chosen), levelsText(errorOf(chosen) - errorOf(*best)),
                                       settingWords(*best));
  std::vector<std::size_t> others;  // the default's time is compared on its own
  std::copy_if(k.order.begin(), k.order.end(), std::back_inserter(others), [&](std::size_t i) { return i != k.defaultPoint; });
  const std::string asFast = asFastNote(asFastAndInvisible(r, others, chosen), chosen);
  if (!k.defaultPoint) return line + asFast;
  const AccuracyPoint& def = r.points[*k.defaultPoint];
  if (&def == &chosen) return line + ", and it is the default" + cheaperNote(r, k, chosen) + asFast;
  return line + ", " + timeAgainst(chosen, def, "the default's") + asFast;
}

std::string modeVerdict(const AccuracyReport& r, const KnobSummary& k) {
  const auto find = [&](const char* label) -> const AccuracyPoint* {
    for (std::size_t i : k.order) {
      if (r.points[i].label == label) return &r.points[i];
    }
    return nullptr;
  };
  const AccuracyPoint* strict = find("strict");
  const AccuracyPoint* fast = find("fast");
  if (!strict || !fast) return "mode: only one mode was measured";
  const std::string errors = fmt::format("mean error {} against {} levels", levelsText(errorOf(*strict)),
                                         levelsText(errorOf(*fast)));
  if (!spreadsMeasured(strict->ms, fast->ms)) {  // as for the effects: a ratio from a single draw is no verdict
    return fmt::format("mode: strict took {:.1f}x the time of fast ({} against {}), from too few rounds to call it "
                       "measured; {}",
                       strict->ms.median / fast->ms.median, msText(strict->ms.median), msText(fast->ms.median), errors);
  }
  if (indistinguishable(strict->ms, fast->ms)) {
    return fmt::format("mode: strict and fast take the same time within the spread ({} against {}); {}",
                       msText(strict->ms.median), msText(fast->ms.median), errors);
  }
  return fmt::format("mode: strict takes {:.1f}x the time of fast ({} against {}); {}", strict->ms.median / fast->ms.median,
                     msText(strict->ms.median), msText(fast->ms.median), errors);
}

std::string debrisVerdict(const AccuracyReport& r, const KnobSummary& k) {
  const AccuracyPoint& first = r.points[k.order.front()];
  const AccuracyPoint& last = r.points[k.order.back()];
  std::string line = fmt::format("debris: a frame costs {} with {} and {} with {} (each cap is another scene: cost only)",
                                 msText(first.ms.median), first.label, msText(last.ms.median), last.label);
  std::vector<std::string> ties;
  std::vector<std::pair<const TimeSpread*, const TimeSpread*>> tied;
  for (std::size_t n = 1; n < k.order.size(); ++n) {
    const AccuracyPoint& a = r.points[k.order[n - 1]];
    const AccuracyPoint& b = r.points[k.order[n]];
    if (indistinguishable(a.ms, b.ms)) {
      ties.push_back(fmt::format("{} and {}", a.label, b.label));
      tied.emplace_back(&a.ms, &b.ms);
    }
  }
  const std::string_view why = tieWords(tied);
  if (!ties.empty() && ties.size() + 1 == k.order.size()) {
    return line + fmt::format("; no cap costs measurably more than the next smaller one ({})", why);
  }
  if (!ties.empty()) line += fmt::format("; {} cost the same {}", fmt::join(ties, ", "), why);
  return line;
}

std::string effectsVerdict(const AccuracyReport& r, const KnobSummary& k) {
  const AccuracyPoint* full = nullptr;
  const AccuracyPoint* all = nullptr;
  std::vector<std::string> differing;
  for (std::size_t i : k.order) {
    const AccuracyPoint& p = r.points[i];
    if (p.value == 0.0) full = &p;
    if (p.isDefault) all = &p;
    if (std::isfinite(p.error.psnr) || p.error.nonFinite != 0) differing.push_back(p.label);
  }
  const std::string images = differing.empty()
                                 ? "every image identical to effects all"
                                 : fmt::format("IMAGES DIFFER from effects all: {}", fmt::join(differing, ", "));
  if (!full || !all || full == all) return "effects: " + images;
  if (!spreadsMeasured(all->ms, full->ms)) {  // a ratio from a single draw is no verdict, however large
    return fmt::format("effects: with every saving a frame took {} against the full workload's {} ({:.1f}x the "
                       "speed), from too few rounds to call it measured; {}",
                       msText(all->ms.median), msText(full->ms.median), full->ms.median / all->ms.median, images);
  }
  if (indistinguishable(all->ms, full->ms)) {
    return fmt::format("effects: the savings save nothing measurable here ({} against {}, within the spread); {}",
                       msText(all->ms.median), msText(full->ms.median), images);
  }
  return fmt::format("effects: with every saving a frame takes {:.0f} % of the full workload's time ({} against {}, "
                     "{:.1f}x the speed); {}",
                     100.0 * all->ms.median / full->ms.median, msText(all->ms.median), msText(full->ms.median),
                     full->ms.median / all->ms.median, images);
}

// A knob whose timing was stopped (Ctrl-C) has some of its settings, in fewer rounds than asked: no verdict.
bool stoppedEarly(const AccuracyReport& r, const std::string& knob) {
  return std::any_of(r.timings.begin(), r.timings.end(),
                     [&](const KnobTiming& t) { return t.knob == knob && t.stoppedBy == "stopped"; });
}

std::string knobVerdict(const AccuracyReport& r, const KnobSummary& k) {
  if (k.order.empty()) return knobName(k.knob) + ": nothing measured (stopped early)";
  if (stoppedEarly(r, k.knob)) {
    return fmt::format("{}: stopped early, with {} timed; no verdict from part of a knob (the table has what was "
                       "measured)", knobName(k.knob), counted(k.order.size(), "setting"));
  }
  if (k.knob == "mode") return modeVerdict(r, k);
  if (k.knob == "debris") return debrisVerdict(r, k);
  if (k.knob == "effects") return effectsVerdict(r, k);
  return errorKnobVerdict(r, k);
}

}  // namespace

// ---- JSON --------------------------------------------------------------------------------------------------------

namespace {

using nlohmann::json;

json optionalIndex(const std::optional<std::size_t>& i) { return i ? json(*i) : json(nullptr); }

json errorJson(const AccuracyPoint& p) {
  if (p.costOnly) return nullptr;
  const ImageError& e = p.error;
  return {{"hdr_mean_abs", e.hdrMeanAbs}, {"hdr_max_abs", e.hdrMaxAbs}, {"display_mean_levels", e.displayMeanLevels},
          {"display_max_levels", e.displayMaxLevels}, {"display_p99_levels", e.displayP99Levels},
          {"display_share_over_one_level", e.shareOverOneLevel},
          {"psnr_db", std::isfinite(e.psnr) ? json(e.psnr) : json("identical")}, {"non_finite", e.nonFinite}};
}

json pointJson(const AccuracyPoint& p) {
  const TimeSpread& t = p.ms;
  return {{"knob", p.knob}, {"setting", p.label}, {"value", p.value}, {"default", p.isDefault},
          {"cost_only", p.costOnly}, {"ms_per_frame", t.median},
          {"ms", {{"min", t.min}, {"q1", t.q1}, {"median", t.median}, {"q3", t.q3}, {"max", t.max}, {"rounds", t.ms}}},
          {"spread", t.spread()}, {"invisible", p.costOnly ? json(nullptr) : json(invisible(p.error))},
          {"error", errorJson(p)}};
}

json knobsJson(const AccuracyReport& r, const AccuracySummary& s) {
  json out = json::array();
  for (const KnobSummary& k : s.knobs) {
    const auto timing = std::find_if(r.timings.begin(), r.timings.end(), [&](const KnobTiming& t) { return t.knob == k.knob; });
    out.push_back({{"knob", k.knob}, {"order", k.order}, {"default", optionalIndex(k.defaultPoint)},
                   {"cheapest_invisible", optionalIndex(k.cheapestInvisible)}, {"verdict", k.verdict},
                   {"rounds", timing == r.timings.end() ? 0u : timing->rounds},
                   {"stopped_by", timing == r.timings.end() ? std::string("not measured") : timing->stoppedBy}});
  }
  return out;
}

// What the back end's frame times are (frame::Frame::milliseconds).
std::string timeSource(const AccuracyReport& r) {
  return r.gpuClock ? "GPU timestamps (Vulkan timestamp queries around each submission)"
                    : "the CPU back end's render time (steady clock)";
}

json reportObject(const AccuracyReport& r) {
  const AccuracySummary s = summarizeAccuracy(r);
  json points = json::array();
  for (const AccuracyPoint& p : r.points) points.push_back(pointJson(p));
  const TimingPlan& plan = r.config.timing;
  return {{"format", "radiance-accuracy-2"}, {"trace", r.traceName}, {"trace_file", r.traceFile},
          {"ticks", r.config.ticks},
          {"width", r.config.width}, {"height", r.config.height},
          {"timing", {{"min_rounds", plan.minRounds}, {"max_rounds", plan.maxRounds}, {"target_spread", plan.targetSpread},
                      {"time_limit_s", plan.timeLimitS}, {"order", "interleaved rounds after one untimed pass per setting"},
                      {"source", timeSource(r)}}},
          {"base", {{"steps", limits::kDefaultRaySteps}, {"shadow_steps", limits::kMaxShadowSteps}, {"hit_epsilon", limits::kHitEpsilon},
                    {"mode", frame::accuracyName(r.config.baseMode)}, {"debris", "the trace's own"}}},
          {"reference", {{"renderer", r.reference}, {"steps", limits::kReferenceRaySteps}, {"shadow_steps", limits::kMaxShadowSteps},
                         {"mode", "strict"}, {"ms_per_frame", r.referenceMs}}},
          {"invisible", {{"share", limits::kInvisibleShare}, {"levels", limits::kInvisibleLevels}}},
          {"backend", r.backend}, {"started", r.started}, {"wall_seconds", r.wallSeconds}, {"complete", r.complete},
          {"points", points}, {"knobs", knobsJson(r, s)}, {"frontier", s.frontier}, {"knee", optionalIndex(s.knee)},
          {"next_cheaper", optionalIndex(s.nextCheaper)}};
}

}  // namespace

std::string accuracyJson(const AccuracyReport& r) { return reportObject(r).dump(2) + "\n"; }

// ---- Page --------------------------------------------------------------------------------------------------------

namespace {

// Draws what the JSON says; computes nothing the page states. Each chart's canvas records what it drew (data-*) so
// that the browser test can check it from the page.
constexpr const char* kAccuracyScript = R"(
(function () {
  const fail = window.reportError_;
  if (typeof Chart === 'undefined') { fail('the charting library did not load'); return; }
  const data = JSON.parse(document.getElementById('accuracy-data').textContent);
  const P = data.points;
  Chart.defaults.color = '#aab2e0';
  Chart.defaults.borderColor = '#23284a';
  Chart.defaults.animation = false;
  const colours = { 'steps': '#35c8ff', 'shadow-steps': '#ffb020', 'epsilon': '#8cff5a', 'mode': '#ff5ca8', 'debris': '#c9a0ff', 'effects': '#7fe0c0' };
  const logKnobs = ['steps', 'shadow-steps', 'epsilon'];
  const knobNames = { 'steps': 'ray steps', 'shadow-steps': 'shadow steps', 'epsilon': 'hit epsilon', 'debris': 'debris cap' };
  const errorOf = p => p.error ? p.error.display_mean_levels : 0;
  const positive = P.filter(p => p.error).flatMap(p => [p.error.display_mean_levels, p.error.display_p99_levels]).filter(v => v > 0);
  // Zero error cannot sit on a log axis: it is drawn at the floor, whose tick reads 0.
  const floor = Math.pow(10, Math.floor(Math.log10(positive.length ? Math.min(...positive) / 2 : 1e-3)));
  const onLog = v => Math.max(v, floor);
  const ceiling = values => Math.pow(10, Math.ceil(Math.log10(Math.max(...values.map(onLog), 1) * 1.01)));
  const levelTicks = v => v <= floor * 1.0001 ? '0' : String(+v.toPrecision(2));
  const ms = v => v >= 100 ? v.toFixed(0) : v >= 10 ? v.toFixed(1) : v.toFixed(2);
  const fixedWidth = s => { s.width = 72; };  // aligned panels: both y axes take the same width
  // Ticks for a log axis of times: 1, 2, 5 times powers of ten, or every whole step where the range is narrow.
  const niceTicks = (lo, hi) => {
    const out = [];
    for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); ++e) {
      [1, 2, 5].forEach(m => { const v = m * Math.pow(10, e); if (v >= lo && v <= hi) out.push(v); });
    }
    if (out.length >= 3) return out;
    const step = Math.pow(10, Math.floor(Math.log10(hi - lo)));
    const fine = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) fine.push(+v.toPrecision(6));
    return fine.length > 10 ? fine.filter((v, i) => i % Math.ceil(fine.length / 8) === 0) : fine;
  };

  // Error bars: whiskers from min to max, a thick bar from q1 to q3 (raw.t), vertical or horizontal.
  const whiskers = { id: 'whiskers', afterDatasetsDraw(chart) {
    const c = chart.ctx;
    chart.data.datasets.forEach((ds, d) => {
      if (!ds.whiskers || !chart.isDatasetVisible(d)) return;
      const meta = chart.getDatasetMeta(d);
      meta.data.forEach((el, i) => {
        const t = ds.data[i].t;
        if (!t) return;
        const horizontal = ds.whiskers === 'x';
        const scale = horizontal ? chart.scales.x : chart.scales.y;
        const at = v => scale.getPixelForValue(v);
        c.save();
        c.strokeStyle = ds.borderColor;
        const line = (a, b, w) => { c.lineWidth = w; c.beginPath();
          if (horizontal) { c.moveTo(at(a), el.y); c.lineTo(at(b), el.y); } else { c.moveTo(el.x, at(a)); c.lineTo(el.x, at(b)); }
          c.stroke(); };
        line(t.min, t.max, 1);
        line(t.q1, t.q3, 4);
        [t.min, t.max].forEach(v => { c.lineWidth = 1; c.beginPath();  // caps
          if (horizontal) { c.moveTo(at(v), el.y - 4); c.lineTo(at(v), el.y + 4); } else { c.moveTo(el.x - 4, at(v)); c.lineTo(el.x + 4, at(v)); }
          c.stroke(); });
        c.restore();
      });
    });
  } };
  // Shaded bands (settings whose error cannot be seen), a labelled horizontal line, text labels beside points.
  const marks = { id: 'marks', beforeDatasetsDraw(chart, args, o) {
    const c = chart.ctx, a = chart.chartArea, x = chart.scales.x;
    (o.bands || []).forEach(b => {
      const x0 = Math.max(a.left, x.getPixelForValue(b[0]) - 6), x1 = Math.min(a.right, x.getPixelForValue(b[1]) + 6);
      c.save(); c.fillStyle = 'rgba(140,255,90,0.10)'; c.fillRect(x0, a.top, x1 - x0, a.bottom - a.top);
      c.fillStyle = '#8cff5a'; c.font = '11px system-ui'; c.fillText(o.bandLabel || '', x0 + 4, a.top + 12); c.restore();
    });
    if (o.hLine) {
      const y = chart.scales.y.getPixelForValue(o.hLine.y);
      c.save(); c.strokeStyle = '#ff6b6b'; c.setLineDash([6, 4]); c.beginPath(); c.moveTo(a.left, y); c.lineTo(a.right, y); c.stroke();
      c.fillStyle = '#ff9b9b'; c.font = '11px system-ui'; c.textAlign = 'right'; c.fillText(o.hLine.label, a.right - 4, y + 13); c.restore();
    }
  }, afterDatasetsDraw(chart, args, o) {
    const c = chart.ctx, a = chart.chartArea;
    chart.data.datasets.forEach((ds, d) => {
      if (!ds.labels) return;
      chart.getDatasetMeta(d).data.forEach((el, i) => {
        c.save(); c.fillStyle = ds.labelColour || '#ffffff'; c.font = '11px system-ui';
        const text = ds.labels[i], w = c.measureText(text).width;
        const tx = Math.min(Math.max(el.x + 8, a.left), a.right - w), ty = el.y + (i % 2 ? 16 : -8);
        c.fillText(text, tx, Math.min(Math.max(ty, a.top + 10), a.bottom - 4)); c.restore();
      });
    });
  } };
  Chart.register(whiskers, marks);

  const charts = [];
  const done = (canvas, chart, extra) => {
    canvas.dataset.rendered = chart.width > 0 && chart.height > 0 ? 'yes' : 'no';
    Object.assign(canvas.dataset, extra || {});
    charts.push(chart);
  };
  const tooltip = { callbacks: { label: ctx => {
    const p = ctx.raw.p;
    if (!p) return ctx.dataset.label;
    const lines = [p.setting + ': ' + ms(p.ms.median) + ' ms/frame (min ' + ms(p.ms.min) + ', max ' + ms(p.ms.max) + ', ' + p.ms.rounds.length + ' rounds)'];
    if (p.error) lines.push('display mean ' + p.error.display_mean_levels.toFixed(3) + ', P99 ' + p.error.display_p99_levels + ', max ' +
                            p.error.display_max_levels + ' levels; ' + (100 * p.error.display_share_over_one_level).toFixed(2) + ' % > 1 level');
    return lines; } } };
  const timeOf = p => ({ min: p.ms.min, q1: p.ms.q1, q3: p.ms.q3, max: p.ms.max });

  const categorical = knob => knob === 'mode' || knob === 'effects';
  // Where a setting sits on its knob's x axis: its value, or its place for the categories (mode, effects).
  const xOf = (knob, p, i) => categorical(knob) ? i : p.value;
  // Runs of settings (in the knob's order) whose error cannot be seen, as [first x, last x].
  const invisibleBands = (knob, points) => {
    const bands = []; let run = null;
    points.forEach((p, i) => { const x = xOf(knob, p, i);
      if (p.invisible) { run = run || [x, x]; run[1] = x; } else if (run) { bands.push(run); run = null; } });
    if (run) bands.push(run);
    return bands;
  };

  const xScale = (knob, points) => {
    const values = points.map(p => p.value);
    if (categorical(knob)) return { type: 'category', labels: points.map(p => p.setting), offset: true };
    const log = logKnobs.includes(knob);
    const s = { type: log ? 'logarithmic' : 'linear', title: { display: true, text: knobNames[knob] || knob },
      afterBuildTicks: axis => { axis.ticks = values.map(v => ({ value: v })); },
      ticks: { callback: v => String(+(+v).toPrecision(4)) } };
    if (log) { s.min = Math.min(...values) / 1.25; s.max = Math.max(...values) * 1.25; }
    else { const span = Math.max(...values) - Math.min(...values) || 1; s.min = Math.min(...values) - span * 0.05; s.max = Math.max(...values) + span * 0.05; }
    return s;
  };
  const errorPanel = (canvas, knob, points) => {
    const mean = points.map((p, i) => ({ x: xOf(knob, p, i), y: onLog(errorOf(p)), p }));
    const p99 = points.map((p, i) => ({ x: xOf(knob, p, i), y: onLog(p.error.display_p99_levels), p }));
    const chart = new Chart(canvas, { type: 'line',
      data: { datasets: [
        { label: 'mean display error', data: mean, borderColor: colours[knob], backgroundColor: points.map(p => p.invisible ? colours[knob] : 'transparent'),
          pointRadius: 5, pointBorderWidth: 2, showLine: !categorical(knob) },
        { label: '99th percentile of pixels', data: p99, borderColor: '#d8dcf0', borderDash: [4, 3], backgroundColor: 'transparent', pointRadius: 3,
          showLine: !categorical(knob) } ] },
      options: { maintainAspectRatio: false, parsing: false, layout: { padding: { right: 12 } },
        scales: { x: xScale(knob, points), y: { type: 'logarithmic', min: floor, max: ceiling(mean.concat(p99).map(e => e.y)), afterFit: fixedWidth, ticks: { callback: levelTicks },
                                                  title: { display: true, text: 'error (8-bit levels)' } } },
        plugins: { legend: { labels: { boxWidth: 14 } }, tooltip,
          marks: { bands: invisibleBands(knob, points), bandLabel: 'invisible: 99 % of pixels within one level',
                   hLine: { y: data.invisible.levels, label: 'one level: the 99th percentile above it shows' } } } } });
    done(canvas, chart, { order: points.map(p => p.setting).join('|') });
  };

  const timePanel = (canvas, knob, points) => {
    const xy = points.map((p, i) => ({ x: xOf(knob, p, i), y: p.ms.median, t: timeOf(p), p }));
    const chart = new Chart(canvas, { type: knob === 'effects' ? 'bar' : 'line',
      data: { datasets: [{ label: 'ms per frame: median; bars q1-q3, whiskers min-max', data: xy, borderColor: colours[knob],
                           backgroundColor: knob === 'effects' ? 'rgba(127,224,192,0.35)' : colours[knob], pointRadius: 4, whiskers: 'y',
                           showLine: !categorical(knob) }] },
      options: { maintainAspectRatio: false, parsing: false, layout: { padding: { right: 12 } },
        scales: { x: xScale(knob, points), y: { beginAtZero: true, suggestedMax: Math.max(...points.map(p => p.ms.max)), afterFit: fixedWidth,
                                                title: { display: true, text: 'ms per frame' } } },
        plugins: { legend: { labels: { boxWidth: 14 } }, tooltip } } });
    done(canvas, chart, { order: points.map(p => p.setting).join('|') });
  };

  const summaryChart = canvas => {
    const comparable = P.map((p, i) => ({ p, i })).filter(e => e.p.error && e.p.knob !== 'effects');
    const at = e => ({ x: e.p.ms.median, y: onLog(errorOf(e.p)), t: timeOf(e.p), p: e.p });
    const knobs = [...new Set(comparable.map(e => e.p.knob))];
    const datasets = knobs.map(k => ({ label: knobNames[k] || k, data: comparable.filter(e => e.p.knob === k).map(at), borderColor: colours[k],
      backgroundColor: comparable.filter(e => e.p.knob === k).map(e => e.p.invisible ? colours[k] : 'transparent'),
      pointRadius: 4, pointBorderWidth: 2, showLine: false, whiskers: 'x' }));
    const frontier = data.frontier.map(i => ({ p: P[i], i }));
    datasets.unshift({ label: 'Pareto frontier (nothing beats these on both)', data: frontier.map(at), showLine: true, borderColor: '#ffffff',
      backgroundColor: 'transparent', pointRadius: 0, borderWidth: 1.5, labels: frontier.map(e => e.p.setting), labelColour: '#ffffff' });
    const defaults = comparable.filter(e => e.p.default);
    datasets.push({ label: 'default setting', data: defaults.map(at), showLine: false, pointStyle: 'star', pointRadius: 11,
      borderColor: '#ffe45c', backgroundColor: 'transparent', borderWidth: 2 });
    if (data.knee !== null) datasets.push({ label: 'knee: cheapest invisible', data: [at({ p: P[data.knee] })], showLine: false,
      pointStyle: 'rectRot', pointRadius: 10, borderColor: '#8cff5a', backgroundColor: 'transparent', borderWidth: 2 });
    const chart = new Chart(canvas, { type: 'scatter', data: { datasets },
      options: { maintainAspectRatio: false, parsing: false, layout: { padding: { right: 16 } },
        scales: { x: { type: 'logarithmic', title: { display: true, text: 'ms per frame (median; whiskers min-max)' },
                       suggestedMin: Math.min(...comparable.map(e => e.p.ms.min)) / 1.05, suggestedMax: Math.max(...comparable.map(e => e.p.ms.max)) * 1.05,
                       afterBuildTicks: axis => { axis.ticks = niceTicks(axis.min, axis.max).map(v => ({ value: v })); },
                       ticks: { callback: v => String(+(+v).toPrecision(3)) } },
                  y: { type: 'logarithmic', min: floor, max: ceiling(comparable.map(e => errorOf(e.p))), ticks: { callback: levelTicks }, title: { display: true, text: 'mean display error (8-bit levels; filled: invisible)' } } },
        plugins: { legend: { labels: { boxWidth: 14 } }, tooltip,
          zoom: { zoom: { wheel: { enabled: true }, drag: { enabled: true, modifierKey: 'shift' }, mode: 'xy' }, pan: { enabled: true, mode: 'xy' } } } } });
    done(canvas, chart, { frontier: frontier.map(e => e.p.setting).join('|'), defaults: String(defaults.length) });
  };

  document.querySelectorAll('canvas[data-chart]').forEach(canvas => {
    const kind = canvas.dataset.chart, knob = canvas.dataset.knob;
    const order = knob ? data.knobs.find(k => k.knob === knob).order.map(i => P[i]) : [];
    if (kind === 'summary') summaryChart(canvas);
    else if (kind === 'error') errorPanel(canvas, knob, order);
    else timePanel(canvas, knob, order);
  });

  // Pictures: shown scaled to the page; a click shows one at full size (small frames enlarged by whole pixels).
  const zoom = document.getElementById('zoom');
  document.querySelectorAll('figure img').forEach(img => img.addEventListener('click', () => {
    const big = zoom.querySelector('img');
    big.src = img.src;
    const k = Math.max(1, Math.floor(Math.min(innerWidth / img.naturalWidth, innerHeight / img.naturalHeight)));
    big.style.width = img.naturalWidth * k + 'px';
    zoom.hidden = false;
  }));
  zoom.addEventListener('click', () => { zoom.hidden = true; });

  document.body.dataset.charts = String(charts.length);
  const fits = () => { document.body.dataset.fits = document.documentElement.scrollWidth <= innerWidth ? 'yes' : 'no'; };
  fits();
  window.addEventListener('load', fits);
})();
)";

std::string cell(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : "identical"; }

// "3 rounds; stopped by: time limit"
std::string roundsText(const KnobTiming& t) {
  return fmt::format("{} round{}; stopped by: {}", t.rounds, t.rounds == 1 ? "" : "s", escapeHtml(t.stoppedBy));
}

std::string knobTitle(const std::string& knob) {
  if (knob == "debris") return "debris (cost only: each cap is another scene)";
  if (knob == "effects") return "effects: time per frame (every image must equal effects all)";
  return knobName(knob) + ": error and time by setting";
}

// "72 %" of the default's median, "≈" where the two cannot be told apart (within the spread, or from too few rounds
// to tell: then the ratio of the medians, marked as unmeasured), "default" for the default itself.
std::string againstDefault(const AccuracyReport& r, const KnobSummary& k, const AccuracyPoint& p) {
  if (!k.defaultPoint) return "";
  const AccuracyPoint& def = r.points[*k.defaultPoint];
  if (&p == &def) return "default";
  if (!spreadsMeasured(p.ms, def.ms)) {
    return fmt::format("{:.0f} % (too few rounds to compare)", 100.0 * p.ms.median / def.ms.median);
  }
  if (indistinguishable(p.ms, def.ms)) return "&asymp; (within spread)";
  return fmt::format("{:.0f} %", 100.0 * p.ms.median / def.ms.median);
}

// Four significant digits at most: the spread is rarely better than a percent.
std::string msCell(double ms) { return ms >= 100.0 ? fmt::format("{:.0f}", ms) : fmt::format("{:.3g}", ms); }

std::string tableRow(const AccuracyReport& r, const KnobSummary& k, const AccuracyPoint& p) {
  const TimeSpread& t = p.ms;
  // One or two rounds have no spread to speak of: their IQR is shown as not measured, not as 0 %.
  const std::string spread = t.ms.size() < limits::kAccuracySpreadRounds ? std::string("&ndash;")
                                                                          : fmt::format("{:.1f} %", 100.0 * t.spread());
  const std::string times = fmt::format("<td>{}</td><td>{}&ndash;{}</td><td>{}</td><td>{}</td>", msCell(t.median),
                                        msCell(t.min), msCell(t.max), spread, againstDefault(r, k, p));
  const std::string name = fmt::format("<th>{}{}</th>", escapeHtml(p.label), p.isDefault ? " <span class=\"tag\">default</span>" : "");
  if (p.costOnly) return fmt::format("<tr>{}{}<td colspan=\"7\" class=\"note\">cost only (a different scene)</td></tr>\n", name, times);
  const ImageError& e = p.error;
  return fmt::format("<tr class=\"{}\">{}{}<td>{:.3g}</td><td>{:.3f}</td><td>{}</td><td>{}</td><td>{:.2f} %</td><td>{}</td><td>{}</td></tr>\n",
                     invisible(e) ? "invisible" : "visible", name, times, e.hdrMeanAbs, e.displayMeanLevels,
                     e.displayP99Levels, e.displayMaxLevels, 100.0 * e.shareOverOneLevel, cell(e.psnr, 1),
                     invisible(e) ? "invisible" : "shows");
}

std::string settingsTable(const AccuracyReport& r, const AccuracySummary& s) {
  std::string rows;
  for (const KnobSummary& k : s.knobs) {
    const auto timing = std::find_if(r.timings.begin(), r.timings.end(), [&](const KnobTiming& t) { return t.knob == k.knob; });
    const std::string rounds = timing == r.timings.end() ? std::string()
                                                         : fmt::format(" <span class=\"meta\">({})</span>", roundsText(*timing));
    rows += fmt::format("<tr class=\"group\"><th colspan=\"12\">{}{}</th></tr>\n", escapeHtml(knobName(k.knob)), rounds);
    for (std::size_t i : k.order) rows += tableRow(r, k, r.points[i]);
  }
  return "<div class=\"scroll\"><table><thead><tr><th>setting</th><th>ms/frame (median)</th><th>min&ndash;max</th>"
         "<th>IQR / median</th><th>against the default</th><th>HDR mean |e|</th><th>display mean</th>"
         "<th>P99</th><th>max</th><th>&gt; 1 level</th><th>PSNR, display (dB)</th><th>to the eye</th></tr></thead><tbody>\n" +
         rows + "</tbody></table></div>\n";
}

std::string knobSections(const AccuracyReport& r, const AccuracySummary& s) {
  std::string out;
  for (const KnobSummary& k : s.knobs) {
    const auto timing = std::find_if(r.timings.begin(), r.timings.end(), [&](const KnobTiming& t) { return t.knob == k.knob; });
    const std::string rounds = timing == r.timings.end()
                                   ? std::string()
                                   : fmt::format(" <span class=\"meta\">({})</span>", roundsText(*timing));
    out += fmt::format("<h2>{}</h2>\n<p class=\"verdict\">{}{}</p>\n", escapeHtml(knobTitle(k.knob)), escapeHtml(k.verdict), rounds);
    if (k.order.empty()) continue;  // stopped before this knob was timed: nothing to draw
    const bool hasError = k.knob != "debris" && k.knob != "effects";
    if (hasError) out += fmt::format("<div class=\"chart panel\"><canvas data-chart=\"error\" data-knob=\"{}\"></canvas></div>\n", k.knob);
    out += fmt::format("<div class=\"chart panel\"><canvas data-chart=\"time\" data-knob=\"{}\"></canvas></div>\n", k.knob);
  }
  return out;
}

// Narrower pictures are shown enlarged in their column (at least 300 px wide on the page).
constexpr std::uint32_t kPixelatedBelowWidth = 400;

std::string picturesHtml(const AccuracyReport& r, std::span<const std::string> pngBase64) {
  std::string out;
  for (std::size_t i = 0; i < r.pictures.size() && i < pngBase64.size(); ++i) {
    // Scaled to their column (small frames up, pixelated; large ones down); a click shows one at full size.
    const bool enlarged = r.pictures[i].width < kPixelatedBelowWidth;  // whole pixels when enlarged, smooth when shrunk
    out += fmt::format("<figure><img alt=\"{0}\" title=\"click: full size\" src=\"data:image/png;base64,{1}\" width=\"{2}\" "
                       "height=\"{3}\"{4}><figcaption>{0} ({2}x{3})</figcaption></figure>\n",
                       escapeHtml(r.pictures[i].title), pngBase64[i], r.pictures[i].width, r.pictures[i].height,
                       enlarged ? " class=\"pixels\"" : "");
  }
  return out.empty() ? out : "<div class=\"pictures\">\n" + out + "</div>\n";
}

// Says which pictures follow: the knee and the next cheaper setting are shown only where the frontier has them.
std::string picturesTitle(const AccuracySummary& s) {
  if (s.knee && s.nextCheaper) return "The reference, the knee, and the next cheaper setting";
  if (s.knee) return "The reference and the knee (no cheaper setting on the frontier)";
  return "The reference";
}

bool everySpreadMeasured(const AccuracyReport& r) {
  return std::all_of(r.points.begin(), r.points.end(),
                     [](const AccuracyPoint& p) { return spreadsMeasured(p.ms, p.ms); });
}

std::string answer(const AccuracyReport& r, const AccuracySummary& s) {
  std::string out = "<ul class=\"verdicts\">\n";
  if (s.knee) {
    const AccuracyPoint& k = r.points[*s.knee];
    out += fmt::format("<li><b>The cheapest setting measured whose error you cannot see: {}{}</b> ({} a frame, mean error "
                       "{} levels, {} of pixels off by more than one level){}{}.</li>\n",
                       escapeHtml(k.label), k.isDefault ? " (the default)" : "", msText(k.ms.median), levelsText(errorOf(k)), percentText(k.error.shareOverOneLevel),
                       s.nextCheaper ? fmt::format("; the next cheaper on the frontier, {}, shows", escapeHtml(r.points[*s.nextCheaper].label))
                                     : std::string(),
                       escapeHtml(asFastNote(asFastAndInvisible(r, everyIndex(r.points), k), k)));
    if (!everySpreadMeasured(r)) {
      out += fmt::format("<li>Some settings were timed in fewer than {0} rounds: their times rank by a draw of the "
                         "noise, and the cheapest setting above is a guess until they are timed with --repeats {0} or "
                         "more.</li>\n",
                         limits::kAccuracySpreadRounds);
    }
  } else if (!s.frontier.empty()) {
    out += "<li><b>No setting measured keeps 99 % of pixels within one level of the reference.</b></li>\n";
  }
  for (const KnobSummary& k : s.knobs) out += "<li>" + escapeHtml(k.verdict) + "</li>\n";
  return out + "</ul>\n";
}

constexpr const char* kStyle = R"(body{margin:0;background:#0b0d17;color:#d8dcf0;font:14px/1.45 system-ui,sans-serif}
main{max-width:1200px;margin:0 auto;padding:24px;box-sizing:border-box}
h1{margin:0;font-size:22px;color:#8fe9ff}h2{font-size:16px;margin:28px 0 4px;color:#b9c2ff}
.verdicts{padding-left:20px}.verdicts li{margin:3px 0}.verdict{margin:0 0 8px}.meta,.meta span{color:#8088b8}
.scroll{max-width:100%;overflow-x:auto}
table{border-collapse:collapse;width:100%;font-variant-numeric:tabular-nums}th,td{padding:3px 6px;border-bottom:1px solid #23284a;text-align:right;white-space:nowrap}td.note{text-align:left;color:#8088b8}
th:first-child{text-align:left}thead th{color:#9aa3d6;white-space:normal}tr.group th{text-align:left;color:#8fe9ff;padding-top:12px}tr.group .meta{font-weight:normal;font-size:12px}
tr.visible td:last-child{color:#ff9b9b}tr.invisible td:last-child{color:#8cff5a}.tag{color:#ffe45c;font-size:11px}
.chart{background:#11142a;border:1px solid #23284a;border-radius:8px;padding:10px;height:420px;position:relative;box-sizing:border-box}
.chart.panel{height:250px;margin-top:6px}
.pictures{display:grid;grid-template-columns:repeat(auto-fill,minmax(300px,1fr));gap:12px}
figure{margin:0;min-width:0}figure img{display:block;width:100%;height:auto;max-width:100%;border:1px solid #23284a;cursor:zoom-in}img.pixels{image-rendering:pixelated}
figcaption{color:#9aa3d6;font-size:12px}
#zoom{position:fixed;inset:0;background:rgba(5,6,12,0.92);overflow:auto;z-index:10;cursor:zoom-out}#zoom img{display:block;margin:auto;image-rendering:pixelated}
#errors{white-space:pre-wrap;background:#401018;border:1px solid #ff6b6b;color:#ffb3b3;padding:8px})";

std::string metaLine(const AccuracyReport& r) {
  std::string ticks;
  for (std::uint32_t t : r.config.ticks) ticks += fmt::format("{}{}", ticks.empty() ? "" : ", ", t);
  const TimingPlan& plan = r.config.timing;
  return fmt::format(
      "<p class=\"meta\"><span>trace</span> {} · <span>frames</span> {} · <span>size</span> {}x{} · <span>measured on</span> "
      "{} · <span>times</span> {}, the median of interleaved rounds (one untimed pass per setting first; {} to {} rounds, "
      "until IQR &le; {:.0f} % of the median or {:.0f} s a knob) · <span>reference</span> {} ({} steps, {} shadow steps, "
      "strict; {:.0f} ms/frame) · <span>defaults</span> {} steps, {} shadow steps, epsilon {}, {} mode · "
      "<span>invisible</span> 99 % of pixels within one 8-bit level in every frame · <span>started</span> {} · {:.0f} s{}</p>\n",
      escapeHtml(r.traceName), ticks, r.config.width, r.config.height, escapeHtml(r.backend), timeSource(r), plan.minRounds,
      plan.maxRounds, 100.0 * plan.targetSpread, plan.timeLimitS, escapeHtml(r.reference), limits::kReferenceRaySteps,
      limits::kMaxShadowSteps, r.referenceMs, limits::kDefaultRaySteps, limits::kMaxShadowSteps, limits::kHitEpsilon,
      frame::accuracyName(r.config.baseMode), r.started, r.wallSeconds, r.complete ? "" : " · <b>INCOMPLETE</b>");
}

}  // namespace

std::string accuracyHtml(const AccuracyReport& r, std::span<const std::string> pngBase64) {
  const AccuracySummary s = summarizeAccuracy(r);
  std::string page = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                     "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
                     "<title>Radiance accuracy sweep</title>\n<style>";
  page += kStyle;
  page += "</style></head><body><main>\n<h1>RADIANCE · what accuracy costs</h1>\n";
  page += html::kErrorBox;
  page += metaLine(r);
  page += "<h2>The answer</h2>\n" + answer(r, s);
  if (!s.frontier.empty()) {
    page += "<h2>Every setting: error against time, and the Pareto frontier</h2>\n"
            "<div class=\"chart\"><canvas data-chart=\"summary\"></canvas></div>\n";
  }
  const std::string pictures = picturesHtml(r, pngBase64);
  if (!pictures.empty()) page += fmt::format("<h2>{} (click for full size)</h2>\n", picturesTitle(s)) + pictures;
  page += knobSections(r, s);
  page += "<h2>Every setting</h2>\n" + settingsTable(r, s) + "</main>\n<div id=\"zoom\" hidden><img alt=\"full size\"></div>\n";
  page += "<script id=\"accuracy-data\" type=\"application/json\">" + html::scriptJson(reportObject(r).dump()) + "</script>\n";
  page += html::chartLibrary();
  page += fmt::format("<script>{}</script>\n</body></html>\n", kAccuracyScript);
  return page;
}

}  // namespace rad::bench
