// tests/accuracy_test.cpp — the accuracy sweep's page builder on a made-up sweep whose answers are known by
// construction (tests/accuracy_fixture.h: the frontier, the knee, the order of every knob's x axis, the verdicts),
// the interleaved timer against a fake clock (which setting ran when, and why it stopped), the spread statistics, and
// the 99th-percentile error by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "accuracy_fixture.h"

namespace rad::bench {
namespace {

std::vector<std::string> labelsOf(const AccuracyReport& r, const std::vector<std::size_t>& indices) {
  std::vector<std::string> out;
  for (std::size_t i : indices) out.push_back(r.points[i].label);
  return out;
}

const KnobSummary& knob(const AccuracySummary& s, const std::string& name) {
  for (const KnobSummary& k : s.knobs) {
    if (k.knob == name) return k;
  }
  throw std::runtime_error("no knob " + name);
}

// ---- The page builder on the made-up sweep -----------------------------------------------------------------------

TEST(AccuracySummary, FrontierIsExactlyTheUnbeatenSettingsByTime) {
  const AccuracyReport r = test::syntheticSweep();
  const AccuracySummary s = summarizeAccuracy(r);
  EXPECT_EQ(labelsOf(r, s.frontier), (std::vector<std::string>{"steps 8", "steps 32", "steps 48", "epsilon 0.001",
                                                               "steps 1024", "strict"}));
  ASSERT_TRUE(s.knee.has_value());
  EXPECT_EQ(r.points[*s.knee].label, "steps 48");  // the cheapest on the frontier with P99 <= 1 level
  ASSERT_TRUE(s.nextCheaper.has_value());
  EXPECT_EQ(r.points[*s.nextCheaper].label, "steps 32");
}

TEST(AccuracySummary, EffectsAndDebrisStayOffTheFrontier) {
  AccuracyReport r = test::syntheticSweep();
  // Error 0 at 160 ms would beat half the sweep, but effects are compared with their own "effects all" images.
  for (std::size_t i : summarizeAccuracy(r).frontier) {
    EXPECT_NE(r.points[i].knob, "effects");
    EXPECT_NE(r.points[i].knob, "debris");
  }
}

TEST(AccuracySummary, AnEqualPointIsNotBeaten) {
  AccuracyReport r = test::syntheticSweep();
  // The same error and the same time as steps 48: neither beats the other, both are on the frontier.
  r.points.push_back(test::syntheticPoint("shadow-steps", "shadow steps 96", 96, 141, 0.52, 1));
  r.config.knobs.push_back("shadow-steps");
  const std::vector<std::string> frontier = labelsOf(r, summarizeAccuracy(r).frontier);
  EXPECT_NE(std::find(frontier.begin(), frontier.end(), "steps 48"), frontier.end());
  EXPECT_NE(std::find(frontier.begin(), frontier.end(), "shadow steps 96"), frontier.end());
}

TEST(AccuracySummary, NoKneeWhenEveryErrorShows) {
  AccuracyReport r = test::syntheticSweep();
  for (AccuracyPoint& p : r.points) p.error.displayP99Levels = p.costOnly || p.knob == "effects" ? 0 : 5;
  const AccuracySummary s = summarizeAccuracy(r);
  EXPECT_FALSE(s.knee.has_value());
  EXPECT_FALSE(s.nextCheaper.has_value());
  EXPECT_EQ(knob(s, "steps").verdict,
            "ray steps: no setting keeps 99 % of pixels within one level; the most accurate, 1024 steps, is off by 0.02 "
            "levels on average (0.4 % of pixels by more than one)");
}

TEST(AccuracySummary, XAxesAreOrderedBySettingNeverByTime) {
  const AccuracyReport r = test::syntheticSweep();
  const AccuracySummary s = summarizeAccuracy(r);
  EXPECT_EQ(labelsOf(r, knob(s, "steps").order),
            (std::vector<std::string>{"steps 8", "steps 16", "steps 32", "steps 48", "steps 72", "steps 1024"}));
  EXPECT_EQ(labelsOf(r, knob(s, "epsilon").order),
            (std::vector<std::string>{"epsilon 0.0001", "epsilon 0.001", "epsilon 0.01"}));
  EXPECT_EQ(labelsOf(r, knob(s, "mode").order), (std::vector<std::string>{"strict", "fast"}));
  EXPECT_EQ(labelsOf(r, knob(s, "debris").order),
            (std::vector<std::string>{"debris 0", "debris 80", "debris 320", "debris 640"}));
  // Ordered by time the steps would read 8, 32, 16, ...: the order above is the setting's.
  const std::vector<std::size_t>& steps = knob(s, "steps").order;
  EXPECT_GT(r.points[steps[1]].ms.median, r.points[steps[2]].ms.median);
  EXPECT_EQ(r.points[*knob(s, "steps").defaultPoint].label, "steps 72");
  EXPECT_EQ(r.points[*knob(s, "steps").cheapestInvisible].label, "steps 48");
}

TEST(AccuracySummary, VerdictsInWordsFromTheNumbers) {
  const AccuracySummary s = summarizeAccuracy(test::syntheticSweep());
  EXPECT_EQ(knob(s, "steps").verdict,
            "ray steps: 48 steps is within 0.5 levels of 1024 steps and invisible (99 % of pixels within one level), at 71 "
            "% of the default's time (141 ms against 198 ms)");
  // The default is the only invisible epsilon; the cheaper 0.01 overlaps it in time: no ranking, said so.
  EXPECT_EQ(knob(s, "epsilon").verdict,
            "hit epsilon: epsilon 0.001 is the cheapest invisible setting (none measured is more accurate), and it is the "
            "default; no setting measured is faster beyond the noise (epsilon 0.01 took 190 ms, within the spread)");
  EXPECT_EQ(knob(s, "mode").verdict,
            "mode: strict takes 4.6x the time of fast (900 ms against 197 ms); mean error 0.01 against 0.1 levels");
  EXPECT_EQ(knob(s, "debris").verdict,
            "debris: a frame costs 50.0 ms with debris 0 and 300 ms with debris 640 (each cap is another scene: cost "
            "only); debris 80 and debris 320 cost the same within the spread");
  EXPECT_EQ(knob(s, "effects").verdict,
            "effects: with every saving a frame takes 40 % of the full workload's time (160 ms against 400 ms, 2.5x the "
            "speed); every image identical to effects all");
}

TEST(AccuracySummary, TimesWithinTheSpreadAreNotRanked) {
  AccuracyReport r = test::syntheticSweep();
  for (AccuracyPoint& p : r.points) {
    if (p.label == "steps 48") p.ms = spreadOf({160, 180, 240});  // IQR 170..210 overlaps the default's 197..199
  }
  // 48 steps is invisible too but its time cannot be told from the default's: the verdict keeps the default (a
  // draw of the noise must not move users off it) and names 48 as just as fast. What a cheaper setting would save
  // is told of one measurably faster (16 steps, the least cheaper of those), not of 48, faster only by its median.
  EXPECT_EQ(knob(summarizeAccuracy(r), "steps").verdict,
            "ray steps: 72 steps is within 0.08 levels of 1024 steps and invisible (99 % of pixels within one level), and "
            "it is the default; 16 steps would save 34 % but its error shows (4 % of pixels off by more than one level); "
            "48 steps is as fast within the spread");
  // Nor to a dearer setting: 1024 steps a hair faster than the default on a median, inside its spread.
  for (AccuracyPoint& p : r.points) {
    if (p.label == "steps 48") p.error.displayP99Levels = 5;  // out of the running: its error shows
    if (p.label == "steps 1024") p.ms = spreadOf({190, 197, 205});
  }
  EXPECT_EQ(knob(summarizeAccuracy(r), "steps").verdict.rfind("ray steps: 72 steps is within", 0), 0u)
      << knob(summarizeAccuracy(r), "steps").verdict;
  for (AccuracyPoint& p : r.points) {
    if (p.knob == "effects") p.ms = spreadOf({150, 160, 400});
  }
  EXPECT_EQ(knob(summarizeAccuracy(r), "effects").verdict.rfind("effects: the savings save nothing measurable here", 0), 0u);
  for (AccuracyPoint& p : r.points) {
    if (p.knob == "debris") p.ms = spreadOf({90, 100, 120});
  }
  EXPECT_EQ(knob(summarizeAccuracy(r), "debris").verdict,
            "debris: a frame costs 100 ms with debris 0 and 100 ms with debris 640 (each cap is another scene: cost only); "
            "no cap costs measurably more than the next smaller one (within the spread)");
}

TEST(AccuracySummary, OneRoundTellsNothingApartAndSaysSo) {
  AccuracyReport r = test::syntheticSweep();
  for (AccuracyPoint& p : r.points) p.ms = spreadOf({p.ms.median});  // --repeats 1: one timed round, no spread
  const AccuracySummary s = summarizeAccuracy(r);
  // One round gives a ratio but no spread: the verdict states the ratio and that it is not a measurement, never
  // that the savings save nothing.
  EXPECT_EQ(knob(s, "effects").verdict,
            "effects: with every saving a frame took 160 ms against the full workload's 400 ms (2.5x the speed), from "
            "too few rounds to call it measured; every image identical to effects all");
  EXPECT_NE(knob(s, "debris").verdict.find("(with too few rounds to tell apart)"), std::string::npos) << knob(s, "debris").verdict;
  EXPECT_EQ(knob(s, "steps").verdict.find("within the spread"), std::string::npos) << knob(s, "steps").verdict;
  EXPECT_EQ(knob(s, "mode").verdict,
            "mode: strict took 4.6x the time of fast (900 ms against 197 ms), from too few rounds to call it measured; "
            "mean error 0.01 against 0.1 levels");
  // The headline's cheapest setting is ranked by medians: the page says that one round makes it a guess, and a
  // sweep of measured spreads (the synthetic one) carries no such line.
  EXPECT_NE(accuracyHtml(r, {}).find("Some settings were timed in fewer than 3 rounds"), std::string::npos);
  // Nor are settings "as fast" from one draw: they were not told apart.
  EXPECT_EQ(accuracyHtml(r, {}).find(" as fast "), std::string::npos);
  EXPECT_NE(accuracyHtml(r, {}).find("could not be told apart from it in time (with too few rounds to tell apart)"),
            std::string::npos);
  EXPECT_EQ(accuracyHtml(test::syntheticSweep(), {}).find("fewer than 3 rounds"), std::string::npos);
  // The table compares with the default by the medians' ratio, marked, never as "within spread", and shows no IQR.
  const std::string page = accuracyHtml(r, {});
  EXPECT_EQ(page.find("within spread"), std::string::npos);
  EXPECT_NE(page.find("<td>51 % (too few rounds to compare)</td>"), std::string::npos);  // steps 8: 100 against 198 ms
  EXPECT_EQ(page.find("<td>0.0 %</td>"), std::string::npos);
  EXPECT_NE(accuracyHtml(test::syntheticSweep(), {}).find("&asymp; (within spread)"), std::string::npos);
}

TEST(AccuracySummary, InvisibleSettingsAsFastAsTheChosenOneAreNamed) {
  AccuracyReport r = test::syntheticSweep();
  for (AccuracyPoint& p : r.points) {
    if (p.label == "steps 1024") p.ms = spreadOf({130, 150, 250});  // median 150, but overlaps 48's 139.6..142.4
  }
  const AccuracySummary s = summarizeAccuracy(r);
  EXPECT_EQ(knob(s, "steps").verdict,
            "ray steps: 48 steps is within 0.5 levels of 1024 steps and invisible (99 % of pixels within one level), at 71 "
            "% of the default's time (141 ms against 198 ms); 1024 steps is as fast within the spread");
  const std::string page = accuracyHtml(r, {});
  EXPECT_NE(page.find("The cheapest setting measured whose error you cannot see: steps 48</b> (141 ms a frame"), std::string::npos);
  EXPECT_NE(page.find("; 1024 steps is as fast within the spread.</li>"), std::string::npos);
}

TEST(AccuracySummary, TheKneeIsTheDefaultWhereADearerSettingTiesIt) {
  AccuracyReport r = test::syntheticSweep();
  for (AccuracyPoint& p : r.points) {
    if (p.label == "steps 48") p.error.displayP99Levels = 5;   // out of the running: its error shows
    if (p.label == "steps 1024") p.ms = spreadOf({185, 190, 200});  // a hair under the defaults' 195-198, inside their spread
  }
  AccuracySummary s = summarizeAccuracy(r);
  // 1024 steps now beats every default on the medians and is the frontier's first invisible setting; but its time
  // cannot be told from theirs, so the knee is the defaults' fastest median (epsilon 0.001, 195 ms), as the knob's
  // verdict keeps 72 steps; the next cheaper is the frontier's dearest visible setting under it.
  EXPECT_EQ(labelsOf(r, s.frontier), (std::vector<std::string>{"steps 8", "steps 32", "steps 48", "steps 1024", "strict"}));
  ASSERT_TRUE(s.knee.has_value());
  EXPECT_EQ(r.points[*s.knee].label, "epsilon 0.001");
  ASSERT_TRUE(s.nextCheaper.has_value());
  EXPECT_EQ(r.points[*s.nextCheaper].label, "steps 48");
  EXPECT_EQ(knob(s, "steps").verdict.rfind("ray steps: 72 steps is within", 0), 0u) << knob(s, "steps").verdict;
  const std::string page = accuracyHtml(r, {});
  EXPECT_NE(page.find("The cheapest setting measured whose error you cannot see: epsilon 0.001 (the default)</b>"),
            std::string::npos);
  EXPECT_NE(page.find("1024 steps"), std::string::npos);
  // Measurably faster, 1024 steps is the knee again: a dearer setting that is truly cheaper is named.
  for (AccuracyPoint& p : r.points) {
    if (p.label == "steps 1024") p.ms = spreadOf({170, 175, 180});
  }
  s = summarizeAccuracy(r);
  ASSERT_TRUE(s.knee.has_value());
  EXPECT_EQ(r.points[*s.knee].label, "steps 1024");
  // From one round nothing is told apart: the knee is the defaults', never a draw of the noise.
  for (AccuracyPoint& p : r.points) p.ms = spreadOf({p.ms.median});
  s = summarizeAccuracy(r);
  ASSERT_TRUE(s.knee.has_value());
  EXPECT_TRUE(r.points[*s.knee].isDefault) << r.points[*s.knee].label;
}

TEST(AccuracySummary, TiedSettingsAreSettledByLessWorkNotByTheNoise) {
  AccuracyReport r = test::syntheticSweep();
  for (AccuracyPoint& p : r.points) {
    if (p.label == "steps 1024") p.ms = spreadOf({136, 139, 150});  // a median under 48's 141, inside its spread
  }
  const AccuracySummary s = summarizeAccuracy(r);
  // 1024 steps is now the frontier's cheapest invisible setting by its median, but it cannot be told from 48 steps,
  // which asks less work: both the headline's knee and the knob's verdict name 48, and 1024 as just as fast.
  ASSERT_TRUE(s.knee.has_value());
  EXPECT_EQ(r.points[*s.knee].label, "steps 48");
  EXPECT_EQ(r.points[*knob(s, "steps").cheapestInvisible].label, "steps 48");
  EXPECT_NE(knob(s, "steps").verdict.find("1024 steps is as fast within the spread"), std::string::npos) << knob(s, "steps").verdict;
  ASSERT_TRUE(s.nextCheaper.has_value());
  EXPECT_EQ(r.points[*s.nextCheaper].label, "steps 32");
  // Less work is a larger epsilon: 0.01 made invisible and tied with the default 0.001 still loses to the default.
  for (AccuracyPoint& p : r.points) {
    if (p.label == "epsilon 0.01") p.error.displayP99Levels = 1;
  }
  EXPECT_EQ(r.points[*knob(summarizeAccuracy(r), "epsilon").cheapestInvisible].label, "epsilon 0.001");
  for (AccuracyPoint& p : r.points) {
    if (p.label == "epsilon 0.001") p.isDefault = false;  // with no default among them, the larger epsilon
  }
  EXPECT_EQ(r.points[*knob(summarizeAccuracy(r), "epsilon").cheapestInvisible].label, "epsilon 0.01");
}

TEST(AccuracySummary, AKnobStoppedPartWayHasNoVerdict) {
  AccuracyReport r = test::syntheticSweep();
  r.complete = false;
  for (KnobTiming& t : r.timings) {
    if (t.knob == "steps") t = {"steps", 1, "stopped"};  // Ctrl-C during the steps' first round
  }
  const AccuracySummary s = summarizeAccuracy(r);
  EXPECT_EQ(knob(s, "steps").verdict,
            "ray steps: stopped early, with 6 settings timed; no verdict from part of a knob (the table has what was "
            "measured)");
  EXPECT_EQ(knob(s, "epsilon").verdict.rfind("hit epsilon: epsilon 0.001 is the cheapest invisible", 0), 0u)
      << knob(s, "epsilon").verdict;
}

TEST(AccuracySummary, EffectsThatChangeTheImageAreNamed) {
  AccuracyReport r = test::syntheticSweep();
  r.points[r.points.size() - 2].error.psnr = 48.0;  // effects needed differing from effects all would be a bug
  EXPECT_NE(knob(summarizeAccuracy(r), "effects").verdict.find("IMAGES DIFFER from effects all: effects needed (all savings)"),
            std::string::npos);
}

// The page carries what the summary says, for its script to draw.
nlohmann::json pageData(const std::string& page) {
  const std::string open = "<script id=\"accuracy-data\" type=\"application/json\">";
  const std::size_t from = page.find(open);
  EXPECT_NE(from, std::string::npos);
  const std::size_t to = page.find("</script>", from);
  return nlohmann::json::parse(page.substr(from + open.size(), to - from - open.size()));
}

TEST(AccuracyPage, CarriesTheFrontierAndTheOrderForItsCharts) {
  const AccuracyReport r = test::syntheticSweep();
  const std::string page = accuracyHtml(r, {});
  const nlohmann::json data = pageData(page);
  std::vector<std::string> frontier;
  for (std::size_t i : data["frontier"]) frontier.push_back(data["points"][i]["setting"]);
  EXPECT_EQ(frontier, (std::vector<std::string>{"steps 8", "steps 32", "steps 48", "epsilon 0.001", "steps 1024", "strict"}));
  EXPECT_EQ(data["points"][data["knee"].get<std::size_t>()]["setting"], "steps 48");
  for (const nlohmann::json& k : data["knobs"]) {
    double previous = -1.0;
    for (std::size_t i : k["order"]) {
      EXPECT_GT(data["points"][i]["value"].get<double>(), previous) << k["knob"];
      previous = data["points"][i]["value"];
    }
  }
  // One summary chart; error and time panels for steps, epsilon and mode; time only for debris and effects.
  std::size_t canvases = 0;
  for (std::size_t at = page.find("<canvas data-chart="); at != std::string::npos; at = page.find("<canvas data-chart=", at + 1)) ++canvases;
  EXPECT_EQ(canvases, 1u + 2u * 3u + 2u);
  EXPECT_NE(page.find("48 steps is within 0.5 levels of 1024 steps"), std::string::npos);
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);  // one offline file
}

TEST(AccuracyPage, JsonRecordsTheSpreadOfEverySetting) {
  const nlohmann::json j = nlohmann::json::parse(accuracyJson(test::syntheticSweep()));
  EXPECT_EQ(j["format"], "radiance-accuracy-2");
  const nlohmann::json& p = j["points"][0];  // steps 72: 196.02, 198, 199.98
  EXPECT_DOUBLE_EQ(p["ms"]["min"].get<double>(), 198 * 0.99);
  EXPECT_DOUBLE_EQ(p["ms"]["median"].get<double>(), 198);
  EXPECT_DOUBLE_EQ(p["ms"]["max"].get<double>(), 198 * 1.01);
  EXPECT_EQ(p["ms"]["rounds"].size(), 3u);
  EXPECT_EQ(p["invisible"], true);
  EXPECT_EQ(p["error"]["display_p99_levels"], 1);
}

// ---- The interleaved timer, against a fake clock -----------------------------------------------------------------

// Records every pass as "W<setting>@<time>" (untimed) or "T<setting>@<time>"; each pass takes one fake second.
struct FakeRun {
  double now = 0.0;
  std::vector<std::string> log;
  std::function<double(std::size_t setting, std::size_t round)> msOf = [](std::size_t, std::size_t) { return 10.0; };
  std::vector<std::size_t> rounds = std::vector<std::size_t>(8);
  int stopAtPass = -1;  // the n-th pass (0-based) is stopped as by Ctrl-C

