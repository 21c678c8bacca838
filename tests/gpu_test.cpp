// tests/gpu_test.cpp — the Vulkan back end on whatever device the machine has (lavapipe in CI): strict mode must equal
// the CPU reference bit for bit on every shipped trace, fast mode must stay within its bounds, the GPU physics kernel
// must match the CPU sim every tick, and the Vulkan validation layers must stay silent throughout.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <vector>

#include "render_gpu/vk_check.h"  // Vulkan, with the struct-initialisation idiom allowed

#include "render_cpu/render_cpu.h"
#include "render_gpu/render_gpu.h"
#include "test_paths.h"

namespace rad {
namespace {

class Gpu : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ::setenv("RADIANCE_VK_VALIDATION", "1", 1);
    auto r = render_gpu::makeGpuRenderer({});
    ASSERT_TRUE(r.ok()) << r.error().message;
    gpu_ = std::move(*r).release();
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(gpu_->validationMessages(), 0u) << "the Vulkan validation layers reported problems";
    delete gpu_;
    gpu_ = nullptr;
  }

  static std::vector<frame::Frame> render(frame::Renderer& r, const replay::Trace& t, std::vector<std::uint32_t> ticks,
                                           frame::RenderOptions o) {
    std::vector<frame::Frame> frames;
    const Status s = r.render(t, frame::FrameSet{std::move(ticks)}, o, [&](const frame::Frame& f) {
      frames.push_back(f);
      return success();
    });
    EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
    return frames;
  }

  static render_gpu::GpuRenderer* gpu_;
};
render_gpu::GpuRenderer* Gpu::gpu_ = nullptr;

frame::RenderOptions sized(std::uint32_t w, std::uint32_t h, frame::Accuracy a) {
  frame::RenderOptions o;
  o.width = w;
  o.height = h;
  o.accuracy = a;
  o.diagnostics = true;
  return o;
}

TEST_F(Gpu, StrictIsBitExactWithTheCpuOnEveryShippedTrace) {
  struct Case {
    const char* trace;
    std::uint32_t tick, w, h;
  };
  auto cpu = render_cpu::makeCpuRenderer();
  for (const Case& c : {Case{"bench_1.rtrace", 1200, 97, 41}, Case{"bench_2.rtrace", 2000, 97, 41},
                        Case{"bench_3.rtrace", 1700, 48, 27}, Case{"bench_4.rtrace", 2400, 48, 27},
                        Case{"bench_warmup.rtrace", 400, 33, 19}, Case{"test_short.rtrace", 250, 31, 17},
                        Case{"test_manual.rtrace", 450, 40, 22}, Case{"hard/twelve_balls.rtrace", 200, 48, 27},
                        Case{"hard/wall_hug.rtrace", 150, 29, 31}, Case{"hard/cap_churn.rtrace", 305, 40, 22}}) {
    SCOPED_TRACE(c.trace);
    const replay::Trace t = test::loadTrace(c.trace);
    const auto options = sized(c.w, c.h, frame::Accuracy::Strict);
    const auto reference = render(*cpu, t, {c.tick}, options);
    const auto frames = render(*gpu_, t, {c.tick}, options);
    ASSERT_EQ(reference.size(), 1u);
    ASSERT_EQ(frames.size(), 1u);
    const frame::FrameDiff d = frame::compareFrames(reference[0], frames[0]);
    EXPECT_TRUE(d.identical()) << d.hdrDifferingPixels << " pixels differ, max " << d.hdrMaxUlp << " ulp; "
                               << d.stepsDiffering << " differ in march steps";
    EXPECT_EQ(frame::hashHdr(reference[0]), frame::hashHdr(frames[0]));
    EXPECT_EQ(reference[0].evals, frames[0].evals);
    auto full = options;
    full.savings = 0u;  // --effects all
    const auto unsaved = render(*gpu_, t, {c.tick}, full);
    ASSERT_EQ(unsaved.size(), 1u);
    EXPECT_EQ(frame::hashHdr(unsaved[0]), frame::hashHdr(frames[0])) << "the savings changed the GPU's image";
  }
}

// ---- Hard cases ----------------------------------------------------------------------------------------------------
//
// Each case, on the CPU reference and on the Vulkan device (lavapipe in CI), must give an image with no NaN or
// infinity, marches within their budget, the same bits from both back ends in strict mode, and a sim state inside
// the arena. On lavapipe, cases with many debris use fewer shadow steps: its shader loops stop after 65535 iterations
// per pixel (see docs/ARCHITECTURE.md, rule 9), which a real GPU does not.

