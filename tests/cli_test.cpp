// tests/cli_test.cpp — the `radiance` command as users and scripts see it: exit statuses (docs/RULES.md, "Exit statuses"), one-line messages,
// nothing half-written.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "replay/replay.h"
#include "test_paths.h"

namespace rad {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / fs::path("radiance-cli-" + std::to_string(::getpid()) + "-" +
                                                ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome radiance(const std::string& args) {
    const std::string cmd = test::radianceBinary() + " " + args + " >" + (dir_ / "out").string() + " 2>" + (dir_ / "err").string();
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / "out"), slurp(dir_ / "err")};
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  }
  fs::path dir_;
};

void expectRefused(const Outcome& r, int status, const std::string& text) {
  EXPECT_EQ(r.status, status) << r.err;
  EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
}

TEST_F(Cli, HelpOnEveryCommand) {
  for (const char* cmd : {"", "record", "trace", "trace info", "trace verify", "trace dump", "trace diff",
                          "render", "validate", "devices", "kernels", "bench", "score", "accuracy", "play", "report",
                          "report create", "report check", "report info", "report extract"}) {
    const Outcome r = radiance(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("Usage: radiance " + std::string(cmd)), std::string::npos) << cmd;  // its own help
    // What an option takes reads in words: no CLI11 type names ("UINT:UINT in [1 - 1024]", "TEXT:{strict,fast}").
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
      const std::string opts = line.substr(0, line.find("  ", 2));  // the option column, up to its text
      for (const char* typeName : {"UINT", "TEXT", "FLOAT", "VALUE"}) EXPECT_EQ(opts.find(typeName), std::string::npos) << cmd << ": " << line;
    }
  }
  // Every command's help ends with its exit statuses, and says what 1 means where a check can fail.
  for (const char* cmd : {"record", "trace info", "trace verify", "trace dump", "trace diff", "render", "validate",
                          "devices", "kernels", "bench", "score", "accuracy", "play", "report create", "report check",
                          "report info", "report extract"}) {
    const Outcome r = radiance(std::string(cmd) + " --help");
    EXPECT_NE(r.out.find("Exit status: 0 done"), std::string::npos) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("; 2 bad usage or input"), std::string::npos) << cmd;
  }
  EXPECT_NE(radiance("bench --help").out.find("; 1 stopped early, a verified frame differs"), std::string::npos);
  EXPECT_NE(radiance("trace diff --help").out.find("; 1 the traces differ"), std::string::npos);
  EXPECT_EQ(radiance("devices --help").out.find("; 1 "), std::string::npos) << "devices has no check that fails";
  const Outcome render = radiance("render --help");
  for (const char* shown : {"--trace FILE REQUIRED", "--steps N ", "--mode {strict,fast}=strict", "-o,--output DIR", "--profile-repeats N (1..9)"}) {
    EXPECT_NE(render.out.find(shown), std::string::npos) << shown << " in " << render.out;
  }
}

TEST_F(Cli, BadUsageIsStatusTwo) {
  EXPECT_EQ(radiance("").status, 2);
  EXPECT_EQ(radiance("frobnicate").status, 2);
  EXPECT_EQ(radiance("record --seed 1 --ticks 0 -o x.rtrace").status, 2);
  EXPECT_EQ(radiance("record --seed 1 --ticks 10 --level 7 -o x.rtrace").status, 2);  // levels 1..6, as the game shows them
  EXPECT_EQ(radiance("record --seed 1 --ticks 10 --level 0 -o x.rtrace").status, 2);
  EXPECT_EQ(radiance("record --seed 1 --ticks 10 --debris-cap 9000 -o x.rtrace").status, 2);
  EXPECT_EQ(radiance("trace").status, 2);
  // The parser's own errors are one line in the house style, a repeated option named as such.
  expectRefused(radiance("render --trace x.rtrace --threads 100000"), 2, "radiance: --threads: Value 100000 not in range 0 to 1024");
  expectRefused(radiance("bench --preset quick --preset default"), 2, "radiance: --preset: given more than once");
  expectRefused(radiance("render --trace x.rtrace --profile-repeats 3"), 2, "radiance: --profile-repeats requires --profile");
  expectRefused(radiance("render --trace x.rtrace --no-such-option"), 2, "radiance: The following argument was not expected");
}

// A missing or mistyped command is named, with the commands that would do, at the level where it went wrong.
TEST_F(Cli, AMissingOrUnknownCommandListsTheCommands) {
  expectRefused(radiance("trace"), 2, "radiance trace: needs a command: info, verify, dump, diff (radiance trace --help");
  expectRefused(radiance("trace foo"), 2, "radiance trace: 'foo' is not a trace command; the commands are info, verify, dump, diff");
  expectRefused(radiance("report"), 2, "radiance report: needs a command: create, check, info");
  expectRefused(radiance("report chek x.rreport"), 2, "radiance report: 'chek' is not a report command");
  expectRefused(radiance("frobnicate"), 2, "radiance: 'frobnicate' is not a radiance command; the commands are record, trace, render");
  expectRefused(radiance("trace --bogus"), 2, "radiance trace: '--bogus' is not an option of radiance trace; the commands are info");
  // Once the command is found, its own options' errors stay as they were.
  expectRefused(radiance("trace info"), 2, "radiance: file is required");
}

