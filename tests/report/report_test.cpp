// tests/report/report_test.cpp — bug reports (issue 14) through the library and the command line:
//   * the trimmed trace still verifies; a report survives encode/decode field for field
//   * every truncation, every flipped bit, foreign files, newer versions and nonsense behind valid checksums are
//     refused with exit status 2
//   * the classification: each verdict produced by a renderer that really differs (other steps), the right frames
//     named; a desync in the embedded trace stops the check with the tick
//   * the command line on a report whose recorded hashes were altered: exit 1 and exactly the altered frame named
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <xxhash.h>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "render_cpu/render_cpu.h"
#include "replay/replay.h"
#include "tools/images.h"
#include "tools/report/report.h"
#include "../fuzz/repair.h"  // the fuzzer's checksum repair: edits that pass the checksums

namespace rad {
namespace {

namespace fs = std::filesystem;

replay::Trace loadTrace(const std::string& name) {
  auto t = replay::readTraceFile(std::string(RADIANCE_TRACES_DIR) + "/" + name);
  EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error().message);
  return t.ok() ? std::move(t).value() : replay::Trace{};
}

// The CPU reference with other settings forced: a "GPU" that really draws something else.
class SkewedRenderer final : public frame::Renderer {
 public:
  explicit SkewedRenderer(frame::Renderer& inner, std::uint32_t steps) : inner_(inner), steps_(steps) {}
  std::string name() const override { return "skewed cpu"; }
  bool timesOnGpu() const override { return false; }
  Status renderFrames(frame::FrameSource& frames, const frame::RenderOptions& options, const frame::FrameSink& sink) override {
    frame::RenderOptions o = options;
    o.steps = steps_;
    return inner_.renderFrames(frames, o, sink);
  }