struct HardCase {
  const char* name;
  const char* trace;
  std::uint32_t tick, w, h;
  std::uint32_t steps = 72, shadowSteps = 160, lavapipeShadowSteps = 160;
};

const HardCase kHardCases[] = {
    {"GrazingRaysAlongFloorAndWalls", "bench_1.rtrace", 600, 80, 45},
    {"BallAgainstWallAndPaddle", "hard/wall_hug.rtrace", 101, 48, 27},
    {"BallsRidingTheWall", "hard/wall_hug.rtrace", 150, 29, 31},
    {"TwelveBallsFourLights", "hard/twelve_balls.rtrace", 250, 48, 27},
    {"CapChangedWhileDebrisFlies", "hard/cap_churn.rtrace", 305, 40, 22},
    {"EveryBrickGoneTwelveBallsDebrisManyDeepFullGlow", "hard/crowd.rtrace", 5000, 48, 27, 72, 160, 8},
    {"CrowdAtTheCornersFullGlow", "hard/crowd.rtrace", 4500, 32, 18, 72, 160, 8},
    {"OneMarchStep", "bench_1.rtrace", 900, 40, 24, 1},
    {"MarchSteps1024", "bench_1.rtrace", 900, 40, 24, 1024},
    {"OneShadowStep", "bench_1.rtrace", 900, 40, 24, 72, 1, 1},
    {"OnePixel", "bench_2.rtrace", 2000, 1, 1},
    {"TwoByTwo", "bench_2.rtrace", 2000, 2, 2},
    {"OneRow", "bench_2.rtrace", 2000, 211, 1},
    {"FourK", "bench_2.rtrace", 2000, 3840, 2160, 1, 1, 1},
};

bool insideArena(const sim::State& s, std::string* why) {
  for (const sim::Ball& b : s.balls) {
    if (b.state == sim::kBallInactive) continue;
    if (!(std::fabs(b.x) <= shade::ARENA_HALF_WIDTH && b.y <= shade::ARENA_CEILING_Y && b.y >= shade::ARENA_FLOOR_Y - 1.0f)) {
      *why = fmt::format("ball at ({}, {})", b.x, b.y);
      return false;
    }
  }
  for (const sim::Particle& p : s.debris) {
    if (!(std::fabs(p.pos.x) <= shade::ARENA_HALF_WIDTH && p.pos.y >= shade::ARENA_FLOOR_Y &&
          p.pos.y <= shade::ARENA_CEILING_Y && std::fabs(p.pos.z) <= shade::ARENA_HALF_DEPTH)) {
      *why = fmt::format("debris at ({}, {}, {})", p.pos.x, p.pos.y, p.pos.z);
      return false;
    }
  }
  return true;
}

class HardCases : public Gpu, public ::testing::WithParamInterface<HardCase> {};

TEST_P(HardCases, FiniteInBudgetInsideTheArenaAndCpuEqualsGpu) {
  const HardCase& c = GetParam();
#if RADIANCE_SANITIZED
  if (c.w * c.h > 1000000) GTEST_SKIP() << "the 4K case runs in the unsanitized build";
#endif
  const replay::Trace t = test::loadTrace(c.trace);
  auto state = replay::stateAt(t, c.tick);
  ASSERT_TRUE(state.ok());
  std::string why;
  EXPECT_TRUE(insideArena(*state, &why)) << why;
  const bool lavapipe = gpu_->device().driverName.find("llvmpipe") != std::string::npos;
  frame::RenderOptions o = sized(c.w, c.h, frame::Accuracy::Strict);
  o.steps = c.steps;
  o.shadowSteps = lavapipe ? c.lavapipeShadowSteps : c.shadowSteps;
  auto cpu = render_cpu::makeCpuRenderer();
  const auto reference = render(*cpu, t, {c.tick}, o);
  const auto frames = render(*gpu_, t, {c.tick}, o);
  ASSERT_EQ(reference.size(), 1u);
  ASSERT_EQ(frames.size(), 1u);
  for (const frame::Frame* f : {&reference[0], &frames[0]}) {
    for (float v : f->hdr) ASSERT_TRUE(std::isfinite(v)) << "non-finite HDR value";
    for (float d : f->depth) ASSERT_TRUE(std::isfinite(d)) << "non-finite depth";
  }
  const frame::FrameDiff d = frame::compareFrames(reference[0], frames[0]);
  EXPECT_EQ(d.stepsDiffering, 0u) << "the GPU's marches took other step counts than the CPU's";
  EXPECT_TRUE(d.identical()) << d.hdrDifferingPixels << " pixels differ, max " << d.hdrMaxUlp << " ulp; "
                             << d.stepsDiffering << " differ in march steps";
  // With every saving off (--effects all), the GPU must give the same bits again.
  o.savings = 0u;
  const auto full = render(*gpu_, t, {c.tick}, o);
  ASSERT_EQ(full.size(), 1u);
  EXPECT_EQ(frame::hashHdr(full[0]), frame::hashHdr(frames[0])) << "the savings changed the GPU's image";
  EXPECT_EQ(full[0].display, frames[0].display);
}

