// tools/bench/interleave.cpp — the accuracy sweep's clock discipline: one untimed pass per setting, then the settings
// in interleaved rounds (ABC ABC ..., never AAA BBB) until their spread is small or the time is up. Interleaving
// spreads whatever drifts over the run (a neighbour's load, clocks, caches) over every setting alike, so that what
// tells two settings apart is the settings.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "bench.h"

namespace rad::bench {

Status checkTimingPlan(const TimingPlan& plan) {
  if (plan.minRounds < 1 || plan.minRounds > limits::kAccuracyRoundsLimit) {
    return badInput(fmt::format("--repeats must be 1..{}", limits::kAccuracyRoundsLimit));
  }
  if (plan.maxRounds < plan.minRounds || plan.maxRounds > limits::kAccuracyRoundsLimit) {
    return badInput(fmt::format("--max-repeats must be --repeats ({})..{}", plan.minRounds, limits::kAccuracyRoundsLimit));
  }
  if (!(plan.targetSpread > 0.0 && plan.targetSpread <= 1.0)) {
    return badInput("--target-spread must be above 0 and at most 1 (the interquartile range as a share of the median)");
  }
  if (!(plan.timeLimitS >= 0.0 && plan.timeLimitS <= limits::kAccuracyMaxTimeLimitS)) {
    return badInput(fmt::format("--time-limit must be 0..{} seconds", limits::kAccuracyMaxTimeLimitS));
  }
  return success();
}

TimeSpread spreadOf(std::vector<double> ms) {
  TimeSpread t;
  t.ms = ms;
  if (ms.empty()) return t;
  t.min = *std::min_element(ms.begin(), ms.end());
  t.max = *std::max_element(ms.begin(), ms.end());
  t.q1 = percentile(ms, 0.25);
  t.median = percentile(ms, 0.5);
  t.q3 = percentile(std::move(ms), 0.75);
  return t;
}

// Fewer rounds than the spread is judged from cannot tell two times apart either: one round each has min == max, and
// would rank settings by a single draw of the noise.
bool spreadsMeasured(const TimeSpread& a, const TimeSpread& b) {
  return a.ms.size() >= limits::kAccuracySpreadRounds && b.ms.size() >= limits::kAccuracySpreadRounds;
}

bool indistinguishable(const TimeSpread& a, const TimeSpread& b) {
  if (!spreadsMeasured(a, b)) return true;
  return a.min <= b.max && b.min <= a.max;
}

std::string_view sameTimeWords(const TimeSpread& a, const TimeSpread& b) {
  return spreadsMeasured(a, b) ? "within the spread" : "with too few rounds to tell apart";
}

namespace {

bool spreadsSmall(const std::vector<std::vector<double>>& rounds, double target) {
  return std::all_of(rounds.begin(), rounds.end(),
                     [&](const std::vector<double>& ms) { return spreadOf(ms).spread() <= target; });
}

}  // namespace

Result<Interleaved> timeInterleaved(std::size_t settings, const TimingPlan& plan, const TimePass& pass,
                                    const std::function<double()>& nowSeconds) {
  if (auto s = checkTimingPlan(plan); !s) return s.error();
  std::vector<std::vector<double>> times(settings);
  Interleaved out;
  const auto finish = [&](std::string stoppedBy, bool complete) {
    out.stoppedBy = std::move(stoppedBy);
    out.complete = complete;
    for (std::vector<double>& ms : times) out.settings.push_back(spreadOf(std::move(ms)));
    return out;
  };
  for (std::size_t i = 0; i < settings; ++i) {
    auto done = pass(i, Pass::WarmUp);
    if (!done) return done.error();
    if (!*done) return finish("stopped", false);
  }
  const double began = nowSeconds();
  while (true) {
    for (std::size_t i = 0; i < settings; ++i) {
      auto ms = pass(i, Pass::Timed);
      if (!ms) return ms.error();
      if (!*ms) return finish("stopped", false);
      times[i].push_back(**ms);
    }
    ++out.rounds;
    if (out.rounds < plan.minRounds) continue;
    if (plan.timeLimitS <= 0.0) return finish("repeats", true);  // --time-limit 0: exactly --repeats rounds
    // One or two rounds have no spread worth the name: they never end the timing on it.
    const bool judged = out.rounds >= limits::kAccuracySpreadRounds;
    if (judged && spreadsSmall(times, plan.targetSpread)) return finish("spread", true);
    if (out.rounds >= plan.maxRounds) return finish("max rounds", true);
    if (nowSeconds() - began >= plan.timeLimitS) return finish("time limit", true);
  }
}

}  // namespace rad::bench
