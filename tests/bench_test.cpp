// tests/bench_test.cpp — the score and the outlier rules of docs/RULES.md ("The benchmark"), on hand-computed cases: every rule, its edges,
// ties, bursts of 2 to 5, dips that must stay, multi-run files; the statistics; the telemetry CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tools/bench/bench.h"

namespace rad::bench {
namespace {

std::vector<std::size_t> flagged(const std::vector<double>& fps) {
  const std::vector<std::uint8_t> flags = findOutliers(fps);
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (flags[i] != 0) out.push_back(i);
  }
  return out;
}

std::vector<double> flat(std::size_t n, double v = 10.0) { return std::vector<double>(n, v); }

using Rows = std::vector<std::size_t>;

// ---- Percentiles -------------------------------------------------------------------------------------------------

TEST(Percentile, LinearBetweenClosestRanks) {
  // Sorted 1 2 3 4: P10 sits at position 0.3, P90 at 2.7.
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.1), 1.3);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.9), 3.7);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile({7}, 0.9), 7.0);
  EXPECT_DOUBLE_EQ(percentile({5, 5, 5}, 0.1), 5.0);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

// ---- Single spikes -----------------------------------------------------------------------------------------------

TEST(Outliers, NoneWithFewerThanThreeSamples) {
  EXPECT_EQ(flagged({}), Rows{});
  EXPECT_EQ(flagged({10}), Rows{});
  EXPECT_EQ(flagged({10, 100}), Rows{});
  EXPECT_EQ(flagged({100, 10}), Rows{});
}

TEST(Outliers, HighSpike) {
  // P90 of nine 10s and a 30 = 10 + 0.1 * 20 = 12; 30 > 1.4 * 10.
  std::vector<double> f = flat(10);
  f[5] = 30;
  EXPECT_EQ(flagged(f), Rows{5});
  EXPECT_EQ(findOutliers(f)[5], kHighSpike);
  // Three samples are enough.
  EXPECT_EQ(flagged({10, 30, 10}), Rows{1});
}

TEST(Outliers, HighSpikeMustExceedFortyPercent) {
  std::vector<double> f = flat(10);
  f[5] = 13.9;  // above both neighbours and a high extreme, but not > 1.4 * 10
  EXPECT_EQ(flagged(f), Rows{});
  f[5] = 14.1;
  EXPECT_EQ(flagged(f), Rows{5});
}

TEST(Outliers, HighSpikeMustBeAHighExtreme) {
  // 16 stands out from its neighbours (12 and 10: nb = 11, 16 > 15.4) but P90 is 20: not a high extreme. (The pair
  // of 20s is a burst of two.)
  const std::vector<double> f = {10, 10, 12, 16, 10, 10, 20, 20, 10, 10, 10};
  EXPECT_EQ(percentile(f, 0.9), 20.0);
  EXPECT_EQ(flagged(f), (Rows{6, 7}));
}

TEST(Outliers, TiesWithANeighbourAreNotSpikes) {
  // The peak equals its neighbour: not greater than both. As a pair it is a burst of two (next test's rule).
  std::vector<double> f = flat(10);
  f[4] = 30;
  f[5] = 30;
  EXPECT_EQ(findOutliers(f)[4] & kHighSpike, 0);
  EXPECT_EQ(findOutliers(f)[5] & kHighSpike, 0);
  // All equal: nothing stands out.
  EXPECT_EQ(flagged(flat(50)), Rows{});
}

TEST(Outliers, SpikesAtTheFirstAndLastSampleStay) {
  std::vector<double> f = flat(10);
  f.front() = 50;
  f.back() = 50;
  EXPECT_EQ(flagged(f), Rows{});
  f.front() = 1;
  f.back() = 1;
  EXPECT_EQ(flagged(f), Rows{});
}

TEST(Outliers, LowSpike) {
  // P10 of a 2 and nine 10s = 2 + 0.9 * 8 = 9.2; 2 < 0.6 * 10.
  std::vector<double> f = flat(10);
  f[4] = 2;
  EXPECT_EQ(flagged(f), Rows{4});
  EXPECT_EQ(findOutliers(f)[4], kLowSpike);
}

TEST(Outliers, DipsThatMustStay) {
  std::vector<double> shallow = flat(10);
  shallow[4] = 6.5;  // less than both neighbours, but not < 0.6 * 10
  EXPECT_EQ(flagged(shallow), Rows{});
  // Sustained low FPS (heavy scenes) is load, never an outlier: dips of 2, 3, 4 and 5 samples.
  for (std::size_t length = 2; length <= 5; ++length) {
    std::vector<double> f = flat(20);
    for (std::size_t i = 0; i < length; ++i) f[6 + i] = 1;
    EXPECT_EQ(flagged(f), Rows{}) << "dip of " << length;
  }
}