INSTANTIATE_TEST_SUITE_P(Gpu, HardCases, ::testing::ValuesIn(kHardCases),
                         [](const ::testing::TestParamInfo<HardCase>& param) { return std::string(param.param.name); });

TEST_F(Gpu, FastModeStaysWithinItsBounds) {
  const replay::Trace t = test::loadTrace("bench_2.rtrace");
  auto cpu = render_cpu::makeCpuRenderer();
  const auto reference = render(*cpu, t, {1500, 2000}, sized(64, 36, frame::Accuracy::Strict));
  const auto frames = render(*gpu_, t, {1500, 2000}, sized(64, 36, frame::Accuracy::Fast));
  ASSERT_EQ(frames.size(), 2u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const frame::FrameDiff d = frame::compareFrames(reference[i], frames[i]);
    EXPECT_EQ(d.nonFinite, 0u);
    EXPECT_LE(static_cast<double>(d.displayOverOneLevel), 0.01 * static_cast<double>(d.pixels));
    EXPECT_LE(d.displayMeanLevels, 0.5);
  }
}

TEST_F(Gpu, PhysicsKernelMatchesTheCpuSimEveryTick) {
  // test_manual toggles, clears and re-caps debris; cap_churn changes the cap while debris flies. Rendering every
  // tick (with two frames in flight) checks the GPU's debris against the CPU's after every single tick.
  for (const char* name : {"test_manual.rtrace", "hard/cap_churn.rtrace"}) {
    SCOPED_TRACE(name);
    const replay::Trace t = test::loadTrace(name);
    std::vector<std::uint32_t> everyTick;
    for (std::uint32_t tick = 0; tick <= t.meta.ticks; ++tick) everyTick.push_back(tick);
    frame::RenderOptions o = sized(2, 2, frame::Accuracy::Fast);
    o.images = false;
    const std::uint64_t before = gpu_->physicsTicksVerified();
    const auto frames = render(*gpu_, t, everyTick, o);
    EXPECT_EQ(frames.size(), everyTick.size());
    EXPECT_EQ(gpu_->physicsTicksVerified() - before, t.meta.ticks) << "every tick must be stepped and checked";
    // Sparse frames step many ticks per frame and are checked at each frame.
    const std::uint64_t sparse = gpu_->physicsTicksVerified();
    EXPECT_EQ(render(*gpu_, t, {0, t.meta.ticks / 3, t.meta.ticks}, sized(8, 8, frame::Accuracy::Strict)).size(), 3u);
    EXPECT_EQ(gpu_->physicsTicksVerified() - sparse, t.meta.ticks);
  }
}

TEST_F(Gpu, TimingOnlyFramesCarryCountsAndTimeButNoImages) {
  const replay::Trace t = test::loadTrace("bench_1.rtrace");
  frame::RenderOptions o = sized(16, 8, frame::Accuracy::Fast);
  o.images = false;
  const auto frames = render(*gpu_, t, {600, 1200}, o);
  ASSERT_EQ(frames.size(), 2u);
  for (const frame::Frame& f : frames) {
    EXPECT_TRUE(f.hdr.empty());
    EXPECT_TRUE(f.display.empty());
    EXPECT_GT(f.milliseconds, 0.0);
    EXPECT_GT(f.counts.bricks, 0u);
    EXPECT_GT(f.counts.debris, 0u);
  }
}