TEST_F(Cli, UnreadableFilesAreStatusTwoWithAMessage) {
  expectRefused(radiance("trace verify " + path("missing.rtrace")), 2, "no such file");
  expectRefused(radiance("trace info " + dir_.string()), 2, "is a directory");
  write("empty.rtrace", "");
  expectRefused(radiance("trace verify " + path("empty.rtrace")), 2, "empty file");
  write("garbage.rtrace", std::string(5000, 'g'));
  expectRefused(radiance("trace verify " + path("garbage.rtrace")), 2, "wrong magic");
  const std::string good = slurp(test::tracePath("test_short.rtrace"));
  write("cut.rtrace", good.substr(0, good.size() / 2));
  expectRefused(radiance("trace verify " + path("cut.rtrace")), 2, "truncated");
  std::string flipped = good;
  flipped[200] = static_cast<char>(flipped[200] ^ 0x04);
  write("flipped.rtrace", flipped);
  expectRefused(radiance("trace info " + path("flipped.rtrace")), 2, "at byte");
  std::string newer = good;
  newer[12] = 2;
  write("newer.rtrace", newer);
  expectRefused(radiance("trace dump " + path("newer.rtrace") + " --tick 3"), 2, "newer than this build");
}

TEST_F(Cli, ScriptErrorsNameTheLine) {
  write("bad.script", "10 launch\n# fine\n20 teleport\n");
  expectRefused(radiance("record --seed 1 --ticks 100 --script " + path("bad.script") + " -o " + path("x.rtrace")), 2,
                "bad.script:3: unknown action 'teleport'");
  write("late.script", "100 launch\n");
  expectRefused(radiance("record --seed 1 --ticks 100 --script " + path("late.script") + " -o " + path("x.rtrace")), 2,
                "late.script:1: tick 100 is past the end");
  EXPECT_FALSE(fs::exists(path("x.rtrace"))) << "nothing half-written";
}