// ---- High bursts -------------------------------------------------------------------------------------------------

TEST(Outliers, HighBurstsOfTwoThreeAndFour) {
  for (std::size_t length = 2; length <= 4; ++length) {
    std::vector<double> f = flat(20);
    Rows expected;
    for (std::size_t i = 0; i < length; ++i) {
      f[5 + i] = 40;
      expected.push_back(5 + i);
    }
    EXPECT_EQ(flagged(f), expected) << "burst of " << length;
    for (std::size_t i : expected) EXPECT_EQ(findOutliers(f)[i], kHighBurst);
  }
}

TEST(Outliers, BurstOfFiveIsNotFlagged) {
  // No window of 2..4 inside it has lower neighbours on both sides, and no sample is above both neighbours.
  std::vector<double> f = flat(20);
  for (std::size_t i = 0; i < 5; ++i) f[5 + i] = 40;
  EXPECT_EQ(flagged(f), Rows{});
}

TEST(Outliers, BurstMustBeFiftyPercentAboveItsNeighbours) {
  std::vector<double> f = flat(20);
  f[5] = f[6] = 14.9;  // b = 14.9, c = 10: not > 15
  EXPECT_EQ(flagged(f), Rows{});
  f[5] = f[6] = 15.1;
  EXPECT_EQ(flagged(f), (Rows{5, 6}));
}

TEST(Outliers, BurstNeedsANeighbourOnEachSide) {
  std::vector<double> f = flat(20);
  f[0] = f[1] = 40;  // starts at sample 0: s >= 1 fails
  EXPECT_EQ(flagged(f), Rows{});
  std::vector<double> g = flat(20);
  g[18] = g[19] = 40;  // ends at the last sample: s + L <= n - 1 fails
  EXPECT_EQ(flagged(g), Rows{});
}

TEST(Outliers, EverySampleOfABurstMustBeAHighExtreme) {
  // 40, 12: the mean 26 is > 1.5 * 10, but 12 is below P90 (= 21 here), so the pair is no burst; 40 alone is a
  // spike (40 > 1.4 * (10 + 12) / 2).
  std::vector<double> f = flat(20);
  f[5] = 40;
  f[6] = 12;
  f[12] = 30;
  f[13] = 20;
  EXPECT_EQ(findOutliers(f)[6], 0);
  EXPECT_EQ(findOutliers(f)[5], kHighSpike);
}

// ---- Score and statistics ----------------------------------------------------------------------------------------

TEST(Score, PerSampleFormula) {
  // 854x480 at 10 FPS with every load factor at 2 (320 debris, 5 balls, 80 bricks): sqrt(409920) * 10 * 8 / 64.
  Sample s;
  s.fps = 10;
  s.debris = 320;
  s.balls = 5;
  s.bricks = 80;
  EXPECT_DOUBLE_EQ(sampleScore(s, 854, 480), std::sqrt(409920.0) * 10.0 * 8.0 / 64.0);
  // One ball, nothing else: every factor 1; a 64x64 frame at 1 FPS scores exactly 1.
  Sample unit;
  unit.fps = 1;
  unit.balls = 1;
  EXPECT_DOUBLE_EQ(sampleScore(unit, 64, 64), 1.0);
}

std::vector<Sample> run(std::uint32_t id, const std::vector<double>& fps) {
  std::vector<Sample> out;
  for (std::size_t i = 0; i < fps.size(); ++i) {
    Sample s;
    s.run = id;
    s.timeS = 0.1 * static_cast<double>(i + 1);
    s.fps = fps[i];
    s.balls = 1;
    s.gpuMs = 1000.0 / fps[i];
    out.push_back(s);
  }
  return out;
}