// The float controls the device list reports must be the driver's own answer: asked here independently, straight
// from Vulkan, for the device the renderer chose (matched by UUID).
TEST_F(Gpu, DeviceIsListedWithFloatControls) {
  auto devices = render_gpu::listDevices();
  ASSERT_TRUE(devices.ok());
  ASSERT_FALSE(devices->empty());
  const render_gpu::DeviceInfo& chosen = gpu_->device();
  EXPECT_FALSE(chosen.name.empty());
  ASSERT_EQ(chosen.uuid.size(), 32u);

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.apiVersion = VK_API_VERSION_1_2;
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  VkInstance instance = VK_NULL_HANDLE;
  ASSERT_EQ(vkCreateInstance(&ci, nullptr, &instance), VK_SUCCESS);
  std::uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance, &n, nullptr);
  std::vector<VkPhysicalDevice> physical(n);
  vkEnumeratePhysicalDevices(instance, &n, physical.data());
  bool found = false;
  for (VkPhysicalDevice p : physical) {
    VkPhysicalDeviceFloatControlsProperties fc{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FLOAT_CONTROLS_PROPERTIES};
    VkPhysicalDeviceIDProperties id{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ID_PROPERTIES};
    id.pNext = &fc;
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &id;
    vkGetPhysicalDeviceProperties2(p, &props);
    std::string uuid;
    for (std::uint8_t byte : id.deviceUUID) uuid += fmt::format("{:02x}", byte);
    if (uuid != chosen.uuid) continue;
    found = true;
    const bool known = props.properties.apiVersion >= VK_API_VERSION_1_2;
    ASSERT_EQ(chosen.floatControlsKnown, known);
    if (!known) continue;
    EXPECT_EQ(chosen.denormPreserveFloat32, fc.shaderDenormPreserveFloat32 == VK_TRUE);
    EXPECT_EQ(chosen.denormFlushToZeroFloat32, fc.shaderDenormFlushToZeroFloat32 == VK_TRUE);
    EXPECT_EQ(chosen.roundingModeRteFloat32, fc.shaderRoundingModeRTEFloat32 == VK_TRUE);
    EXPECT_EQ(chosen.signedZeroInfNanPreserveFloat32, fc.shaderSignedZeroInfNanPreserveFloat32 == VK_TRUE);
  }
  vkDestroyInstance(instance, nullptr);
  EXPECT_TRUE(found) << "the chosen device " << chosen.uuid << " is not among the instance's devices";
}

// Bad environments and bad requests: a clear message and the documented exit status, never a crash.
int radianceStatus(const std::string& env, const std::string& args, std::string* err) {
  const std::string errFile = "/tmp/radiance-gpu-test-" + std::to_string(::getpid()) + ".err";
  const std::string cmd = env + " " + test::radianceBinary() + " " + args + " >/dev/null 2>" + errFile;
  const int raw = std::system(cmd.c_str());
  std::ifstream in(errFile);
  err->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  std::remove(errFile.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(GpuCli, UnknownDeviceNoDeviceAndBadSizes) {
  const std::string trace = test::tracePath("test_short.rtrace");
  std::string err;
  EXPECT_EQ(radianceStatus("", "render --backend gpu --device no-such-gpu --trace " + trace + " --size 8x8 -o /tmp/rgx", &err), 2);
  EXPECT_NE(err.find("no Vulkan device matches 'no-such-gpu'"), std::string::npos) << err;
  EXPECT_EQ(radianceStatus("", "render --backend gpu --device 42 --trace " + trace + " --size 8x8 -o /tmp/rgx", &err), 2);
  EXPECT_NE(err.find("no Vulkan device 42"), std::string::npos) << err;
  for (const char* env : {"VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json"}) {
    EXPECT_EQ(radianceStatus(env, "devices", &err), 3) << err;
    EXPECT_NE(err.find("Vulkan"), std::string::npos) << err;
    EXPECT_EQ(radianceStatus(env, "validate --trace " + trace + " --size 8x8", &err), 3) << err;
  }
  EXPECT_EQ(radianceStatus("", "render --backend gpu --trace " + trace + " --size 0x8 -o /tmp/rgx", &err), 2);
  EXPECT_NE(err.find("size 0x8 is outside"), std::string::npos) << err;
  EXPECT_EQ(radianceStatus("", "render --backend gpu --trace " + trace + " --size 7680x4320 -o /tmp/rgx", &err), 2);
  EXPECT_NE(err.find("outside 1x1..3840x2160"), std::string::npos) << err;
}

}  // namespace
}  // namespace rad