 private:
  frame::Renderer& inner_;
  std::uint32_t steps_;
};

report::CreateOptions smallOptions(std::vector<std::uint32_t> ticks, std::uint32_t w = 32, std::uint32_t h = 18) {
  report::CreateOptions o;
  o.frames.ticks = std::move(ticks);
  o.options.width = w;
  o.options.height = h;
  o.backend = "cpu";
  o.note = "test";
  o.traceName = "test_short.rtrace";
  o.build = {"0.1.0", "test", "", "Release", "test machine"};
  return o;
}

report::Report makeReport(const report::CreateOptions& o, bool withReference = false) {
  static const replay::Trace trace = loadTrace("test_short.rtrace");
  auto cpu = render_cpu::makeCpuRenderer();
  auto r = report::createReport(o, trace, *cpu, withReference ? cpu.get() : nullptr);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(r).value() : report::Report{};
}

void rechecksumHeader(std::vector<std::uint8_t>& b) {
  const std::uint64_t sum = XXH3_64bits(b.data(), 32);
  for (int i = 0; i < 8; ++i) b[32 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(sum >> (8 * i));
}

TEST(Report, TrimmedTraceVerifiesAndKeepsOnlyWhatPrecedesTheLastFrame) {
  replay::Trace t = loadTrace("bench_1.rtrace");
  ASSERT_EQ(t.keyframes.size(), 4u);
  t.events = {{100, replay::RenderSetting::Glow, 0.5f}, {1300, replay::RenderSetting::Steps, 64.0f}};
  const replay::Trace cut = report::trimTrace(t, 700);
  EXPECT_EQ(cut.meta.ticks, 700u);
  EXPECT_EQ(cut.inputs.size(), 700u);
  EXPECT_EQ(cut.hashes.size(), 700u);
  ASSERT_EQ(cut.keyframes.size(), 1u);
  EXPECT_EQ(cut.keyframes[0].tick, 600u);
  ASSERT_EQ(cut.events.size(), 1u);
  auto v = replay::verify(cut);
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->divergence);
  EXPECT_EQ(v->ticksChecked, 700u);
  EXPECT_EQ(v->keyframesChecked, 1u);
  EXPECT_EQ(v->finalHash, t.hashes[699].whole);
  // Survives its own container, and seeking through the kept keyframe gives the state of the full trace.
  auto back = replay::decodeTrace(replay::encodeTrace(cut), "cut");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(sim::hashState(*replay::stateAt(*back, 650)).whole, t.hashes[649].whole);
}

TEST(Report, RoundTripsFieldForField) {
  report::CreateOptions o = smallOptions({10, 30});
  o.backend = "gpu";  // a device block belongs to a GPU's report (the frames are still the CPU's)
  o.device = report::Device{"dev", "cpu", "drv", "info", "1.3", "0x1", "000102030405060708090a0b0c0d0eff", 1, 2, true, false, true, true, false};
  o.options.steps = 48;
  o.options.hitEpsilon = 0.0007f;
  const report::Report r = makeReport(o, /*withReference=*/true);
  ASSERT_EQ(r.frames.size(), 2u);
  ASSERT_TRUE(r.frames[0].reference);
  EXPECT_EQ(r.frames[0].reference->hdrDifferingPixels, 0u);  // the CPU against itself
  EXPECT_EQ(r.trace.meta.ticks, 30u);
  EXPECT_EQ(r.originalTicks, 300u);
  const std::vector<std::uint8_t> bytes = report::encodeReport(r);
  auto d = report::decodeReport(bytes, "rt");
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d->note, r.note);
  EXPECT_EQ(d->device, r.device);
  EXPECT_EQ(d->build, r.build);
  EXPECT_EQ(d->options.steps, 48u);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(d->options.hitEpsilon), std::bit_cast<std::uint32_t>(0.0007f));
  // Written as typed: the float's shortest decimal, not its double expansion (0.0007000000146217644).
  const std::string text(bytes.begin(), bytes.end());
  EXPECT_NE(text.find("\"hit_epsilon\":0.0007,"), std::string::npos);
  ASSERT_EQ(d->frames.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(d->frames[i].tick, r.frames[i].tick);
    EXPECT_EQ(d->frames[i].hdrHash, r.frames[i].hdrHash);
    EXPECT_EQ(d->frames[i].displayHash, r.frames[i].displayHash);
    EXPECT_EQ(d->frames[i].raysHash, r.frames[i].raysHash);
    EXPECT_EQ(d->frames[i].png, r.frames[i].png);
    EXPECT_EQ(d->frames[i].hdrTiles, r.frames[i].hdrTiles);
    EXPECT_EQ(d->frames[i].reference, r.frames[i].reference);
  }
  EXPECT_EQ(replay::encodeTrace(d->trace), replay::encodeTrace(r.trace));
  // The PNG holds the display bytes exactly.
  auto cpu = render_cpu::makeCpuRenderer();
  frame::FrameSet one{{30}};
  frame::RenderOptions ro = r.options;
  ASSERT_TRUE(cpu->render(r.trace, one, ro, [&](const frame::Frame& f) {
    auto pixels = report::decodePng(d->frames[1].png, f.width, f.height);
    EXPECT_TRUE(pixels.ok());
    if (pixels.ok()) {
      EXPECT_EQ(*pixels, f.display);
    }
    return success();
  }).ok());
}