TEST(Score, MeanOfTheNonOutliersOfEveryRun) {
  // Run 1: 10 10 30 10 10 (30 is a spike); run 2: 20 20 20. At 64x64 with one ball a sample scores its FPS.
  std::vector<Sample> samples = run(1, {10, 10, 30, 10, 10});
  const std::vector<Sample> second = run(2, {20, 20, 20});
  samples.insert(samples.end(), second.begin(), second.end());
  const Scored s = scoreSamples(samples, 64, 64);
  EXPECT_EQ(s.flags, (std::vector<std::uint8_t>{0, 0, kHighSpike, 0, 0, 0, 0, 0}));
  EXPECT_DOUBLE_EQ(s.overall.score, (4 * 10.0 + 3 * 20.0) / 7.0);
  EXPECT_DOUBLE_EQ(s.overall.cleanedAvgFps, (4 * 10.0 + 3 * 20.0) / 7.0);
  EXPECT_DOUBLE_EQ(s.overall.avgFps, (70.0 + 60.0) / 8.0);
  EXPECT_EQ(s.overall.outliers, 1u);
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_DOUBLE_EQ(s.runs[0].score, 10.0);
  EXPECT_DOUBLE_EQ(s.runs[0].maxFps, 30.0);
  EXPECT_DOUBLE_EQ(s.runs[0].cleanedMaxFps, 10.0);
  EXPECT_DOUBLE_EQ(s.runs[1].score, 20.0);
  EXPECT_DOUBLE_EQ(s.stability, 14.0 / 20.0);  // run 1 averages 14, run 2 20
  EXPECT_FALSE(s.fallingRunOverRun);
  EXPECT_TRUE(s.manyOutliers);  // 1 of 8 > 10 %
}

TEST(Score, StabilityIsNotClaimedFromOneRun) {
  std::vector<Sample> samples = run(1, {10, 10, 10});
  EXPECT_EQ(stabilityText(scoreSamples(samples, 64, 64)), "n/a (one run)");  // nothing to compare it with
  const std::vector<Sample> second = run(2, {20, 20, 20});
  samples.insert(samples.end(), second.begin(), second.end());
  EXPECT_EQ(stabilityText(scoreSamples(samples, 64, 64)), "0.500");
}

TEST(Score, OutliersAreFoundPerRunInFileOrder) {
  // Interleaved rows. As one series 10 10 10 30 10 10 would flag the 30; per run it is run 2's first sample (an edge).
  std::vector<Sample> samples;
  const std::vector<Sample> a = run(1, {10, 10, 10}), b = run(2, {30, 10, 10});
  for (std::size_t i = 0; i < 3; ++i) {
    samples.push_back(a[i]);
    samples.push_back(b[i]);
  }
  EXPECT_EQ(scoreSamples(samples, 64, 64).flags, (std::vector<std::uint8_t>(6, 0)));
  // Run 2 = 10 30 10 in rows 1, 3, 5: its spike is row 3.
  samples[1].fps = 10;
  samples[3].fps = 30;
  const Scored s = scoreSamples(samples, 64, 64);
  EXPECT_EQ(s.flags, (std::vector<std::uint8_t>{0, 0, 0, kHighSpike, 0, 0}));
  EXPECT_EQ(s.runs[1].run, 2u);
  EXPECT_EQ(s.runs[1].outliers, 1u);
}

TEST(Score, LowsAndGpuPercentiles) {
  std::vector<double> fps;
  for (int i = 1; i <= 200; ++i) fps.push_back(i);  // rising: no outliers
  const Scored s = scoreSamples(run(1, fps), 64, 64);
  EXPECT_EQ(s.overall.outliers, 0u);
  EXPECT_DOUBLE_EQ(s.overall.low1Fps, 1.5);   // the slowest 1 %: samples 1 and 2
  EXPECT_DOUBLE_EQ(s.overall.low01Fps, 1.0);  // at least one sample
  EXPECT_DOUBLE_EQ(s.overall.medianFps, 100.5);
  EXPECT_DOUBLE_EQ(s.overall.gpuMsP50, percentile([&] {
    std::vector<double> ms;
    for (double f : fps) ms.push_back(1000.0 / f);
    return ms;
  }(), 0.5));
}

TEST(Score, FallingRunOverRunWarns) {
  std::vector<Sample> samples;
  for (std::uint32_t r = 1; r <= 4; ++r) {
    const std::vector<Sample> one = run(r, flat(10, 100.0 - 5.0 * r));
    samples.insert(samples.end(), one.begin(), one.end());
  }
  Scored s = scoreSamples(samples, 64, 64);
  EXPECT_TRUE(s.fallingRunOverRun);
  EXPECT_DOUBLE_EQ(s.stability, 80.0 / 95.0);
  // Run 3 faster than run 2: not a steady fall.
  for (Sample& x : samples) {
    if (x.run == 3) x.fps = 92;
  }
  s = scoreSamples(samples, 64, 64);
  EXPECT_FALSE(s.fallingRunOverRun);
}

// ---- CSV ---------------------------------------------------------------------------------------------------------

