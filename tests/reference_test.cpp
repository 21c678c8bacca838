// tests/reference_test.cpp — the deterministic benchmark's reference lists (tools/bench/reference.h): the text format
// round-trips and refuses damage, the shipped quick list parses and names its settings, the lists made on a GPU cover
// every run of their presets, and a list applies only to the settings and trace files it was made for; a changed hash
// is reported with its run and tick.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "test_paths.h"
#include "tools/bench/bench.h"

namespace rad::bench {
namespace {

BenchResult quickResult() {
  BenchResult r;
  r.settings = *presetSettings("quick");
  r.settings.accuracy = frame::Accuracy::Strict;
  r.traces.push_back({"bench_1", 0x1234, 0x99, 2400});
  for (std::uint32_t t = 6; t <= 24; t += 6) r.frameHashes.push_back({1, t, 0x1000u + t, 0x2000u + t});
  return r;
}

ReferenceList listOf(const BenchResult& r) {
  ReferenceList l;
  l.width = r.settings.width;
  l.height = r.settings.height;
  l.debris = r.settings.debris;
  l.steps = r.settings.steps;
  l.shadowSteps = limits::kMaxShadowSteps;
  l.frameStep = r.settings.frameStep;
  l.traces.push_back({1, "bench_1", 0x1234});
  l.frames = r.frameHashes;
  l.provenance = {"made by a test", ""};
  return l;
}

TEST(ReferenceList, FormatRoundTrips) {
  const ReferenceList l = listOf(quickResult());
  const std::string text = formatReferenceList(l);
  auto back = parseReferenceList(text);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->frames, l.frames);
  EXPECT_EQ(back->provenance, l.provenance);
  EXPECT_EQ(formatReferenceList(*back), text);
  EXPECT_NE(text.find("\n1 12 0x000000000000100c 0x000000000000200c\n"), std::string::npos) << text;
}

TEST(ReferenceList, RefusesDamageNamingTheLine) {
  const std::string good = formatReferenceList(listOf(quickResult()));
  const auto broken = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    return parseReferenceList(t);
  };
  EXPECT_FALSE(broken("frames 4", "frames 5").ok());                         // a frame line missing
  EXPECT_FALSE(broken("1 12 0x", "1 6 0x").ok());                            // out of order
  EXPECT_FALSE(broken("0x000000000000100c", "0x10zz").ok());                 // not hex
  EXPECT_FALSE(broken("radiance-reference 1", "radiance-reference 2").ok()); // a later format
  EXPECT_FALSE(broken("debris 80", "debris eighty").ok());
  auto unknown = broken("steps 72", "stepz 72");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("line 6"), std::string::npos) << unknown.error().message;
  EXPECT_FALSE(parseReferenceList("").ok());
}

TEST(ReferenceList, NamedBySettingsThatDetermineTheImages) {
  Settings s = *presetSettings("quick");
  EXPECT_EQ(referenceFileName(s), "strict_96x54_debris80_steps72.hashes");
  s.savings = shade::SAVE_ALL;  // --effects needed: identical images, the same list
  EXPECT_EQ(referenceFileName(s), "strict_96x54_debris80_steps72.hashes");
  EXPECT_EQ(referenceFileName(*presetSettings("default")), "strict_854x480_debris80_steps72.hashes");
}

TEST(ReferenceCheck, EveryFrameComparedAndTheFirstDifferenceNamed) {
  BenchResult r = quickResult();
  ReferenceList l = listOf(r);
  ReferenceCheck c = compareWithReference(r, l, "x.hashes");
  EXPECT_EQ(c.state, ReferenceCheck::State::Compared);
  EXPECT_EQ(c.compared, 4u);
  EXPECT_TRUE(c.agrees());
  l.frames[2].display ^= 1;  // tick 18
  l.frames[3].hdr ^= 1;      // tick 24
  c = compareWithReference(r, l, "x.hashes");
  EXPECT_EQ(c.differing, 2u);
  EXPECT_EQ(c.firstActual.tick, 18u);
  EXPECT_FALSE(c.agrees());
  r.reference = c;
  EXPECT_FALSE(r.verified());
  ASSERT_EQ(referenceSummary(r).size(), 1u);
  EXPECT_NE(referenceSummary(r)[0].find("run 1 tick 18 DIFFERS"), std::string::npos) << referenceSummary(r)[0];
}

TEST(ReferenceCheck, OtherSettingsOrTracesAreNotApplied) {
  const BenchResult r = quickResult();
  ReferenceList other = listOf(r);
  other.debris = 0;
  EXPECT_EQ(compareWithReference(r, other, "x").state, ReferenceCheck::State::NoList);
  other = listOf(r);
  other.traces[0].fileHash = 0x4321;  // made from another bench_1
  EXPECT_EQ(compareWithReference(r, other, "x").state, ReferenceCheck::State::NoList);
  other = listOf(r);
  other.frames.pop_back();  // does not cover tick 24
  EXPECT_EQ(compareWithReference(r, other, "x").state, ReferenceCheck::State::NoList);
  // A run that renders fewer frames than the list holds (--runs 1 of a 4-run list, or stopped early) is compared.
  other = listOf(r);
  other.frames.push_back({1, 30, 1, 2});
  EXPECT_EQ(compareWithReference(r, other, "x").compared, 4u);
}