TEST_F(Cli, RecordVerifyAndDesync) {
  const Outcome rec = radiance("record --seed 5 --ticks 900 --autoplay -o " + path("a.rtrace"));
  ASSERT_EQ(rec.status, 0) << rec.err;
  const Outcome ok = radiance("trace verify " + path("a.rtrace"));
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("OK"), std::string::npos);

  // Mutate one input and re-encode with the original hashes: verify must name the tick and the part.
  auto t = replay::readTraceFile(path("a.rtrace"));
  ASSERT_TRUE(t.ok());
  t->inputs[450].buttons |= sim::kSpawnRgb;
  ASSERT_TRUE(replay::writeTraceFile(path("b.rtrace"), *t).ok());
  const Outcome bad = radiance("trace verify " + path("b.rtrace"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("tick 451"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("balls"), std::string::npos) << bad.err;

  // Rendering it still works, but a frame at or after the desync is said to show this build's game, in the output and
  // in render.json; a frame before it is not.
  const Outcome late = radiance("render --trace " + path("b.rtrace") + " --frames 460 --size 32x18 --no-exr -o " + path("late"));
  EXPECT_EQ(late.status, 0) << late.err;
  EXPECT_NE(late.err.find("does not replay as recorded on this build, first divergence at tick 451"), std::string::npos) << late.err;
  EXPECT_NE(late.err.find("frames from tick 451 on"), std::string::npos) << late.err;
  const auto lateJson = nlohmann::json::parse(slurp(path("late") + "/render.json"));
  EXPECT_NE(lateJson["trace_desync"].get<std::string>().find("tick 451"), std::string::npos) << lateJson["trace_desync"];
  const Outcome early = radiance("render --trace " + path("b.rtrace") + " --frames 440 --size 32x18 --no-exr -o " + path("early"));
  EXPECT_EQ(early.status, 0) << early.err;
  EXPECT_EQ(early.err.find("warning"), std::string::npos) << early.err;
  EXPECT_TRUE(nlohmann::json::parse(slurp(path("early") + "/render.json"))["trace_desync"].is_null());
  const Outcome sweep = radiance("accuracy --trace " + path("b.rtrace") + " --frames 460 --size 16x9 --knobs effects "
                                 "--backend cpu --repeats 1 --max-repeats 1 --time-limit 0 -o " + path("sweep"));
  EXPECT_EQ(sweep.status, 0) << sweep.err;
  EXPECT_NE(sweep.err.find("does not replay as recorded on this build, first divergence at tick 451"), std::string::npos) << sweep.err;
  // A dump after the desync prints this build's state and says it is not the recorded one (exit 1); before it, 0.
  const Outcome dumpLate = radiance("trace dump " + path("b.rtrace") + " --tick 460");
  EXPECT_EQ(dumpLate.status, 1) << dumpLate.err;
  EXPECT_NE(dumpLate.err.find("the state at tick 460 is not the recorded one"), std::string::npos) << dumpLate.err;
  EXPECT_EQ(radiance("trace dump " + path("b.rtrace") + " --tick 440").status, 0);

  // A keyframe that does not decompress (valid checksums) is a damaged file for every command, info included.
  auto k = replay::readTraceFile(path("a.rtrace"));
  ASSERT_TRUE(k.ok());
  ASSERT_FALSE(k->keyframes.empty());
  k->keyframes[0].rawSize += 1;
  ASSERT_TRUE(replay::writeTraceFile(path("k.rtrace"), *k).ok());
  for (const char* command : {"trace info ", "trace verify ", "trace diff "}) {
    const std::string args = std::string(command) + path("k.rtrace") + (std::string(command) == "trace diff " ? " " + path("a.rtrace") : "");
    expectRefused(radiance(args), 2, path("k.rtrace") + ": keyframe at tick 600 is damaged (bad compressed frame) (at byte");
  }
}

TEST_F(Cli, TraceInfoListsTheRenderChanges) {
  write("changes.script", "10 steps 100\n20 brightness 2\n30 glow 0.5\n");
  ASSERT_EQ(radiance("record --seed 2 --ticks 60 --level 3 --script " + path("changes.script") + " -o " + path("c.rtrace")).status, 0);
  const Outcome info = radiance("trace info " + path("c.rtrace"));
  EXPECT_EQ(info.status, 0) << info.err;
  // Levels are numbered as the game's HUD and Mission Control show them; the file's field counts from 0.
  EXPECT_NE(info.out.find("start           level 3,"), std::string::npos) << info.out;
  EXPECT_EQ(nlohmann::json::parse(radiance("trace info --json " + path("c.rtrace")).out)["level"], 2);
  EXPECT_NE(info.out.find("3 timed changes\n    from tick 10      steps 100\n    from tick 20      brightness 2\n"
                          "    from tick 30      glow 0.5\n"), std::string::npos) << info.out;
  // A long list stops after twelve and says how many more --json has.
  std::string many;
  for (int i = 0; i < 15; ++i) many += fmt::format("{} steps {}\n", 1 + i, 40 + i);
  write("many.script", many);
  ASSERT_EQ(radiance("record --seed 2 --ticks 60 --script " + path("many.script") + " -o " + path("m.rtrace")).status, 0);
  const Outcome longer = radiance("trace info " + path("m.rtrace"));
  EXPECT_NE(longer.out.find("    from tick 12      steps 51\n    and 3 more (--json lists them all)\n"), std::string::npos)
      << longer.out;
  EXPECT_EQ(longer.out.find("steps 52"), std::string::npos) << longer.out;
}

TEST_F(Cli, DiffExitStatusAndReport) {
  ASSERT_EQ(radiance("record --seed 5 --ticks 600 --autoplay -o " + path("a.rtrace")).status, 0);
  ASSERT_EQ(radiance("record --seed 5 --ticks 600 --autoplay -o " + path("same.rtrace")).status, 0);
  write("nudge.script", "300 left 5\n301 split\n");
  ASSERT_EQ(radiance("record --seed 5 --ticks 600 --autoplay --script " + path("nudge.script") + " -o " + path("b.rtrace")).status, 0);
  EXPECT_EQ(radiance("trace diff " + path("a.rtrace") + " " + path("same.rtrace")).status, 0);
  // Another name is the same game under another label: said, and still identical.
  ASSERT_EQ(radiance("record --seed 5 --ticks 600 --autoplay --name other -o " + path("renamed.rtrace")).status, 0);
  const Outcome renamed = radiance("trace diff " + path("a.rtrace") + " " + path("renamed.rtrace"));
  EXPECT_EQ(renamed.status, 0) << renamed.out;
  EXPECT_NE(renamed.out.find("names differ: "), std::string::npos) << renamed.out;
  EXPECT_NE(renamed.out.find("\"other\""), std::string::npos) << renamed.out;
  EXPECT_NE(renamed.out.find("identical: 600 ticks"), std::string::npos) << renamed.out;
  // So is another keyframe interval: where the file can seek, said, not a difference of the game.
  ASSERT_EQ(radiance("record --seed 5 --ticks 600 --autoplay --keyframe-interval 0 -o " + path("a0.rtrace")).status, 0);
  const Outcome sparse = radiance("trace diff " + path("a.rtrace") + " " + path("a0.rtrace"));
  EXPECT_EQ(sparse.status, 0) << sparse.out;
  EXPECT_NE(sparse.out.find("keyframe intervals differ: 600 vs 0"), std::string::npos) << sparse.out;
  const Outcome d = radiance("trace diff " + path("a.rtrace") + " " + path("b.rtrace"));
  EXPECT_EQ(d.status, 1);
  EXPECT_NE(d.out.find("inputs first differ at tick 300"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("first divergence at tick 302"), std::string::npos) << d.out;
}

TEST_F(Cli, DumpPrintsFloatsThatReadBackBitExact) {
  const Outcome r = radiance("trace dump " + test::tracePath("bench_2.rtrace") + " --tick 1500 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  auto t = replay::readTraceFile(test::tracePath("bench_2.rtrace"));
  ASSERT_TRUE(t.ok());
  const sim::State s = replay::stateFromStart(*t, 1500);
  EXPECT_EQ(j["tick"], 1500);
  ASSERT_EQ(j["debris"].size(), s.debris.size());
  for (std::size_t i = 0; i < s.debris.size(); ++i) {
    const float x = static_cast<float>(j["debris"][i]["pos"][0].template get<double>());
    const float w = static_cast<float>(j["debris"][i]["spin"].template get<double>());
    EXPECT_EQ(std::bit_cast<std::uint32_t>(x), std::bit_cast<std::uint32_t>(s.debris[i].pos.x));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(w), std::bit_cast<std::uint32_t>(s.debris[i].vel.w));
  }
  const float px = static_cast<float>(j["paddle"]["pos"][0].template get<double>());
  EXPECT_EQ(std::bit_cast<std::uint32_t>(px), std::bit_cast<std::uint32_t>(s.paddle.x));
  for (const char* key : {"hash", "paddle", "balls", "bricks", "debris", "rng"}) EXPECT_TRUE(j.contains(key)) << key;
  for (const char* tick : {"99999", "99999999999", "-1"}) {
    expectRefused(radiance("trace dump " + test::tracePath("bench_2.rtrace") + " --tick " + tick), 2, "is outside the trace: 0");
  }
}

// A write that fails half way (the file-size limit cuts the temporary file short: the write reports EFBIG) must leave
// neither the target nor the temporary file behind; the directory holds exactly what it held before.
TEST_F(Cli, FailedWriteLeavesNothingBehind) {
  expectRefused(radiance("record --seed 1 --ticks 10 -o " + path("no/such/dir/x.rtrace")), 2, "does not exist");
  EXPECT_FALSE(fs::exists(dir_ / "no"));
  write("plain", "a file where a folder would be");
  expectRefused(radiance("record --seed 1 --ticks 10 -o " + path("plain/deeper/x.rtrace")), 2, path("plain") + " is not a folder");
  fs::create_directories(dir_ / "w");
  const std::string cmd = "sh -c \"trap '' XFSZ; ulimit -f 4; exec " + test::radianceBinary() +
                          " record --seed 1 --ticks 3000 --autoplay -o " + path("w/x.rtrace") + "\" 2>" + path("err");
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 3) << slurp(dir_ / "err");
  EXPECT_NE(slurp(dir_ / "err").find("write failed"), std::string::npos) << slurp(dir_ / "err");
  EXPECT_TRUE(fs::is_empty(dir_ / "w")) << "a temporary or partial file was left behind";
}

// ---- A new user's first commands, and what a review found -------------------------------------------------------

TEST_F(Cli, NoCommandPrintsTheCommandListWithStatusTwo) {
  const Outcome r = radiance("");
  EXPECT_EQ(r.status, 2);
  for (const char* command : {"record", "trace", "render", "validate", "bench", "score", "accuracy", "devices"}) {
    EXPECT_NE(r.err.find(command), std::string::npos) << "the list lacks " << command << ":\n" << r.err;
  }
}

TEST_F(Cli, UnwritableOutputFoldersAreBadInputNotACrash) {
  const std::string trace = test::tracePath("test_short.rtrace");
  expectRefused(radiance("validate --trace " + trace + " --frames 10 --size 16x9 --heatmaps /proc/x"), 2,
                "/proc/x: cannot create output directory");
  expectRefused(radiance("render --trace " + trace + " --frames 10 --size 16x9 -o /proc/x"), 2,
                "/proc/x: cannot create output directory");
  // The message says why: here a file stands where a folder of the path must go.
  const fs::path file = dir_ / "a_file";
  std::ofstream(file) << "x";
  expectRefused(radiance("render --trace " + trace + " --frames 10 --size 16x9 -o " + (file / "out").string()), 2,
                file.string() + " is not a folder");
}

// /proc is a folder that takes no new file, even for root: what a read-only mount looks like to a command. Each is
// refused before any work (the benchmark and the accuracy sweep would otherwise run to the end and lose it all).
TEST_F(Cli, OutputsThatCannotBeWrittenAreRefusedBeforeTheWork) {
  const std::string trace = test::tracePath("test_short.rtrace");
  expectRefused(radiance("bench --preset quick --backend cpu --size 8x8 -o /proc"), 2, "/proc: cannot write there");
  expectRefused(radiance("accuracy --trace " + trace + " --frames 10 --size 8x8 --knobs steps -o /proc"), 2,
                "/proc: cannot write there");
  expectRefused(radiance("render --trace " + trace + " --frames 10 --size 8x8 -o /proc"), 2, "/proc: cannot write there");
  expectRefused(radiance("bench --preset quick --backend cpu --size 8x8 --write-reference /proc/x.hashes -o " + path("b")),
                2, "/proc/x.hashes: cannot write there");
  EXPECT_FALSE(fs::exists(dir_ / "b")) << "refused, yet the output folder was made";
  expectRefused(radiance("bench --preset quick --backend cpu --size 8x8 --write-reference " + dir_.string() + " -o " +
                         path("b")), 2, "is a folder");
  expectRefused(radiance("record --seed 1 --ticks 10 -o /proc/x.rtrace"), 2, "/proc/x.rtrace: cannot write there");
  expectRefused(radiance("record --seed 1 --ticks 10 -o " + dir_.string()), 2, "is a folder");
  expectRefused(radiance("report create --trace " + trace + " --frames 10 --size 8x8 -o /proc/x.rreport"), 2,
                "/proc/x.rreport: cannot write there");
}

// CLI11 would read -1 into an unsigned seed as 2^64 - 1 and clamp 10^20 to the same: two different inputs, one trace.
TEST_F(Cli, SeedsAreDecimalDigitsThatFit) {
  for (const char* seed : {"-1", "99999999999999999999", "0x10", "1e3", "+5", " 7"}) {
    const Outcome r = radiance(std::string("record --seed '") + seed + "' --ticks 10 -o " + path("s.rtrace"));
    EXPECT_EQ(r.status, 2) << seed << ": " << r.err;
    EXPECT_NE(r.err.find("is not a seed"), std::string::npos) << seed << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "s.rtrace")) << seed;
  }
  EXPECT_EQ(radiance("record --seed 18446744073709551615 --ticks 10 -o " + path("s.rtrace")).status, 0);
}

