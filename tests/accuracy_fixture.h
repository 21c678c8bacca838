// tests/accuracy_fixture.h — a made-up accuracy sweep whose answers are known by construction (shared by
// accuracy_test.cpp and the page fixture that the browser test opens). The times are deliberately not monotone in
// the setting (32 steps run faster than 16), the settings are listed out of order, an effects setting has no error
// and is cheaper than most (it must stay off the frontier: its error is against "effects all", not the reference),
// and two debris caps cost the same within their spread.
//
// Mean display error (levels) against median time (ms), with the P99 that decides what can be seen:
//
//   setting          ms    mean   P99   beaten by             on the frontier
//   steps 8         100   12     200    -                     yes (the fastest)
//   steps 16        130    8     150    steps 32 (120, 2.0)   no
//   steps 32        120    2.0    40    -                     yes
//   steps 48        141    0.52    1    -                     yes: the knee (cheapest with P99 <= 1)
//   steps 72 (def)  198    0.1     1    epsilon 0.001         no
//   steps 1024      250    0.02    0    -                     yes
//   epsilon 0.0001  210    0.3     2    epsilon 0.001         no
//   epsilon 0.001   195    0.1     1    -                     yes
//   epsilon 0.01    190    1.0     3    steps 48              no
//   strict          900    0.01    0    -                     yes (the most accurate)
//   fast (def)      197    0.1     1    epsilon 0.001         no
//
// Frontier by time: steps 8, steps 32, steps 48, epsilon 0.001, steps 1024, strict. Knee: steps 48; the next cheaper
// on the frontier: steps 32.
#pragma once
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>
#include <string>
#include <vector>

#include "tools/bench/bench.h"

namespace rad::test {

// Three rounds at median `ms`, 1 % either side (an IQR of 1 %), unless the rounds are given.
inline bench::TimeSpread roundsAround(double ms) { return bench::spreadOf({ms * 0.99, ms, ms * 1.01}); }

inline bench::AccuracyPoint syntheticPoint(const std::string& knob, const std::string& label, double value, double ms,
                                           double meanLevels, int p99, bool isDefault = false) {
  bench::AccuracyPoint p;
  p.knob = knob;
  p.label = label;
  p.value = value;
  p.isDefault = isDefault;
  p.ms = roundsAround(ms);
  p.error.displayMeanLevels = meanLevels;
  p.error.displayP99Levels = p99;
  p.error.displayMaxLevels = p99 + 10;
  p.error.shareOverOneLevel = p99 > 1 ? 0.04 : 0.004;
  p.error.hdrMeanAbs = meanLevels / 255.0;
  p.error.psnr = meanLevels == 0.0 ? std::numeric_limits<double>::infinity() : 50.0 - 10.0 * std::log10(1.0 + meanLevels);
  return p;
}

inline bench::AccuracyReport syntheticSweep() {
  bench::AccuracyReport r;
  r.config.width = 854;
  r.config.height = 480;
  r.config.ticks = {1000, 1500, 2000};
  r.config.knobs = {"steps", "epsilon", "mode", "debris", "effects"};
  r.traceName = "bench_2";
  r.backend = "gpu: synthetic device";
  r.reference = "cpu (synthetic)";
  r.started = "2026-01-01 00:00:00";
  r.referenceMs = 5000.0;
  r.wallSeconds = 60.0;
  auto& p = r.points;
  // Out of order on purpose: the page must order by setting.
  p.push_back(syntheticPoint("steps", "steps 72", 72, 198, 0.1, 1, true));
  p.push_back(syntheticPoint("steps", "steps 8", 8, 100, 12, 200));
  p.push_back(syntheticPoint("steps", "steps 1024", 1024, 250, 0.02, 0));
  p.push_back(syntheticPoint("steps", "steps 32", 32, 120, 2.0, 40));
  p.push_back(syntheticPoint("steps", "steps 16", 16, 130, 8, 150));
  p.push_back(syntheticPoint("steps", "steps 48", 48, 141, 0.52, 1));
  p.push_back(syntheticPoint("epsilon", "epsilon 0.01", 0.01, 190, 1.0, 3));
  p.back().ms = bench::spreadOf({180, 190, 200});  // overlaps epsilon 0.001: not measurably faster
  p.push_back(syntheticPoint("epsilon", "epsilon 0.001", 0.001, 195, 0.1, 1, true));
  p.push_back(syntheticPoint("epsilon", "epsilon 0.0001", 0.0001, 210, 0.3, 2));
  p.push_back(syntheticPoint("mode", "fast", 1, 197, 0.1, 1, true));
  p.push_back(syntheticPoint("mode", "strict", 0, 900, 0.01, 0));
  for (auto [cap, ms] : {std::pair{640.0, 300.0}, {0.0, 50.0}, {80.0, 100.0}, {320.0, 101.0}}) {
    bench::AccuracyPoint d = syntheticPoint("debris", "debris " + std::to_string(static_cast<int>(cap)), cap, ms, 0, 0);
    d.costOnly = true;
    d.error = {};
    p.push_back(d);
  }
  p.push_back(syntheticPoint("effects", "effects needed (all savings)", 3, 160, 0.0, 0, true));
  p.push_back(syntheticPoint("effects", "effects all (no savings)", 0, 400, 0.0, 0));
  for (const std::string& knob : r.config.knobs) r.timings.push_back({knob, 3, "spread"});
  return r;
}

}  // namespace rad::test
