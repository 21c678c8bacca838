// tests/trace_test.cpp — the trace contract: golden hashes, byte-identical recording, keyframe seeking, desync
// detection, and a decoder that refuses every kind of damage.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "replay/replay.h"
#include "test_paths.h"
#include "tools/bench/bench.h"

namespace rad::replay {
namespace {

std::map<std::string, std::string> goldenHashes() {
  std::ifstream in(test::tracePath("golden.txt"));
  std::map<std::string, std::string> golden;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string file, hash;
    words >> file >> hash;
    golden[file] = hash;
  }
  return golden;
}

std::string hex(std::uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

Trace small(std::uint32_t ticks, std::uint32_t keyframeInterval) {
  Metadata m;
  m.name = "small";
  m.seed = 77;
  m.ticks = ticks;
  m.autoplay = true;
  m.debrisCap = 320;
  m.keyframeInterval = keyframeInterval;
  auto script = parseScript("10 rgb\n20 double\n30 steps 200\n", "inline", ticks);
  EXPECT_TRUE(script.ok());
  return record(m, *script);
}

// ---- Golden hashes -----------------------------------------------------------------------------------------------

// The benchmark refuses canonical traces that end anywhere but here; golden.txt is the contract they must agree with.
TEST(Golden, TheBenchmarksCanonicalHashesAreTheGoldenOnes) {
  const auto golden = goldenHashes();
  for (const char* name : {"bench_warmup", "bench_1", "bench_2", "bench_3", "bench_4"}) {
    ASSERT_EQ(golden.count(std::string(name) + ".rtrace"), 1u) << name;
    EXPECT_EQ(hex(bench::canonicalFinalHash(name)), golden.at(std::string(name) + ".rtrace")) << name;
  }
  EXPECT_EQ(bench::canonicalFinalHash("test_short"), 0u);
}

TEST(Golden, EveryShippedTraceVerifiesToItsGoldenHash) {
  const auto golden = goldenHashes();
  ASSERT_GE(golden.size(), 7u);
  for (const auto& [file, hash] : golden) {
    SCOPED_TRACE(file);
    const Trace t = test::loadTrace(file);
    auto r = verify(t);
    ASSERT_TRUE(r.ok());
    EXPECT_FALSE(r->divergence.has_value()) << describe(*r->divergence);
    EXPECT_EQ(r->ticksChecked, t.meta.ticks);
    EXPECT_EQ(hex(r->finalHash), hash);
  }
}

TEST(Golden, CanonicalRunsAreFortySecondsWithTheirOwnSeeds) {
  std::set<std::uint64_t> seeds;
  int manyBallRuns = 0;
  for (const char* name : {"bench_1.rtrace", "bench_2.rtrace", "bench_3.rtrace", "bench_4.rtrace"}) {
    const Trace t = test::loadTrace(name);
    EXPECT_EQ(t.meta.ticks, 2400u);
    EXPECT_TRUE(t.meta.autoplay);
    seeds.insert(t.meta.seed);
    int most = 0;
    sim::State s = sim::makeInitialState(startOptions(t.meta));
    for (const sim::Input& in : t.inputs) {
      sim::step(s, in);
      most = std::max(most, sim::ballsInPlay(s));
    }
    manyBallRuns += most >= 6 ? 1 : 0;
  }
  EXPECT_EQ(seeds.size(), 4u);
  EXPECT_GE(manyBallRuns, 1);
}

TEST(Golden, ChangingBehaviourChangesTheHash) {
  // The golden hashes are only worth something if they move when the game does: flip one button in one tick.
  Trace t = test::loadTrace("bench_1.rtrace");
  Script script{t.inputs, t.events};
  script.inputs[1000].buttons ^= sim::kSpawnOne;
  const Trace changed = record(t.meta, script);
  EXPECT_NE(changed.hashes.back().whole, t.hashes.back().whole);
  EXPECT_EQ(changed.hashes[999].whole, t.hashes[999].whole);  // the past is untouched
}

// ---- Recording ---------------------------------------------------------------------------------------------------

TEST(Record, SameInputsGiveIdenticalBytes) {
  EXPECT_EQ(encodeTrace(small(400, 100)), encodeTrace(small(400, 100)));
}

TEST(Record, ShippedTracesReRecordToTheSameInputsHashesAndKeyframes) {
  for (const char* name : {"bench_2.rtrace", "test_manual.rtrace"}) {
    SCOPED_TRACE(name);
    const Trace t = test::loadTrace(name);
    const Trace again = record(t.meta, Script{t.inputs, t.events});
    EXPECT_EQ(again.hashes, t.hashes);
    ASSERT_EQ(again.keyframes.size(), t.keyframes.size());
    for (std::size_t i = 0; i < t.keyframes.size(); ++i) EXPECT_EQ(again.keyframes[i].compressed, t.keyframes[i].compressed);
  }
}

TEST(Record, EncodeDecodeRoundTrip) {
  const Trace t = small(300, 100);
  const auto bytes = encodeTrace(t);
  auto back = decodeTrace(bytes, "mem");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->inputs, t.inputs);
  EXPECT_EQ(back->hashes, t.hashes);
  EXPECT_EQ(back->events, t.events);
  EXPECT_EQ(back->keyframes.size(), 3u);
  EXPECT_EQ(encodeTrace(*back), bytes);
}

TEST(Record, FortySecondTraceWithoutKeyframesIsUnder64KB) {
  const Trace t = test::loadTrace("bench_1.rtrace");
  Metadata m = t.meta;
  m.keyframeInterval = 0;
  const auto bytes = encodeTrace(record(m, Script{t.inputs, t.events}));
  EXPECT_LT(bytes.size(), 64u * 1024u);
}

// ---- Seeking -----------------------------------------------------------------------------------------------------

TEST(Seek, FromKeyframeEqualsFromTickZero) {
  const Trace t = test::loadTrace("bench_2.rtrace");
  ASSERT_FALSE(t.keyframes.empty());
  for (std::uint32_t tick : {0u, 1u, 599u, 600u, 601u, 1337u, 1800u, 2399u, 2400u}) {
    SCOPED_TRACE(tick);
    auto seeked = stateAt(t, tick);
    ASSERT_TRUE(seeked.ok());
    const sim::State reference = stateFromStart(t, tick);
    EXPECT_EQ(sim::serializeState(*seeked), sim::serializeState(reference));
    if (tick > 0) {
      EXPECT_EQ(sim::hashState(*seeked).whole, t.hashes[tick - 1].whole);
    }
  }
  EXPECT_FALSE(stateAt(t, 2401).ok());
}

// ---- Desync ------------------------------------------------------------------------------------------------------

TEST(Desync, MutatedInputIsFoundAtItsTickAndPart) {
  Trace t = test::loadTrace("bench_1.rtrace");
  t.inputs[700].buttons |= sim::kSpawnRgb;  // three extra balls appear during tick 700 -> state 701
  auto r = verify(t);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->divergence.has_value());
  EXPECT_EQ(r->divergence->tick, 701u);
  EXPECT_NE(std::find(r->divergence->parts.begin(), r->divergence->parts.end(), sim::Part::Balls),
            r->divergence->parts.end());
  // Verified only up to a tick before it, the trace replays as recorded that far, and no tick after it is simulated.
  auto upTo = verify(t, 700);
  ASSERT_TRUE(upTo.ok());
  EXPECT_FALSE(upTo->divergence.has_value());
  EXPECT_EQ(upTo->ticksChecked, 700u);
  EXPECT_EQ(verify(t, 701)->divergence.value_or(Divergence{}).tick, 701u);
}