// A number outside its option's integer type is quoted as typed (CLI11 alone would saturate it to 2^63 - 1 and a
// message would quote that), in decimal and in hex, on either side; numbers in range still reach their own checks.
TEST_F(Cli, NumbersOutsideTheirTypeAreQuotedAsTyped) {
  const std::string trace = test::tracePath("test_short.rtrace");
  expectRefused(radiance("trace dump " + trace + " --tick 99999999999999999999"), 2,
                "--tick: 99999999999999999999 is out of range");
  for (const char* debris : {"10000000000000000000", "-9223372036854775809", "0x7fffffffffffffffff"}) {
    expectRefused(radiance(std::string("bench --debris ") + debris), 2, std::string("--debris: ") + debris + " is out of range");
  }
  expectRefused(radiance("bench --debris -1"), 2, "--debris must be a whole number, 0 or more, not -1");
  EXPECT_EQ(radiance("trace dump " + trace + " --tick +5").status, 0);
}

TEST_F(Cli, StepsOutsideTheirRangeAreRefused) {
  const std::string trace = test::tracePath("test_short.rtrace");
  for (const char* command : {"render", "validate"}) {
    for (const char* steps : {"0", "1025"}) {
      const Outcome r = radiance(std::string(command) + " --trace " + trace + " --frames 10 --size 16x9 --steps " + steps +
                                 " -o " + path("o"));
      EXPECT_EQ(r.status, 2) << command << " --steps " << steps << ": " << r.err;
      EXPECT_NE(r.err.find("not in range 1 to 1024"), std::string::npos) << r.err;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(Cli, RenderJsonNamesTheThreadCountThatRan) {
  const std::string trace = test::tracePath("test_short.rtrace");
  for (const char* threads : {"1", "3"}) {
    const Outcome r = radiance("render --trace " + trace + " --frames 10 --size 16x9 --no-exr --threads " +
                               std::string(threads) + " -o " + path("t"));
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(dir_ / "t" / "render.json"));
    EXPECT_EQ(j.at("backend").get<std::string>(),
              fmt::format("cpu reference (oneTBB, {} thread{})", threads, std::string(threads) == "1" ? "" : "s"));
  }
}

TEST_F(Cli, RenderNoExrWritesNoExrEvenWithDiagnostics) {
  const Outcome r = radiance("render --trace " + test::tracePath("test_short.rtrace") +
                             " --frames 10 --size 16x9 --no-exr --diagnostics -o " + path("d"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir_ / "d")) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"frame_000010.png", "frame_000010_depth.png", "frame_000010_material.png",
                                             "frame_000010_steps.png", "render.json"}));
}