TEST(Report, EveryTruncationAndEveryFlippedBitIsRefused) {
  const std::vector<std::uint8_t> bytes = report::encodeReport(makeReport(smallOptions({5, 20}, 16, 9)));
  ASSERT_TRUE(report::decodeReport(bytes, "ok").ok());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = report::decodeReport(std::span(bytes).first(n), "cut");
    ASSERT_FALSE(r.ok()) << "a report cut to " << n << " of " << bytes.size() << " bytes was accepted";
    ASSERT_EQ(r.error().exit, Exit::BadInput) << r.error().message;
  }
  std::vector<std::uint8_t> b = bytes;
  for (std::size_t bit = 0; bit < b.size() * 8; ++bit) {
    b[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    auto r = report::decodeReport(b, "flip");
    ASSERT_FALSE(r.ok()) << "bit " << bit << " flipped was accepted";
    ASSERT_EQ(r.error().exit, Exit::BadInput);
    b[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
  }
  fmt::print("{} bytes: {} truncations and {} flipped bits refused\n", bytes.size(), bytes.size(), bytes.size() * 8);
}

TEST(Report, ForeignFilesNewerVersionsAndNonsenseBehindValidChecksums) {
  auto message = [](std::span<const std::uint8_t> b) {
    auto r = report::decodeReport(b, "f");
    EXPECT_FALSE(r.ok());
    if (r.ok()) return std::string();
    EXPECT_EQ(r.error().exit, Exit::BadInput);
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
    return r.error().message;
  };
  const std::vector<std::uint8_t> trace = replay::encodeTrace(loadTrace("test_short.rtrace"));
  EXPECT_NE(message(trace).find("this is a trace"), std::string::npos);
  const std::string text = "hello, this is not a report at all; it is long enough to hold a header";
  EXPECT_NE(message({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}).find("not a Radiance bug report"),
            std::string::npos);
  EXPECT_NE(message({}).find("empty"), std::string::npos);

  const report::Report good = makeReport(smallOptions({5}, 16, 9));
  std::vector<std::uint8_t> b = report::encodeReport(good);
  b[12] = 2;  // version 2, checksum left stale: the version is read first
  EXPECT_NE(message(b).find("newer than this build reads"), std::string::npos);
  rechecksumHeader(b);
  EXPECT_NE(message(b).find("newer than this build reads"), std::string::npos);
  b = report::encodeReport(good);
  b[1] = 'r';
  EXPECT_NE(message(b).find("not a Radiance bug report"), std::string::npos);
  b = report::encodeReport(good);
  b[4] = '\n';  // CR LF -> LF in transfer, roughly
  EXPECT_NE(message(b).find("text mode"), std::string::npos);
  b = report::encodeReport(good);
  b.push_back(0);
  EXPECT_NE(message(b).find("unexpected bytes"), std::string::npos);

  // Checksums all valid, content wrong: the manifest's checks answer.
  auto refused = [&](report::Report r, const char* what) {
    const std::string m = message(report::encodeReport(r));
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  report::Report r = good;
  r.options.width = 0;
  refused(r, "'width' = 0");
  r = good;  // a device's UUID is what `radiance devices` prints: 32 lower-case hex digits, and nothing else
  r.backend = "gpu";  // a device block belongs to a GPU's report
  r.device = report::Device{};
  r.device->uuid = "0123456789abcdef0123456789abcdef";
  EXPECT_TRUE(report::decodeReport(report::encodeReport(r), "uuid").ok());
  for (const char* uuid : {"xyz", "", "0123456789ABCDEF0123456789ABCDEF", "0123456789abcdef0123456789abcde"}) {
    r.device->uuid = uuid;
    refused(r, "manifest field 'uuid' is not a device UUID (32 hex digits)");
  }
  r = good;
  r.frames[0].tick = 900;
  refused(r, "past the embedded trace");
  r = good;
  r.frames.push_back(good.frames[0]);
  refused(r, "not ascending");
  r = good;
  r.frames[0].png[20] ^= 0xff;  // inside IHDR: libpng's CRC refuses it
  refused(r, "frame at tick 5");
  r = good;
  r.backend = "abacus";
  refused(r, "unknown back end");
  r = good;
  r.options.steps = 100000;
  refused(r, "'steps'");
  // Swapped or edited images: each PNG must be the display image its display_hash names.
  r = good;
  r.frames[0].displayHash ^= 1;
  refused(r, "frame at tick 5: the image does not match its display_hash");
  // The reporter's own comparison with the reference must fit the frame's hashes: "0 pixels differ" with a reference
  // hash other than the frame's (the frame's hash edited, its comparison not) is an edited file.
  r = good;
  r.frames[0].reference = report::ReferenceComparison{};
  r.frames[0].reference->hdrHash = r.frames[0].hdrHash;
  r.frames[0].reference->displayHash = r.frames[0].displayHash;
  EXPECT_TRUE(report::decodeReport(report::encodeReport(r), "consistent").ok());
  r.frames[0].reference->hdrHash ^= 1;
  refused(r, "frame at tick 5 has a comparison with the reference that contradicts its hashes");
  r.frames[0].reference->hdrHash ^= 1;
  r.frames[0].reference->hdrDifferingPixels = 2;  // equal HDR hashes with pixels counted: the same NaN in both images
  EXPECT_TRUE(report::decodeReport(report::encodeReport(r), "non-finite").ok());
  r.frames[0].reference->displayDifferingPixels = 3;  // pixels differ, yet the display hashes are equal
  refused(r, "frame at tick 5 has a comparison with the reference that contradicts its hashes");
  // A device block exactly where a GPU rendered the frames.
  r = good;
  r.device = report::Device{"dev", "cpu", "drv", "info", "1.3", "0x1", "000102030405060708090a0b0c0d0eff", 1, 2, true, false, true, true, false};
  refused(r, "back end 'cpu' with a GPU device");
  r.device.reset();
  r.backend = "gpu";
  refused(r, "back end 'gpu' with no device");
  // The manifest's trace.ticks edited (one digit, checksums made true again): it must name the embedded trace.
  b = report::encodeReport(good);
  const std::string bytes(b.begin(), b.end());
  const std::size_t at = bytes.find("\"ticks\":5");
  ASSERT_NE(at, std::string::npos);
  b[at + 8] = '4';
  fuzz::repairChecksums(b, {40, 24, 32});
  EXPECT_NE(message(b).find("the manifest says the embedded trace holds 4 ticks, it holds 5"), std::string::npos)
      << message(b);
  // Another trace of as many ticks in the trace chunk's place (here: the manifest's final hash edited instead, which
  // reads the same): the frames were not rendered from it, and the file says so rather than blaming a device.
  b = report::encodeReport(good);
  const std::string withHash(b.begin(), b.end());
  const std::size_t h = withHash.find("\"final_hash\":\"0x");
  ASSERT_NE(h, std::string::npos);
  b[h + 16] = b[h + 16] == '0' ? '1' : '0';
  fuzz::repairChecksums(b, {40, 24, 32});
  EXPECT_NE(message(b).find("is not the trace the frames were rendered from"), std::string::npos) << message(b);
}

TEST(Report, ClassifiesEveryFrameAndNamesTheOnesThatDiffer) {
  auto cpu = render_cpu::makeCpuRenderer();
  SkewedRenderer skewed(*cpu, 24);
  const report::Report good = makeReport(smallOptions({10, 30, 50}));
  auto verdicts = [&](const report::Report& r, frame::Renderer& gpu, std::optional<frame::Accuracy> mode = std::nullopt) {
    report::CheckOptions o;
    o.mode = mode;
    auto c = report::checkReport(r, gpu, std::nullopt, *cpu, o);
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
    std::vector<report::Verdict> v;
    if (c.ok()) {
      EXPECT_FALSE(c->desync);
      for (const auto& f : c->frames) v.push_back(f.verdict);
    }
    return v;
  };
  using V = report::Verdict;
  EXPECT_EQ(verdicts(good, *cpu), (std::vector{V::AllAgree, V::AllAgree, V::AllAgree}));
  EXPECT_EQ(verdicts(good, skewed), (std::vector{V::LocalDiffers, V::LocalDiffers, V::LocalDiffers}));

  // The reporter's hashes and image of tick 30 made with another setting (24 steps): only tick 30 is named.
  report::Report altered = good;
  {
    frame::FrameSet one{{30}};
    frame::RenderOptions ro = good.options;
    ro.steps = 24;
    ASSERT_TRUE(cpu->render(good.trace, one, ro, [&](const frame::Frame& f) {
      altered.frames[1].hdrHash = frame::hashHdr(f);
      altered.frames[1].displayHash = frame::hashDisplay(f);
      altered.frames[1].raysHash = report::hashRays(f);
      altered.frames[1].hdrTiles = report::hdrTileHashes(f);
      auto png = images::encodePng(f.width, f.height, 3, f.display);
      EXPECT_TRUE(png.ok());
      if (png.ok()) altered.frames[1].png = *png;
      return success();
    }).ok());
  }
  ASSERT_NE(altered.frames[1].hdrHash, good.frames[1].hdrHash);
  EXPECT_EQ(verdicts(altered, *cpu), (std::vector{V::AllAgree, V::ReporterDiffers, V::AllAgree}));
  EXPECT_EQ(verdicts(altered, skewed), (std::vector{V::LocalDiffers, V::BothGpusDiffer, V::LocalDiffers}));
  {
    SkewedRenderer other(*cpu, 40);
    EXPECT_EQ(verdicts(altered, other), (std::vector{V::LocalDiffers, V::AllDiffer, V::LocalDiffers}));
  }
  {
    report::CheckOptions o;
    auto c = report::checkReport(altered, *cpu, std::nullopt, *cpu, o);
    ASSERT_TRUE(c.ok());
    EXPECT_TRUE(c->frames[1].reporterRaysDiffer);  // fewer steps: the march itself parts
    EXPECT_GT(c->frames[1].reporterVsReferenceTiles, 0u);
    EXPECT_FALSE(c->frames[0].reporterRaysDiffer);
    EXPECT_FALSE(c->reproduced());
  }
  // A hash altered by one bit is a difference too, the primary rays' as much as the images'.
  report::Report flipped = good;
  flipped.frames[2].displayHash ^= 1;
  EXPECT_EQ(verdicts(flipped, *cpu), (std::vector{V::AllAgree, V::AllAgree, V::ReporterDiffers}));
  flipped = good;
  flipped.frames[0].raysHash ^= 1;
  EXPECT_EQ(verdicts(flipped, *cpu), (std::vector{V::ReporterDiffers, V::AllAgree, V::AllAgree}));
  // A fast report is checked by comparing the GPUs alone (the strict reference is not expected to match); here the
  // "reporter's" fast frames are the CPU's, which a fast render on the CPU repeats.
  report::Report fastGood = good, fastAltered = altered;
  fastGood.options.accuracy = fastAltered.options.accuracy = frame::Accuracy::Fast;
  EXPECT_EQ(verdicts(fastGood, *cpu), (std::vector{V::GpusAgree, V::GpusAgree, V::GpusAgree}));
  EXPECT_EQ(verdicts(fastAltered, *cpu), (std::vector{V::GpusAgree, V::GpusDiffer, V::GpusAgree}));
  // A strict report's frames compared with fast ones would all differ: refused.
  report::CheckOptions fast;
  fast.mode = frame::Accuracy::Fast;
  auto refused = report::checkReport(good, *cpu, std::nullopt, *cpu, fast);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().exit, Exit::BadInput);
  EXPECT_NE(refused.error().message.find("frames are strict"), std::string::npos) << refused.error().message;
}

TEST(Report, ADesyncInTheEmbeddedTraceStopsTheCheckAtItsTick) {
  auto cpu = render_cpu::makeCpuRenderer();
  report::Report r = makeReport(smallOptions({10, 30}));
  r.trace.hashes[19].parts[2] ^= 1;  // the balls' hash after tick 20
  r.trace.hashes[19].whole ^= 1;
  auto d = report::decodeReport(report::encodeReport(r), "desync");
  ASSERT_TRUE(d.ok()) << d.error().message;  // well formed: only replaying finds it
  auto c = report::checkReport(*d, *cpu, std::nullopt, *cpu, {});
  ASSERT_TRUE(c.ok());
  ASSERT_TRUE(c->desync);
  EXPECT_EQ(c->desync->tick, 20u);
  EXPECT_NE(replay::describe(*c->desync).find("balls"), std::string::npos) << replay::describe(*c->desync);
  EXPECT_TRUE(c->frames.empty());
  EXPECT_FALSE(c->reproduced());
}

// The reporter is told at once: a trace that desyncs here would stop every receiver's check at the same tick.
TEST(Report, CreateRefusesATraceThatDoesNotReplayAsRecorded) {
  replay::Trace trace = loadTrace("test_short.rtrace");
  trace.hashes[19].parts[2] ^= 1;  // the balls' hash after tick 20
  trace.hashes[19].whole ^= 1;
  auto cpu = render_cpu::makeCpuRenderer();
  auto r = report::createReport(smallOptions({10, 30}), trace, *cpu, nullptr);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().exit, Exit::CheckFailed);
  EXPECT_NE(r.error().message.find("tick 20"), std::string::npos) << r.error().message;
  // Cut before the desync, the same trace makes a report as before.
  EXPECT_TRUE(report::createReport(smallOptions({10, 19}), trace, *cpu, nullptr).ok());
}