TEST(TelemetryCsv, ReadsTheSpecColumnsInAnyOrder) {
  auto s = parseTelemetryCsv("balls,fps,extra,time_s,debris,bricks\r\n2,10.5,x,0.1,8,79\r\n\r\n3,11,y,0.2,16,78\r\n");
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->size(), 2u);
  EXPECT_EQ((*s)[1].balls, 3u);
  EXPECT_DOUBLE_EQ((*s)[0].fps, 10.5);
  EXPECT_EQ((*s)[0].bricks, 79u);
  EXPECT_EQ((*s)[0].run, 1u);  // no run column: one run
}

TEST(TelemetryCsv, SkipsAByteOrderMark) {
  // As a spreadsheet's "CSV UTF-8" writes it: the mark is no part of the first column's name.
  auto s = parseTelemetryCsv("\xEF\xBB\xBFtime_s,fps,bricks,debris,balls\n0.1,10,80,0,1\n");
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->size(), 1u);
  EXPECT_DOUBLE_EQ((*s)[0].timeS, 0.1);
  // Only at the very start: one before a later column's name still leaves that column missing.
  EXPECT_FALSE(parseTelemetryCsv("time_s,fps,bricks,debris,\xEF\xBB\xBF" "balls\n0.1,10,80,0,1\n").ok());
}

TEST(TelemetryCsv, TakesTheLargestCountsAGameHolds) {
  auto s = parseTelemetryCsv("time_s,fps,bricks,debris,balls\n0.1,10,80,8192,12\n0.2,10,0,0,0\n");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ((*s)[0].bricks, 80u);
  EXPECT_EQ((*s)[0].balls, 12u);
  EXPECT_EQ((*s)[0].debris, 8192u);
}

TEST(TelemetryCsv, RoundTripsToTheSameScore) {
  std::vector<Sample> samples = run(1, {10.123456789, 11.5, 35.25, 9.75, 10.0625});
  const std::vector<Sample> two = run(2, {1.0 / 3.0, 0.7, 0.2});
  samples.insert(samples.end(), two.begin(), two.end());
  const Scored before = scoreSamples(samples, 854, 480);
  auto back = parseTelemetryCsv(formatTelemetryCsv(samples, before.flags));
  ASSERT_TRUE(back.ok()) << back.error().message;
  const Scored after = scoreSamples(*back, 854, 480);
  EXPECT_EQ(after.flags, before.flags);
  EXPECT_EQ(after.overall.score, before.overall.score);  // bit for bit
}

TEST(TelemetryCsv, RefusesMalformedFiles) {
  const char* bad[] = {
      "",                                                   // empty
      "\n\n",                                               // blank
      "time_s,fps,bricks,debris,balls\n",                   // header only
      "time_s,fps,bricks,debris\n0.1,10,80,0\n",            // missing column
      "t,f,b\n1,2,3\n",                                     // wrong header
      "time_s,fps,bricks,debris,balls\n0.1,ten,80,0,1\n",   // not a number
      "time_s,fps,bricks,debris,balls\n0.1,10,80,0\n",      // short row
      "time_s,fps,bricks,debris,balls\n0.1,10,80,0,1,9\n",  // long row
      "time_s,fps,bricks,debris,balls\n0.1,-1,80,0,1\n",    // negative
      "time_s,fps,bricks,debris,balls\n0.1,nan,80,0,1\n",   // NaN
      "time_s,fps,bricks,debris,balls\n0.1,inf,80,0,1\n",   // infinity
      "time_s,fps,bricks,debris,balls\n0.1,10,8.5,0,1\n",   // fractional count
      "time_s,fps,fps,bricks,debris,balls\n0.1,1,1,80,0,1\n",  // duplicate column
      "time_s,fps,bricks,debris,balls\n0.1,10 ,80,0,1x\n",  // trailing garbage
      "\"time_s\",fps,bricks,debris,balls\n0.1,10,80,0,1\n",  // quoting is not CSV we write
      "time_s,fps,bricks,debris,balls\n0.1,1e308,80,0,1\n0.2,1e308,80,0,1\n",  // finite, but the score would not be
      "time_s,fps,bricks,debris,balls\n0.2,10,80,0,1\n0.1,10,80,0,1\n",        // time going back within a run
      "run,time_s,fps,bricks,debris,balls\n1,0.2,10,80,0,1\n1,0.1,10,80,0,1\n",
      "time_s,fps,bricks,debris,balls\n0.1,10,1000000000,0,1\n",  // more bricks than the 80 slots
      "time_s,fps,bricks,debris,balls\n0.1,10,80,0,13\n",         // more balls than the 12 a game holds
      "time_s,fps,bricks,debris,balls\n0.1,10,80,8193,1\n",       // more debris than the largest cap
  };
  for (const char* text : bad) {
    auto s = parseTelemetryCsv(text);
    EXPECT_FALSE(s.ok()) << "accepted: " << text;
    if (!s.ok()) {
      EXPECT_EQ(s.error().exit, Exit::BadInput) << text;
    }
  }
}