// A folder where a later frame's file must go is refused before the first frame is rendered: nothing written.
TEST_F(Cli, RenderRefusesAFolderInPlaceOfAFrameFileBeforeRendering) {
  fs::create_directories(dir_ / "c" / "frame_000020.png");
  expectRefused(radiance("render --trace " + test::tracePath("test_short.rtrace") +
                         " --frames 10:20:10 --size 16x9 --no-exr -o " + path("c")),
                2, "frame_000020.png: is a folder, not a file name");
  EXPECT_FALSE(fs::exists(dir_ / "c" / "frame_000010.png"));
  EXPECT_FALSE(fs::exists(dir_ / "c" / "render.json"));
  fs::create_directories(dir_ / "j" / "render.json");  // nor where render.json goes
  expectRefused(radiance("render --trace " + test::tracePath("test_short.rtrace") +
                         " --frames 10 --size 16x9 --no-exr -o " + path("j")),
                2, "render.json: is a folder, not a file name");
  EXPECT_FALSE(fs::exists(dir_ / "j" / "frame_000010.png"));
}

// The same for the accuracy sweep's two files: refused before the sweep, not after it.
TEST_F(Cli, AccuracyRefusesAFolderInPlaceOfItsPageBeforeTheSweep) {
  fs::create_directories(dir_ / "a" / "accuracy.html");
  expectRefused(radiance("accuracy --trace " + test::tracePath("test_short.rtrace") +
                         " --frames 10 --size 16x9 --knobs mode --repeats 1 -o " + path("a")),
                2, "accuracy.html: is a folder, not a file name");
  EXPECT_FALSE(fs::exists(dir_ / "a" / "accuracy.json"));
}

// The CPU reference counts but does not time stages: its table shows "-" for the times, render.json null.
TEST_F(Cli, RenderProfilePrintsATableAndWritesItIntoRenderJson) {
  const Outcome r = radiance("render --trace " + test::tracePath("bench_1.rtrace") +
                             " --frames 1200 --size 16x9 --no-exr --profile -o " + path("p"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("not in-kernel timestamps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scene evals"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ball_light_1"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(dir_ / "p" / "render.json"));
  EXPECT_TRUE(j.at("profile").is_string());
  const auto& f = j.at("frames").at(0);
  double passes = 0.0;
  for (const char* pass : {"physics", "shapes", "render", "bloom_down", "blur_x", "blur_y", "composite"}) {
    EXPECT_GE(f.at("passes_ms").at(pass).get<double>(), 0.0) << pass;
    passes += f.at("passes_ms").at(pass).get<double>();
  }
  EXPECT_LE(passes, f.at("ms").get<double>() + 1e-6);
  const auto& stages = f.at("stages");
  ASSERT_EQ(stages.size(), 5u);  // one ball light
  std::uint64_t evals = 0;
  for (const auto& st : stages) {
    EXPECT_TRUE(st.at("ms").is_null());
    EXPECT_EQ(st.at("objects_tested").get<std::uint64_t>(), st.at("bricks").get<std::uint64_t>() +
              st.at("debris").get<std::uint64_t>() + st.at("balls").get<std::uint64_t>());
    evals += st.at("scene_evals").get<std::uint64_t>();
  }
  EXPECT_EQ(stages.at(0).at("stage").get<std::string>(), "primary");
  EXPECT_EQ(stages.at(4).at("stage").get<std::string>(), "halos");
  EXPECT_EQ(evals, f.at("scene_evals").get<std::uint64_t>());
  EXPECT_EQ(radiance("render --trace " + test::tracePath("bench_1.rtrace") + " --profile --profile-repeats 10 -o " +
                     path("q")).status, 2);
}

TEST_F(Cli, TheCpuRefusesFastMode) {
  const std::string trace = test::tracePath("test_short.rtrace");
  for (const std::string& command :
       {std::string("bench --backend cpu --mode fast --preset quick"), "render --backend cpu --mode fast --trace " + trace,
        "report create --backend cpu --mode fast --trace " + trace + " --size 8x8",
        "accuracy --backend cpu --mode fast --trace " + trace + " --size 8x8"}) {
    expectRefused(radiance(command + " -o " + path("b")), 2, "the CPU reference renders strict only");
    EXPECT_FALSE(fs::exists(dir_ / "b")) << command;
  }
  // The accuracy sweep's mode knob sets fast against strict: on the CPU it is refused when named.
  expectRefused(radiance("accuracy --backend cpu --knobs mode --trace " + trace + " -o " + path("b")), 2,
                "the mode knob needs --backend gpu");
  expectRefused(radiance("accuracy --knobs steps,steps --trace " + trace + " -o " + path("b")), 2, "named twice");
}

// A choice is a name in any case, and the command goes on with it spelled as its set spells it: the CPU's refusal
// of fast mode names "--mode fast" however it was written, and an upper-case strict CPU render renders.
TEST_F(Cli, ChoicesAreNamesInAnyCase) {
  const std::string trace = test::tracePath("test_short.rtrace");
  const Outcome refused = radiance("render --backend CPU --mode FAST --trace " + trace + " -o " + path("b"));
  expectRefused(refused, 2, "--mode fast: the CPU reference renders strict only");
  const Outcome rendered = radiance("render --backend Cpu --mode STRICT --effects ALL --trace " + trace +
                                    " --frames 10 --size 16x9 --no-exr -o " + path("r"));
  ASSERT_EQ(rendered.status, 0) << rendered.err;
  EXPECT_TRUE(fs::exists(dir_ / "r" / "frame_000010.png"));
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "r" / "render.json")).at("effects").get<std::string>(), "all");
  expectRefused(radiance("render --mode quick --trace " + trace + " -o " + path("b")), 2, "quick not in {strict,fast}");
  expectRefused(radiance("play --vsync sometimes"), 2, "sometimes not in {off,on,triple}");
}