// ---- the command line (the local GPU is the default Vulkan device: lavapipe in CI) --------------------------------

struct Outcome {
  int status;
  std::string out, err;
};

class ReportCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / fmt::format("radiance-report-{}-{}", ::getpid(),
                                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  Outcome radiance(const std::string& args) {
    const std::string cmd = std::string(RADIANCE_BINARY) + " " + args + " >" + (dir_ / "out").string() + " 2>" +
                            (dir_ / "err").string();
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(dir_ / "out"), slurp(dir_ / "err")};
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(ReportCli, AlteredRecordedHashesAreToldApartFrameByFrame) {
  // Made on the CPU reference (strict), so that the local GPU in strict mode must reproduce it exactly.
  report::Report r = makeReport(smallOptions({10, 30, 50}, 64, 36));
  ASSERT_TRUE(report::writeReportFile(path("good.rreport"), r).ok());
  Outcome good = radiance("report check " + path("good.rreport"));
  if (good.status == 3) GTEST_SKIP() << "no Vulkan device: " << good.err;
  ASSERT_EQ(good.status, 0) << good.out << good.err;
  EXPECT_NE(good.out.find("REPRODUCED exactly (3 frames)"), std::string::npos) << good.out;

  // The HDR hash alone, or a tile's alone, is a file that contradicts itself: refused as damaged.
  report::Report hashOnly = r;
  hashOnly.frames[1].hdrHash ^= 0x10;
  ASSERT_TRUE(report::writeReportFile(path("hash_only.rreport"), hashOnly).ok());
  const Outcome inconsistent = radiance("report check " + path("hash_only.rreport"));
  EXPECT_EQ(inconsistent.status, 2) << inconsistent.out << inconsistent.err;
  EXPECT_NE(inconsistent.err.find("frame at tick 30 has an HDR hash and tile hashes that disagree"), std::string::npos)
      << inconsistent.err;
  report::Report tileOnly = r;
  tileOnly.frames[2].hdrTiles[0] ^= 0x10;
  ASSERT_TRUE(report::writeReportFile(path("tile_only.rreport"), tileOnly).ok());
  const Outcome tile = radiance("report check " + path("tile_only.rreport"));
  EXPECT_EQ(tile.status, 2) << tile.out << tile.err;
  EXPECT_NE(tile.err.find("frame at tick 50 has an HDR hash and tile hashes that disagree"), std::string::npos) << tile.err;

  // Both, as a reporter whose HDR really differed in one tile would have written them.
  r.frames[1].hdrHash ^= 0x10;  // tick 30
  r.frames[1].hdrTiles[3] ^= 0x10;
  ASSERT_TRUE(report::writeReportFile(path("altered.rreport"), r).ok());
  const Outcome bad = radiance("report check " + path("altered.rreport"));
  EXPECT_EQ(bad.status, 1) << bad.out << bad.err;
  EXPECT_NE(bad.out.find("tick    10: all agree"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("tick    30: reporter differs from the reference"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("tick    50: all agree"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("DIFFERS (1 of 3 frames)"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("HDR differs in 1 of "), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace rad