  TimePass pass() {
    return [this](std::size_t i, Pass p) -> Result<std::optional<double>> {
      if (static_cast<int>(log.size()) == stopAtPass) return std::optional<double>{};
      log.push_back(fmt::format("{}{}@{:g}", p == Pass::WarmUp ? 'W' : 'T', i, now));
      now += 1.0;
      if (p == Pass::WarmUp) return std::optional<double>{-1.0};  // ignored: a warm-up is untimed
      return std::optional<double>{msOf(i, rounds[i]++)};
    };
  }
  std::function<double()> clock() {
    return [this] { return now; };
  }
};

TimingPlan plan(std::uint32_t minRounds, std::uint32_t maxRounds, double limitS, double spread = 0.05) {
  TimingPlan p;
  p.minRounds = minRounds;
  p.maxRounds = maxRounds;
  p.timeLimitS = limitS;
  p.targetSpread = spread;
  return p;
}

TEST(InterleavedTimer, WarmsUpEachSettingThenRunsRoundsInTurn) {
  FakeRun run;
  auto t = timeInterleaved(3, plan(3, 20, 100), run.pass(), run.clock());
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(run.log, (std::vector<std::string>{"W0@0", "W1@1", "W2@2", "T0@3", "T1@4", "T2@5", "T0@6", "T1@7", "T2@8",
                                               "T0@9", "T1@10", "T2@11"}));
  EXPECT_EQ(t->rounds, 3u);
  EXPECT_EQ(t->stoppedBy, "spread");  // constant times: no spread after the minimum
  EXPECT_TRUE(t->complete);
  for (const TimeSpread& s : t->settings) EXPECT_EQ(s.ms, (std::vector<double>{10, 10, 10}));  // warm-ups not counted
}

TEST(InterleavedTimer, KeepsGoingWhileTheSpreadIsLargeUntilTheTimeLimit) {
  FakeRun run;
  run.msOf = [](std::size_t, std::size_t round) { return round % 2 ? 20.0 : 10.0; };  // IQR / median never small
  auto t = timeInterleaved(3, plan(3, 20, 10), run.pass(), run.clock());
  ASSERT_TRUE(t.ok());
  // The limit counts from the first timed pass (3 s): 9 s after three rounds, 12 s after the fourth.
  EXPECT_EQ(t->rounds, 4u);
  EXPECT_EQ(t->stoppedBy, "time limit");
  EXPECT_EQ(run.log.size(), 3u + 4u * 3u);
  EXPECT_EQ(run.log.back(), "T2@14");
  for (const TimeSpread& s : t->settings) EXPECT_EQ(s.ms.size(), 4u);
}

TEST(InterleavedTimer, StopsAtTheMostRounds) {
  FakeRun run;
  run.msOf = [](std::size_t, std::size_t round) { return round % 2 ? 20.0 : 10.0; };
  auto t = timeInterleaved(2, plan(1, 5, 1000), run.pass(), run.clock());
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->rounds, 5u);
  EXPECT_EQ(t->stoppedBy, "max rounds");
}