TEST(Desync, DamagedKeyframeIsCaught) {
  Trace t = test::loadTrace("test_manual.rtrace");
  ASSERT_GE(t.keyframes.size(), 2u);
  auto state = decodeKeyframe(t.keyframes[1], "k");
  ASSERT_TRUE(state.ok());
  state->paddle.x += 1.0f;
  t.keyframes[1] = encodeKeyframe(*state);
  auto r = verify(t);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->divergence.has_value());
  EXPECT_EQ(r->divergence->what, "keyframe");
  EXPECT_EQ(r->divergence->tick, t.keyframes[1].tick);
  EXPECT_EQ(r->divergence->parts, std::vector<sim::Part>{sim::Part::Paddle});
  // Written to a file (valid checksums), it is a damaged file for every command, not a state a seek would show; the
  // message names the file and the offset.
  const auto refusedWith = [](const Trace& written, const std::string& text) {
    auto read = decodeTrace(encodeTrace(written), "k.rtrace");
    ASSERT_FALSE(read.ok());
    EXPECT_NE(read.error().message.find(text), std::string::npos) << read.error().message;
    EXPECT_NE(read.error().message.find("(at byte "), std::string::npos) << read.error().message;
  };
  refusedWith(t, fmt::format("k.rtrace: keyframe at tick {} is not the state whose hash is recorded", t.keyframes[1].tick));
  // A keyframe whose compressed bytes do not decompress likewise.
  Trace broken = test::loadTrace("test_manual.rtrace");
  broken.keyframes[0].rawSize += 1;
  refusedWith(broken, fmt::format("k.rtrace: keyframe at tick {} is damaged (bad compressed frame) (at byte",
                                  broken.keyframes[0].tick));
}