TEST_F(Cli, RenderWithoutOutputWritesIntoRadianceResults) {
  const std::string cmd = "cd " + dir_.string() + " && " + test::radianceBinary() + " render --trace " +
                          test::tracePath("test_short.rtrace") + " --frames 10 --size 16x9 --no-exr >" + path("stdout") +
                          " 2>" + path("err");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir_ / "err");
  EXPECT_TRUE(fs::exists(dir_ / "radiance-results" / "render" / "render.json"));
  EXPECT_TRUE(fs::exists(dir_ / "radiance-results" / "render" / "frame_000010.png"));
  const std::string out = slurp(dir_ / "stdout");
  EXPECT_NE(out.find("wrote radiance-results/render/render.json"), std::string::npos) << out;
}

// ---- bench and score -----------------------------------------------------------------------------------------------

TEST_F(Cli, ScorePrintsTheSpecJson) {
  // One run at 64x64 with one ball: a sample scores its FPS. 30 is a high spike (P90 = 22, 30 > 1.4 * 10).
  write("t.csv", "time_s,fps,bricks,debris,balls\n0.1,10,0,0,1\n0.2,10,0,0,1\n0.3,30,0,0,1\n0.4,10,0,0,1\n0.5,10,0,0,1\n");
  const Outcome r = radiance("score --telemetry " + path("t.csv") + " --size 64x64 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("score").get<double>(), 10.0);
  EXPECT_EQ(j.at("samples").get<int>(), 5);
  EXPECT_EQ(j.at("cleaned_avg_fps").get<double>(), 10.0);
  EXPECT_EQ(j.at("outliers"), nlohmann::json::array({2}));
  // No gpu_ms column: no GPU times, so null rather than a measured-looking 0.
  EXPECT_TRUE(j.at("overall").at("gpu_ms_p50").is_null()) << j.at("overall");
  write("g.csv", "time_s,fps,gpu_ms,bricks,debris,balls\n0.1,10,12.5,0,0,1\n0.2,10,12.5,0,0,1\n");
  const Outcome g = radiance("score --telemetry " + path("g.csv") + " --size 64x64 --json");
  ASSERT_EQ(g.status, 0) << g.err;
  EXPECT_EQ(nlohmann::json::parse(g.out).at("overall").at("gpu_ms_p50").get<double>(), 12.5);
  // Only what the file tells: the size given, the runs counted; nothing of how it was measured (debris, steps, mode
  // and the workload are not in a telemetry CSV).
  EXPECT_EQ(j.at("settings"), nlohmann::json({{"preset", "re-scored from " + path("t.csv")}, {"width", 64}, {"height", 64}, {"runs", 1}}));
  EXPECT_TRUE(j.at("workload").is_null());
  // A benchmark preset's name gives its size: quick is 96x54, so 64x64's score times sqrt(96*54)/64.
  const Outcome quick = radiance("score --telemetry " + path("t.csv") + " --size quick --json");
  ASSERT_EQ(quick.status, 0) << quick.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(quick.out).at("score").get<double>(), 10.0 * std::sqrt(96.0 * 54.0) / 64.0);
}

// score's text says what bench's summary says of the numbers: four runs, each slower than the one before, warn of
// throttling; one sample in five an outlier (20 %) warns of too many.
TEST_F(Cli, ScoreTextCarriesTheWarnings) {
  std::string csv = "run,time_s,fps,bricks,debris,balls\n";
  for (int run = 1; run <= 4; ++run) {
    for (int i = 1; i <= 5; ++i) csv += fmt::format("{},{}.{},{},0,0,1\n", run, i / 10, i % 10, 100 - 10 * run);
  }
  write("falling.csv", csv);
  const Outcome falling = radiance("score --telemetry " + path("falling.csv") + " --size 64x64");
  ASSERT_EQ(falling.status, 0) << falling.err;
  EXPECT_NE(falling.out.find("WARNING: Performance fell run over run (stability 0.667)"), std::string::npos) << falling.out;
  EXPECT_EQ(falling.out.find("outliers, more than 10 %"), std::string::npos) << falling.out;
  write("t.csv", "time_s,fps,bricks,debris,balls\n0.1,10,0,0,1\n0.2,10,0,0,1\n0.3,30,0,0,1\n0.4,10,0,0,1\n0.5,10,0,0,1\n");
  const Outcome spiky = radiance("score --telemetry " + path("t.csv") + " --size 64x64");
  ASSERT_EQ(spiky.status, 0) << spiky.err;
  EXPECT_NE(spiky.out.find("WARNING: 1 of 5 samples (20.0 %) are outliers, more than 10 %"), std::string::npos) << spiky.out;
  EXPECT_EQ(spiky.out.find("run over run"), std::string::npos) << spiky.out;
}

