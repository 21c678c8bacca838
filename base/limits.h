// base/limits.h — the one home of Radiance's defaults and limits. Every command line, help text, the benchmark,
// the accuracy sweep, the trace reader and the play window take their numbers from here; docs/RULES.md explains them.
// The shading code (shade/) carries the same budgets for the GPU as GLSL constants; frame/frame.h checks that the two
// agree at compile time.
#pragma once
#include <cstdint>

namespace rad::limits {

// ---- Ray marching ------------------------------------------------------------------------------------------------
inline constexpr std::uint32_t kDefaultRaySteps = 72;   // primary-ray budget
inline constexpr std::uint32_t kMinRaySteps = 1;
inline constexpr std::uint32_t kMaxRaySteps = 1024;
inline constexpr std::uint32_t kRayStepsKeyStep = 8;    // the play window's [ and ]
inline constexpr std::uint32_t kMaxShadowSteps = 160;   // soft-shadow budget, also the default
inline constexpr float kHitEpsilon = 0.001f;            // a primary ray hits below this scene distance
inline constexpr float kMinHitEpsilon = 1.0e-6f;        // what --hit-epsilon accepts
inline constexpr float kMaxHitEpsilon = 0.1f;
inline constexpr std::uint32_t kReferenceRaySteps = 1024;  // the accuracy sweep's reference

// ---- The accuracy sweep's timing (radiance accuracy) --------------------------------------------------------------
// Settings are timed in interleaved rounds (every setting of a knob once per round, ABC ABC ...) so that a machine
// that drifts (clocks, a neighbour's load) drifts for every setting alike. At least kAccuracyMinRounds rounds; then
// more until every setting's interquartile range is at most kAccuracyTargetSpread of its median, or
// kAccuracyTimeLimitS seconds of rounds have passed for the knob, or kAccuracyMaxRounds rounds ran.
inline constexpr std::uint32_t kAccuracyMinRounds = 3;
inline constexpr std::uint32_t kAccuracyMaxRounds = 20;
inline constexpr std::uint32_t kAccuracyRoundsLimit = 100;  // what --max-repeats accepts
inline constexpr double kAccuracyTargetSpread = 0.05;     // IQR / median
inline constexpr std::uint32_t kAccuracySpreadRounds = 3;  // the spread is judged from this many rounds on
inline constexpr double kAccuracyTimeLimitS = 30.0;       // per knob: the default sweep takes minutes on lavapipe
inline constexpr double kAccuracyMaxTimeLimitS = 86400.0;
// An error a viewer cannot see: 99 % of the pixels within one 8-bit level of the reference in every frame (an
// off-by-one is a rounding difference).
inline constexpr double kInvisibleShare = 0.99;
inline constexpr int kInvisibleLevels = 1;

// ---- Frame sizes -------------------------------------------------------------------------------------------------
inline constexpr std::uint32_t kDefaultWidth = 854;  // 480p
inline constexpr std::uint32_t kDefaultHeight = 480;
inline constexpr std::uint32_t kMaxWidth = 3840;     // 4K
inline constexpr std::uint32_t kMaxHeight = 2160;

// ---- The CPU reference's threads (`--threads`; 0: every core) ----------------------------------------------------
// Beyond the largest machines' core counts more threads only oversubscribe: a bigger number is a typo.
inline constexpr std::uint32_t kMaxCpuThreads = 1024;

// ---- Validation (`radiance validate`) -----------------------------------------------------------------------------
// Strict frames must equal the CPU reference bit for bit; fast frames pass within this tolerance.
inline constexpr double kFastMaxShareOverOneLevel = 0.01;  // of the pixels, more than one display level off
inline constexpr double kFastMaxMeanLevels = 0.5;          // mean display error, in 8-bit levels

// ---- The benchmark's protocol (`radiance bench`) -----------------------------------------------------------------
inline constexpr std::uint32_t kBenchWarmupTicks = 60;     // the warm-up renders the first second of bench_warmup
inline constexpr std::uint32_t kBenchVerifyFrames = 2;     // strict frames per run checked against the CPU reference
inline constexpr std::uint32_t kBenchVerifyWidth = 256;    // at most this size (the run's own if smaller)
inline constexpr std::uint32_t kBenchVerifyHeight = 144;

// ---- The play window --------------------------------------------------------------------------------------------
inline constexpr std::uint32_t kMaxCatchUpTicks = 4;  // ticks one presented frame may step; a longer stall is dropped

// ---- Telemetry (`radiance score`) ----------------------------------------------------------------------------------
inline constexpr double kMaxTelemetryFps = 1.0e9;  // far above any frame rate; keeps every score sum finite

// ---- Debris ------------------------------------------------------------------------------------------------------
inline constexpr std::uint32_t kDefaultDebrisCap = 80;
inline constexpr std::uint32_t kMinDebrisCap = 8;
inline constexpr std::uint32_t kMaxDebrisCap = 8192;
inline constexpr std::uint32_t kDebrisCapStep = 32;  // N / M in the play window, and the sim's cap buttons
inline constexpr std::uint32_t kDebrisPresets[] = {0, 80, 320, 640};
// A debris setting a user may give (bench --debris, play --debris): 0 for none, or a cap.
constexpr bool isDebrisSetting(std::uint32_t n) { return n == 0 || (n >= kMinDebrisCap && n <= kMaxDebrisCap); }

// ---- Render settings a trace carries -----------------------------------------------------------------------------
inline constexpr float kDefaultBrightness = 1.0f;
inline constexpr float kDefaultGlow = 1.0f;
inline constexpr float kSettingKeyStep = 0.1f;  // brightness and glow per key press
inline constexpr float kMaxBrightness = 10.0f;
inline constexpr float kMaxGlow = 10.0f;

// ---- Profiles (`render --profile`) -------------------------------------------------------------------------------
inline constexpr std::uint32_t kProfileRepeats = 3;     // renders per truncated kernel: the fastest counts
inline constexpr std::uint32_t kMaxProfileRepeats = 9;

// ---- The GPU render kernel's workgroup (`--workgroup WxH`) ------------------------------------------------------
// A tuning knob for occupancy: every shape renders the same bits (each invocation shades one pixel on its own).
// 8x8 is the guide's tile. Sides are powers of two up to 64, at least 8 invocations, at most 1024 (and at most what
// the device allows); the render kernel's bands stay whole workgroups.
inline constexpr std::uint32_t kDefaultWorkgroupWidth = 8;
inline constexpr std::uint32_t kDefaultWorkgroupHeight = 8;
inline constexpr std::uint32_t kMaxWorkgroupSide = 64;
inline constexpr std::uint32_t kMinWorkgroupInvocations = 8;
inline constexpr std::uint32_t kMaxWorkgroupInvocations = 1024;

// ---- Time --------------------------------------------------------------------------------------------------------
inline constexpr int kTicksPerSecond = 60;
inline constexpr std::uint32_t kDefaultKeyframeInterval = 600;  // 10 s of game time
inline constexpr std::uint32_t kMaxTicks = 60u * 60u * 60u * 4u;  // 4 hours: anything longer is not a trace we made

// ---- Bug reports from the play window (F12, Mission Control's "Save bug report") ----------------------------------
// The current tick and the frames one second apart before it: the last 3 s of play, four frames rendered at the play
// size (tools/play/report_window.cpp). At 480p the four PNGs take about 0.5 MB; the trace grows with the session
// (about 80 KB a minute of play), since a report keeps every tick up to its last frame.
inline constexpr std::uint32_t kWindowReportFrames = 4;
inline constexpr std::uint32_t kWindowReportSpacingTicks = 60;

}  // namespace rad::limits