TEST(Diff, FindsFirstDivergentTickAndPart) {
  const Trace a = test::loadTrace("bench_3.rtrace");
  Script script{a.inputs, a.events};
  script.inputs[1234].buttons |= sim::kToggleDebris;
  const Trace b = record(a.meta, script);
  const DiffReport d = diff(a, b);
  ASSERT_TRUE(d.divergence.has_value());
  EXPECT_EQ(d.divergence->tick, 1235u);
  EXPECT_EQ(d.firstInputDifference.value_or(0), 1234u);
  EXPECT_NE(std::find(d.divergence->parts.begin(), d.divergence->parts.end(), sim::Part::Game), d.divergence->parts.end());
  EXPECT_TRUE(diff(a, a).identical());
}

// Tick 0 is the state before any tick: two seeds part there (the RNG), before the first recorded hash.
TEST(Diff, NamesAreALabelQuotedUnambiguously) {
  Trace a = test::loadTrace("test_short.rtrace");
  Trace b = a;
  a.meta.name = "my \"odd\" name";
  b.meta.name = "back\\slash";
  const DiffReport d = diff(a, b);
  EXPECT_TRUE(d.identical());
  EXPECT_EQ(d.namesDiffer.value_or(""), R"("my \"odd\" name" vs "back\\slash")");
}

TEST(Diff, TwoSeedsPartAtTickZero) {
  const Trace a = test::loadTrace("bench_3.rtrace");
  Metadata other = a.meta;
  other.seed = a.meta.seed + 1;
  const Trace b = record(other, Script{a.inputs, a.events});
  const DiffReport d = diff(a, b);
  ASSERT_TRUE(d.divergence.has_value());
  EXPECT_EQ(d.divergence->tick, 0u);
  EXPECT_EQ(d.divergence->what, "initial state");
  EXPECT_NE(std::find(d.divergence->parts.begin(), d.divergence->parts.end(), sim::Part::Rng), d.divergence->parts.end());
}

TEST(Diff, NamesTheFirstRenderSettingChangeThatDiffers) {
  const Trace a = test::loadTrace("bench_3.rtrace");
  Script script{a.inputs, a.events};
  script.events.push_back({900, RenderSetting::Brightness, 2.0f});
  std::stable_sort(script.events.begin(), script.events.end(), [](const RenderEvent& x, const RenderEvent& y) { return x.tick < y.tick; });
  const Trace b = record(a.meta, script);
  const DiffReport d = diff(a, b);
  EXPECT_FALSE(d.divergence.has_value()) << "a render setting changes no state";
  EXPECT_FALSE(d.identical());
  EXPECT_EQ(d.firstEventDifference.value_or(""), "tick 900: no change vs brightness 2");
  EXPECT_EQ(diff(b, a).firstEventDifference.value_or(""), "tick 900: brightness 2 vs no change");
  Trace brighter = a;
  brighter.meta.render.brightness = 1.5f;
  ASSERT_EQ(diff(a, brighter).metadataDifferences.size(), 1u);
  EXPECT_NE(diff(a, brighter).metadataDifferences[0].find("render.brightness"), std::string::npos);
}

// ---- Scripts -----------------------------------------------------------------------------------------------------

TEST(Script, ParsesActionsDurationsAndSettings) {
  auto s = parseScript("# comment\n  5 left 3   # hold\n7 launch\n9 steps 96\n8 glow 2.5\n", "t", 20);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->inputs[4].buttons, 0);
  EXPECT_EQ(s->inputs[5].buttons, sim::kLeft);
  EXPECT_EQ(s->inputs[7].buttons, sim::kLeft | sim::kLaunch);
  EXPECT_EQ(s->inputs[8].buttons, 0);
  ASSERT_EQ(s->events.size(), 2u);
  EXPECT_EQ(s->events[0].setting, RenderSetting::Glow);  // ordered by tick
  EXPECT_EQ(s->events[1].value, 96.0f);
  // A byte-order mark before the first line (as some editors save text) is not part of its tick.
  auto bom = parseScript("\xEF\xBB\xBF" "5 left 3\n", "t", 20);
  ASSERT_TRUE(bom.ok()) << bom.error().message;
  EXPECT_EQ(bom->inputs[5].buttons, sim::kLeft);
}