TEST_F(Cli, ScoreRefusesMalformedTelemetryWithStatusTwo) {
  write("missing.csv", "time_s,fps,bricks,debris\n0.1,10,80,0\n");
  expectRefused(radiance("score --telemetry " + path("missing.csv") + " --size 854x480"), 2, "missing column(s) balls");
  write("word.csv", "time_s,fps,bricks,debris,balls\n0.1,fast,80,0,1\n");
  expectRefused(radiance("score --telemetry " + path("word.csv") + " --size 854x480"), 2, "line 2: fps must be");
  write("empty.csv", "");
  expectRefused(radiance("score --telemetry " + path("empty.csv") + " --size 854x480"), 2, "empty");
  expectRefused(radiance("score --telemetry " + path("nope.csv") + " --size 854x480"), 2, "cannot read");
  write("ok.csv", "time_s,fps,bricks,debris,balls\n0.1,10,80,0,1\n");
  expectRefused(radiance("score --telemetry " + path("ok.csv") + " --size 0x480"), 2, "outside");
  // --html is not written when the input is bad.
  EXPECT_EQ(radiance("score --telemetry " + path("word.csv") + " --size 854x480 --html " + path("r.html")).status, 2);
  EXPECT_FALSE(fs::exists(path("r.html")));
  // An empty --html is a file name that cannot be written, not "no report".
  expectRefused(radiance("score --telemetry " + path("ok.csv") + " --size 854x480 --html ''"), 2, "output file name is empty");
  expectRefused(radiance("score --telemetry " + path("ok.csv") + " --size 854x480 --html /proc/r.html"), 2,
                "/proc/r.html: cannot write there");
}

// A folder that an earlier render used keeps its frames (nothing is deleted), and the command says they are not this one's.
TEST_F(Cli, RenderNamesOlderFramesInItsOutputFolder) {
  const std::string trace = test::tracePath("test_short.rtrace");
  const std::string common = " --trace " + trace + " --size 8x8 --no-exr --backend cpu -o " + path("r");
  ASSERT_EQ(radiance("render --frames 10:30:10" + common).status, 0);
  EXPECT_EQ(radiance("render --frames 10:30:10" + common).err.find("earlier render"), std::string::npos)
      << "the same frames again are this render's";
  fs::create_directories(path("r/frame_folder"));  // a folder is no frame file
  const Outcome r = radiance("render --frames 20" + common);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("holds 2 frame files from an earlier render"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(path("r/frame_000010.png")));
}

TEST_F(Cli, BenchRefusesBadSettingsBeforeRendering) {
  expectRefused(radiance("bench --preset ultra -o " + path("b")), 2, "unknown preset");
  expectRefused(radiance("bench --runs 3 -o " + path("b")), 2, "--runs must be 1 or 4");
  expectRefused(radiance("bench --frame-step 4 -o " + path("b")), 2, "must divide 6");
  expectRefused(radiance("bench --size 5000x5000 -o " + path("b")), 2, "outside");
  expectRefused(radiance("bench --backend cpu --debris 3 -o " + path("b")), 2, "--debris must be");
  expectRefused(radiance("bench --backend cpu --traces " + path("none") + " -o " + path("b")), 2, "cannot open canonical trace");
  for (const char* option : {"--steps -2", "--debris -5", "--runs -1", "--frame-step -1", "--verify-frames -1",
                             "--debris 4294967296"}) {
    expectRefused(radiance(std::string("bench --backend cpu ") + option + " -o " + path("b")), 2, "must be a whole number");
  }
  // bench_2 under bench_1's name replays (it is a good trace) but is not the benchmark's bench_1.
  fs::create_directories(dir_ / "swapped");
  fs::copy_file(test::tracePath("bench_warmup.rtrace"), dir_ / "swapped" / "bench_warmup.rtrace");
  fs::copy_file(test::tracePath("bench_2.rtrace"), dir_ / "swapped" / "bench_1.rtrace");
  expectRefused(radiance("bench --preset quick --size 8x8 --backend cpu --traces " + path("swapped") + " -o " + path("b")),
                2, "is not the canonical bench_1");
  // A damaged reference list for a strict run's settings is refused before the run, not reported after it.
  fs::create_directories(dir_ / "damaged" / "reference");
  for (const char* name : {"bench_warmup.rtrace", "bench_1.rtrace"}) {
    fs::copy_file(test::tracePath(name), dir_ / "damaged" / name);
  }
  const std::string list = slurp(fs::path(test::tracesDir()) / "reference" / "strict_24x14_debris80_steps72.hashes");
  write("damaged/reference/strict_24x14_debris80_steps72.hashes", list.substr(0, list.size() / 2));
  expectRefused(radiance("bench --preset quick --size 24x14 --mode strict --backend cpu --traces " + path("damaged") +
                         " -o " + path("b")),
                2, "is damaged");
  EXPECT_FALSE(fs::exists(path("b"))) << "a refused run leaves no output folder";
}