// ---- Accuracy ----------------------------------------------------------------------------------------------------

TEST(Accuracy, ImageErrorByHand) {
  frame::Frame reference, test;
  reference.hdr = {0.5f, 0.5f, 0.5f, 1.0f, 1.0f, 1.0f};
  test.hdr = {0.5f, 0.75f, 0.5f, 1.0f, 1.0f, 1.0f};
  reference.display = {10, 10, 10, 200, 200, 200};
  test.display = {10, 13, 10, 200, 200, 201};
  const ImageError e = imageError(reference, test);
  EXPECT_DOUBLE_EQ(e.hdrMeanAbs, 0.25 / 6.0);
  EXPECT_DOUBLE_EQ(e.hdrMaxAbs, 0.25);
  EXPECT_DOUBLE_EQ(e.displayMeanLevels, 4.0 / 6.0);
  EXPECT_EQ(e.displayMaxLevels, 3);
  EXPECT_DOUBLE_EQ(e.shareOverOneLevel, 0.5);  // the first pixel is off by 3, the second by 1
  EXPECT_DOUBLE_EQ(e.psnr, 10.0 * std::log10(255.0 * 255.0 / (10.0 / 6.0)));
  EXPECT_TRUE(std::isinf(imageError(reference, reference).psnr));
  test.hdr[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(imageError(reference, test).nonFinite, 1u);
}

// ---- Presets -----------------------------------------------------------------------------------------------------

TEST(Presets, MatchTheSpec) {
  auto d = presetSettings("default");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->width, 854u);
  EXPECT_EQ(d->height, 480u);
  EXPECT_EQ(d->debris, 80u);
  EXPECT_EQ(d->steps, 72u);
  auto rtx = presetSettings("RTX 5090");
  ASSERT_TRUE(rtx.ok());
  EXPECT_EQ(rtx->width, 1280u);
  EXPECT_EQ(rtx->debris, 80u);
  auto x = presetSettings("extreme");
  ASSERT_TRUE(x.ok());
  EXPECT_EQ(x->width, 1920u);
  EXPECT_EQ(x->debris, 640u);
  EXPECT_FALSE(presetSettings("ultra").ok());
  // Names are typed by people: any case gives the preset under its own name.
  const std::pair<const char*, const char*> typed[] = {
      {"EXTREME", "extreme"}, {"rtx 5090", "rtx5090"}, {"RTX5090", "rtx5090"}, {"DEFAULT", "default"}, {"qUICK", "quick"}};
  for (const auto& [name, preset] : typed) {
    auto p = presetSettings(name);
    ASSERT_TRUE(p.ok()) << name;
    EXPECT_EQ(p->preset, preset) << name;
  }
  Settings s = *d;
  s.runs = 3;
  EXPECT_FALSE(checkSettings(s).ok());
  s.runs = 4;
  s.frameStep = 4;  // does not divide a 6-tick sample
  EXPECT_FALSE(checkSettings(s).ok());
}

TEST(Presets, ChangesToTheWorkloadAreNamed) {
  auto x = presetSettings("extreme");
  ASSERT_TRUE(x.ok());
  Settings s = *x;
  s.runs = 4;           // the protocol's choices leave it the preset
  s.verifyFrames = 0;
  s.accuracy = frame::Accuracy::Strict;
  EXPECT_TRUE(presetChanges(s).empty());
  EXPECT_EQ(presetLabel(s), "extreme");
  s.width = 3840;       // a larger frame is another workload
  s.height = 2160;
  s.steps = 96;
  EXPECT_EQ(presetChanges(s), (std::vector<std::string>{"size", "steps"}));
  EXPECT_EQ(presetLabel(s), "extreme (changed: size, steps)");
  s = *x;
  s.debris = 80;
  s.frameStep = 1;
  EXPECT_EQ(presetLabel(s), "extreme (changed: debris, frame step)");
  s.preset = "re-scored from t.csv";  // names no preset: nothing to compare with
  EXPECT_TRUE(presetChanges(s).empty());
}

}  // namespace
}  // namespace rad::bench