TEST(Script, ErrorsNameTheLine) {
  struct Case {
    const char* text;
    const char* expect;
  };
  for (const Case& c : {Case{"1 launch\n2 jump\n", "t:2: unknown action 'jump'"},
                        Case{"x launch\n", "t:1: bad tick 'x'"},
                        Case{"\n\n-3 launch\n", "t:3: bad tick '-3'"},
                        Case{"10 launch\n", "t:1: tick 10 is past the end"},
                        Case{"1 launch now\n", "t:1: 'launch' takes no argument"},
                        Case{"1 steps 4096\n", "t:1: steps must be"},
                        Case{"1\n", "t:1: missing action"},
                        Case{"5 left 9\n", "t:1: 'left' for 9 ticks runs past the end"},
                        // A binary file given as a script: its bytes are named, never echoed raw.
                        Case{"\xff\xfe\x01 launch\n", "t:1: bad tick '\\xff\\xfe\\x01'"}}) {
    auto s = parseScript(c.text, "t", 10);
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_EQ(s.error().exit, Exit::BadInput);
    EXPECT_NE(s.error().message.find(c.expect), std::string::npos) << s.error().message;
  }
}

// ---- Damage ------------------------------------------------------------------------------------------------------

TEST(Damage, TruncationAtEveryByteIsRefused) {
  const auto bytes = encodeTrace(small(120, 40));
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = decodeTrace(std::span(bytes.data(), n), "cut");
    ASSERT_FALSE(r.ok()) << "accepted a trace cut at byte " << n;
    EXPECT_EQ(r.error().exit, Exit::BadInput);
  }
}

TEST(Damage, EveryFlippedBitIsRefused) {
  const auto bytes = encodeTrace(small(60, 20));
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto copy = bytes;
      copy[i] ^= static_cast<std::uint8_t>(1u << bit);
      auto r = decodeTrace(copy, "flip");
      ASSERT_FALSE(r.ok()) << "accepted a flipped bit " << bit << " at byte " << i;
    }
  }
}

TEST(Damage, MessagesNameTheProblem) {
  const auto good = encodeTrace(small(60, 20));
  auto expectError = [](std::vector<std::uint8_t> b, const char* text) {
    auto r = decodeTrace(b, "f");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find(text), std::string::npos) << r.error().message;
  };
  expectError({}, "empty file");
  expectError(std::vector<std::uint8_t>(good.begin(), good.begin() + 20), "shorter than the 48-byte trace header");
  const std::string text = "just a line of text\n";  // short, but no trace's start: not "truncated"
  expectError(std::vector<std::uint8_t>(text.begin(), text.end()), "not a Radiance trace (wrong magic bytes)");
  auto wrongMagic = good;
  wrongMagic[1] = 'X';
  expectError(wrongMagic, "wrong magic");
  auto textMode = good;
  textMode[4] = '\n';  // CR LF became LF
  expectError(textMode, "text mode");
  auto newer = good;
  newer[12] = 9;
  expectError(newer, "container version 9 is newer");
  auto truncated = std::vector<std::uint8_t>(good.begin(), good.end() - 10);
  expectError(truncated, "truncated");
  auto garbage = std::vector<std::uint8_t>(4096, 0x5a);
  expectError(garbage, "wrong magic");
  Trace absurd = small(60, 0);
  absurd.meta.ticks = kMaxTicks;  // claims hours of ticks, carries one minute's hashes
  expectError(encodeTrace(absurd), "hash chunk holds");
  auto flippedHash = good;
  flippedHash[good.size() / 2] ^= 0x10;
  expectError(flippedHash, "checksum mismatch");
  // Checksums all valid, keyframes not where the metadata puts them (test_short: one every 100 of 300 ticks).
  const Trace shortTrace = test::loadTrace("test_short.rtrace");
  ASSERT_EQ(shortTrace.keyframes.size(), 3u);
  Trace otherInterval = shortTrace;
  otherInterval.meta.keyframeInterval = 7;
  expectError(encodeTrace(otherInterval), "keyframe at tick 100 where keyframe_interval 7 puts one at tick 7");
  Trace missing = shortTrace;
  missing.keyframes.pop_back();
  expectError(encodeTrace(missing), "2 keyframes where keyframe_interval 100 over 300 ticks puts 3");
  Trace noneExpected = shortTrace;
  noneExpected.meta.keyframeInterval = 0;
  expectError(encodeTrace(noneExpected), "keyframe at tick 100 where keyframe_interval 0 puts none");
}

}  // namespace
}  // namespace rad::replay