// More strict frames asked for than the run renders: every one of them (400 at the quick preset), the last included.
TEST_F(Cli, BenchVerifiesEveryFrameWhenAskedForMoreThanItRenders) {
  const Outcome r = radiance("bench --backend cpu --preset quick --size 8x8 --verify-frames 100000 -o " + path("v"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Verification: verified (400 strict frames bit-identical to the CPU reference)"),
            std::string::npos) << r.out;
  EXPECT_NE(r.err.find("note: --verify-frames 100000 is more than a run renders: all 400 frames of each run are verified"),
            std::string::npos) << r.err;
  // The JSON records the frames verified, not the number asked for.
  std::string json;
  for (const auto& entry : fs::directory_iterator(path("v"))) {
    if (entry.path().extension() == ".json") json = slurp(entry.path());
  }
  EXPECT_EQ(nlohmann::json::parse(json)["settings"]["verify_frames_per_run"], 400);
}

// Two benchmarks started in the same second into one folder keep both results: the second to claim the name gets _2.
// The start time is the process's own, so the pair is run again (up to five times) until both started in one second.
TEST_F(Cli, BenchmarksOfTheSameSecondKeepTheirOwnFiles) {
  bool sameSecond = false;
  for (int attempt = 0; attempt < 5 && !sameSecond; ++attempt) {
    const fs::path dir = dir_ / fmt::format("same{}", attempt);
    const std::string bench = test::radianceBinary() + " bench --backend cpu --preset quick --size 8x8 -o " + dir.string();
    const std::string cmd = "sh -c '" + bench + " >" + path("a") + " 2>&1 & " + bench + " --debris 8 >" + path("b") +
                            " 2>&1; b=$?; wait $!; a=$?; exit $((a * 16 + b))'";
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw));
    ASSERT_EQ(WEXITSTATUS(raw), 0) << slurp(dir_ / "a") << slurp(dir_ / "b");
    std::set<std::string> stems, started;
    std::set<int> debris;
    for (const auto& entry : fs::directory_iterator(dir)) {
      stems.insert(entry.path().stem().string());
      if (entry.path().extension() != ".json") continue;
      const auto j = nlohmann::json::parse(slurp(entry.path()));
      debris.insert(j["settings"]["debris"].get<int>());
      started.insert(j["started"].get<std::string>());
    }
    EXPECT_EQ(stems.size(), 2u) << "two results of three files each";
    EXPECT_EQ(debris, (std::set<int>{8, 80})) << "both runs' JSON";
    sameSecond = started.size() == 1;
    if (sameSecond) {
      EXPECT_TRUE(stems.count(*stems.begin() + "_2")) << *stems.begin();
    }
  }
  EXPECT_TRUE(sameSecond) << "no attempt started both benchmarks in one second";
}

// --verify-frames 0 is a run without checks, as asked: it says so and exits 0.
TEST_F(Cli, BenchWithoutVerificationSaysSoAndSucceeds) {
  const Outcome r = radiance("bench --backend cpu --preset quick --size 8x8 --verify-frames 0 -o " + path("unverified"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Verification: not verified (--verify-frames 0: no strict frames were checked)"),
            std::string::npos) << r.out;
}

// A result set is one thing: where its HTML cannot be written (a file-size limit, as a full disk), the JSON and the
// CSV written before it are removed too, and the exit status is 3 (the environment).
TEST_F(Cli, BenchLeavesNoPartOfAResultThatCouldNotBeWrittenWhole) {
  fs::create_directories(dir_ / "limited");
  // dash's ulimit -f counts 512-byte blocks: 50 KB takes the JSON (4 KB) and CSV (18 KB), not the HTML (300 KB).
  const std::string cmd = "sh -c \"trap '' XFSZ; ulimit -f 100; exec " + test::radianceBinary() +
                          " bench --backend cpu --preset quick --size 8x8 -o " + path("limited") + "\" >" + path("out") +
                          " 2>" + path("err");
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 3) << slurp(dir_ / "err");
  EXPECT_NE(slurp(dir_ / "err").find(".html: write failed"), std::string::npos) << slurp(dir_ / "err");
  EXPECT_NE(slurp(dir_ / "out").find("Report: not written (the error follows)"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir_ / "limited")) << "a part of the result set was left behind";
}

TEST_F(Cli, AFailedRunRemovesOnlyTheEmptyFoldersItMade) {
  // bench makes its output folder before it reads the traces: a missing trace folder fails after that.
  const std::string missing = " --backend cpu --traces " + path("none");
  expectRefused(radiance("bench" + missing + " -o " + path("new/deeper/b")), 2, "cannot open canonical trace");
  EXPECT_FALSE(fs::exists(path("new"))) << "every folder the run made is gone";
  fs::create_directories(path("kept"));
  expectRefused(radiance("bench" + missing + " -o " + path("kept/b")), 2, "cannot open canonical trace");
  EXPECT_TRUE(fs::exists(path("kept"))) << "a folder that was there stays";
  EXPECT_FALSE(fs::exists(path("kept/b")));
  fs::create_directories(path("used"));
  std::FILE* f = std::fopen(path("used/mine.txt").c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  expectRefused(radiance("bench" + missing + " -o " + path("used")), 2, "cannot open canonical trace");
  EXPECT_TRUE(fs::exists(path("used/mine.txt")));
}

TEST_F(Cli, ValidateChecksItsJsonPathBeforeRendering) {
  const Outcome r = radiance("validate --trace " + test::tracePath("test_short.rtrace") + " --frames 100 --size 8x8 --json " +
                             path("no/such/v.json"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("PASS"), std::string::npos) << "refused before any frame was rendered";
}

}  // namespace
}  // namespace rad