TEST(InterleavedTimer, NeverStopsOnTheSpreadOfFewerThanThreeRounds) {
  FakeRun run;
  auto t = timeInterleaved(2, plan(1, 20, 1000), run.pass(), run.clock());
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->rounds, limits::kAccuracySpreadRounds);
  auto once = timeInterleaved(2, plan(1, 20, 0), run.pass(), run.clock());  // --time-limit 0: the minimum, exactly
  ASSERT_TRUE(once.ok());
  EXPECT_EQ(once->rounds, 1u);
  EXPECT_EQ(once->stoppedBy, "repeats");
}

TEST(InterleavedTimer, StoppedMidRoundKeepsWhatWasTimed) {
  FakeRun run;
  run.stopAtPass = 3 + 3 + 1;  // three warm-ups, one round, then the second setting of round two
  auto t = timeInterleaved(3, plan(3, 20, 100), run.pass(), run.clock());
  ASSERT_TRUE(t.ok());
  EXPECT_FALSE(t->complete);
  EXPECT_EQ(t->stoppedBy, "stopped");
  EXPECT_EQ(t->settings[0].ms.size(), 2u);
  EXPECT_EQ(t->settings[1].ms.size(), 1u);
  EXPECT_EQ(t->settings[2].ms.size(), 1u);
}