TEST(ReferenceCheck, FastModeHashesNothingAndLooksForNoList) {
  BenchResult r = quickResult();
  r.settings.accuracy = frame::Accuracy::Fast;
  EXPECT_FALSE(hashesFrames(r.settings));
  EXPECT_EQ(checkReference(r, test::tracesDir()).state, ReferenceCheck::State::NotStrict);
  EXPECT_TRUE(referenceSummary(r).empty());
}

// The shipped list for `s`'s settings (an empty one, the test failed, when it is missing or does not parse).
ReferenceList shippedList(const Settings& s) {
  std::ifstream in(referencePath(test::tracesDir(), s), std::ios::binary);
  EXPECT_TRUE(in) << referencePath(test::tracesDir(), s);
  auto l = parseReferenceList(std::string{std::istreambuf_iterator<char>(in), {}});
  EXPECT_TRUE(l.ok()) << referencePath(test::tracesDir(), s) << ": " << (l.ok() ? "" : l.error().message);
  return l.ok() ? *l : ReferenceList{};
}

TEST(ReferenceCheck, ShippedListsParseAndCoverBench1) {
  for (const char* size : {"96x54", "24x14"}) {  // the quick preset, and its size in the tests
    Settings s = *presetSettings("quick");
    const frame::Size wh = *frame::parseSize(size);
    s.width = wh.width;
    s.height = wh.height;
    const ReferenceList l = shippedList(s);
    ASSERT_FALSE(::testing::Test::HasFailure()) << "the list is missing or does not parse";
    EXPECT_EQ(l.width, wh.width);
    EXPECT_EQ(l.height, wh.height);
    EXPECT_EQ(l.debris, 80u);
    EXPECT_EQ(l.steps, 72u);
    ASSERT_EQ(l.traces.size(), 1u);
    EXPECT_EQ(l.traces[0].name, "bench_1");
    EXPECT_EQ(l.frames.size(), 400u);  // every 6th tick of 2400
  }
}

// The lists made on a GPU (Default, RTX 5090, Extreme; all four runs) are too costly to remake in the tests, so
// their shape is checked instead: each names its preset's settings, covers every run's grid of ticks once and in
// order, and all of them name the same four trace files as one another, bench_1's being the file the quick list
// (which the strict bench test ties to the real traces) was made from. A trace changed without its lists remade,
// or a truncated or hand-edited list, fails here.
TEST(ReferenceCheck, GpuMadeListsCoverEveryRunOfTheirPresets) {
  const ReferenceList quick = shippedList(*presetSettings("quick"));
  ASSERT_EQ(quick.traces.size(), 1u);
  const ReferenceList first = shippedList(*presetSettings("default"));  // the others must name its four files
  for (const char* preset : {"default", "rtx5090", "extreme"}) {
    SCOPED_TRACE(preset);
    const Settings s = *presetSettings(preset);
    const ReferenceList l = shippedList(s);
    EXPECT_EQ(l.width, s.width);
    EXPECT_EQ(l.height, s.height);
    EXPECT_EQ(l.debris, s.debris);
    EXPECT_EQ(l.steps, s.steps);
    EXPECT_EQ(l.shadowSteps, limits::kMaxShadowSteps);
    EXPECT_EQ(l.frameStep, s.frameStep);
    ASSERT_EQ(l.traces.size(), 4u);
    for (std::uint32_t run = 1; run <= 4; ++run) {
      EXPECT_EQ(l.traces[run - 1].run, run);
      EXPECT_EQ(l.traces[run - 1].name, fmt::format("bench_{}", run));
    }
    EXPECT_EQ(l.traces[0].fileHash, quick.traces[0].fileHash) << "bench_1 is not the file the quick list was made from";
    for (std::size_t i = 0; i < l.traces.size() && i < first.traces.size(); ++i) {
      EXPECT_EQ(l.traces[i].fileHash, first.traces[i].fileHash) << l.traces[i].name;
    }
    // Every (run, tick) of the grid, in order: run 1..4, ticks frameStep, 2 frameStep, ... 2400.
    const std::uint32_t perRun = 2400 / s.frameStep;
    ASSERT_EQ(l.frames.size(), 4u * perRun);
    for (std::size_t i = 0; i < l.frames.size(); ++i) {
      const std::uint32_t run = static_cast<std::uint32_t>(i / perRun) + 1;
      const std::uint32_t tick = static_cast<std::uint32_t>(i % perRun + 1) * s.frameStep;
      ASSERT_EQ(l.frames[i].run, run) << "frame line " << i;
      ASSERT_EQ(l.frames[i].tick, tick) << "frame line " << i;
    }
  }
}

}  // namespace
}  // namespace rad::bench