TEST(InterleavedTimer, ARenderErrorIsReturned) {
  const TimePass failing = [](std::size_t i, Pass) -> Result<std::optional<double>> {
    if (i == 1) return environmentError("device lost");
    return std::optional<double>{1.0};
  };
  auto t = timeInterleaved(2, plan(3, 20, 100), failing, [] { return 0.0; });
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().exit, Exit::Environment);
  EXPECT_EQ(t.error().message, "device lost");
}

TEST(InterleavedTimer, RejectsPlansThatCannotRun) {
  for (const TimingPlan& p : {plan(0, 20, 30), plan(5, 4, 30), plan(3, limits::kAccuracyRoundsLimit + 1, 30), plan(3, 20, -1),
                              plan(3, 20, 30, 0.0), plan(3, 20, 30, 1.5), plan(3, 20, std::nan(""))}) {
    const Status s = checkTimingPlan(p);
    EXPECT_FALSE(s.ok());
    if (!s.ok()) {
      EXPECT_EQ(s.error().exit, Exit::BadInput);
    }
  }
  EXPECT_TRUE(checkTimingPlan(TimingPlan{}).ok());
}

// ---- Spread and error statistics ---------------------------------------------------------------------------------

TEST(TimeSpread, QuartilesLinearBetweenRanks) {
  const TimeSpread t = spreadOf({4, 1, 3, 2});  // sorted 1 2 3 4: q1 at 0.75, q3 at 2.25
  EXPECT_DOUBLE_EQ(t.min, 1.0);
  EXPECT_DOUBLE_EQ(t.q1, 1.75);
  EXPECT_DOUBLE_EQ(t.median, 2.5);
  EXPECT_DOUBLE_EQ(t.q3, 3.25);
  EXPECT_DOUBLE_EQ(t.max, 4.0);
  EXPECT_DOUBLE_EQ(t.spread(), 1.5 / 2.5);
  EXPECT_EQ(t.ms, (std::vector<double>{4, 1, 3, 2}));  // as measured
  // Ranges 1..3 and 3..5 touch: the medians 2 and 4 cannot be ranked; 1..3 and 3.5..5 can. The IQRs of 1..3 and
  // 2.2..4 (1.5..2.5 and 2.6..3.5) do not overlap, but their ranges do: not ranked.
  EXPECT_TRUE(indistinguishable(spreadOf({1, 2, 3}), spreadOf({3, 4, 5})));
  EXPECT_TRUE(indistinguishable(spreadOf({3, 4, 5}), spreadOf({1, 2, 3})));
  EXPECT_FALSE(indistinguishable(spreadOf({1, 2, 3}), spreadOf({3.5, 4, 5})));
  EXPECT_FALSE(indistinguishable(spreadOf({3.5, 4, 5}), spreadOf({1, 2, 3})));
  EXPECT_TRUE(indistinguishable(spreadOf({1, 2, 3}), spreadOf({2.2, 3, 4})));
  // One or two rounds rank nothing, however far apart (a single round has min == max).
  EXPECT_TRUE(indistinguishable(spreadOf({8.29}), spreadOf({8.37})));
  EXPECT_TRUE(indistinguishable(spreadOf({1, 1}), spreadOf({5, 5})));
  EXPECT_TRUE(indistinguishable(spreadOf({1, 1, 1}), spreadOf({5, 5})));
  EXPECT_FALSE(indistinguishable(spreadOf({1, 1, 1}), spreadOf({5, 5, 5})));
}

TEST(ImageErrorP99, NearestRankOfTheWorstChannel) {
  frame::Frame reference, test;
  reference.display.assign(100 * 3, 100);
  test = reference;
  test.display[3 * 7 + 1] = 105;  // one pixel in 100 off by 5: 99 % are exact
  EXPECT_EQ(imageError(reference, test).displayP99Levels, 0);
  EXPECT_TRUE(invisible(imageError(reference, test)));
  test.display[3 * 8 + 2] = 104;  // two in 100: the 99th pixel is off by 4
  EXPECT_EQ(imageError(reference, test).displayP99Levels, 4);
  EXPECT_FALSE(invisible(imageError(reference, test)));
  for (int p = 20; p < 90; ++p) test.display[3 * p] = 101;  // most pixels off by one: still within a level
  test.display[3 * 8 + 2] = 100;
  EXPECT_EQ(imageError(reference, test).displayP99Levels, 1);
  EXPECT_TRUE(invisible(imageError(reference, test)));
}

}  // namespace
}  // namespace rad::bench
