// tools/bench/bench.h — the benchmark (docs/RULES.md, "The benchmark"): telemetry, the score and its outlier rules, statistics, the run
// protocol over the Renderer interface, and the result files (JSON, CSV, self-contained HTML report).
//
//   Telemetry ........ one sample per 0.1 s of trace time; CSV in and out (`radiance score` re-scores any file)
//   Score ............ per-sample score, percentiles, the spike and burst rules, per-run and overall statistics
//   Presets .......... Default, "RTX 5090", Extreme, quick; every setting overridable
//   Protocol ......... warm-up, measured runs, frames in flight, self-verification against the CPU reference
//   Results .......... JSON, telemetry CSV and the HTML report
//   Accuracy ......... what accuracy costs: one knob at a time against a 1024-step strict reference
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "frame/frame.h"
#include "reference.h"  // the deterministic benchmark: strict frame hashes and the reference lists

namespace rad::bench {

// ---- Telemetry ---------------------------------------------------------------------------------------------------

inline constexpr std::uint32_t kTicksPerSample = 6;  // 0.1 s of trace time at 60 ticks per second
inline constexpr std::uint32_t kRunTicks = 2400;     // a measured run's canonical trace: 40 s (its golden hash fixes it)

struct Sample {
  std::uint32_t run = 1;      // measured run, 1-based
  double timeS = 0.0;         // trace time at the end of the sample's window
  double fps = 0.0;           // frames in the window / wall time from the previous window's last frame to its last
  double gpuMs = 0.0;         // mean device time per frame (GPU timestamps; the CPU back end's own render time)
  frame::PassTimes passMs{};  // mean time per frame of each pass (not in the telemetry CSV: zero when re-scored)
  std::uint32_t bricks = 0, debris = 0, balls = 0;
  std::uint32_t frames = 0;   // frames rendered in the window
};

// The CSV has a header naming at least time_s, fps, bricks, debris and balls; `run` and `gpu_ms` are optional and
// other columns are ignored. Rows without a `run` all belong to run 1. Bad input: exit status 2 with the line.
Result<std::vector<Sample>> parseTelemetryCsv(std::string_view text);
// Writes what parseTelemetryCsv reads back, plus each sample's outlier flags (0 = kept).
std::string formatTelemetryCsv(std::span<const Sample> samples, std::span<const std::uint8_t> flags);

// ---- Score -------------------------------------------------------------------------------------------------------

// Why a sample was flagged (bits; 0 = not an outlier).
enum OutlierFlag : std::uint8_t { kHighSpike = 1, kLowSpike = 2, kHighBurst = 4 };
std::string outlierReason(std::uint8_t flags);  // "high spike", "high burst of 3"... for tooltips

// Linear interpolation between closest ranks: position p·(n−1) in the sorted values. NaN for an empty set.
double percentile(std::vector<double> values, double p);
// The outlier rules of docs/RULES.md ("The benchmark") over one run's FPS samples in order; none flagged when n < 3.
std::vector<std::uint8_t> findOutliers(std::span<const double> fps);
// sqrt(W·H) · FPS · (1 + debris/320) · (1 + (balls−1)/4) · (1 + bricks/80) / 64
double sampleScore(const Sample& s, std::uint32_t width, std::uint32_t height);

struct Stats {
  std::uint32_t run = 0;         // 0 for the overall row
  std::size_t samples = 0, outliers = 0;
  double score = 0.0;            // mean score of the non-outlier samples
  double avgFps = 0.0, medianFps = 0.0, minFps = 0.0, maxFps = 0.0;  // all samples
  double cleanedAvgFps = 0.0, cleanedMinFps = 0.0, cleanedMaxFps = 0.0;  // non-outliers (NaN when none)
  double low1Fps = 0.0, low01Fps = 0.0;  // mean FPS of the slowest 1 % and 0.1 % of samples (at least one)
  double gpuMsP50 = 0.0, gpuMsP95 = 0.0, gpuMsP99 = 0.0;
  frame::PassTimes passMsP50{};  // per pass, the median of the samples' pass times
};

struct Scored {
  std::vector<std::uint8_t> flags;  // per sample, in the order given
  std::vector<Stats> runs;          // in order of first appearance
  Stats overall;
  double stability = 1.0;           // worst run's average FPS / best run's (1 with one run: see stabilityText)
  bool fallingRunOverRun = false;   // every run slower than the one before and the last ≥ 3 % below the first
  bool manyOutliers = false;        // more than 10 % of all samples flagged
};
// Groups the samples by run (each run's samples in the order given), flags outliers per run, and computes the score
// (the mean over every run's non-outlier samples) and the statistics.
Scored scoreSamples(std::span<const Sample> samples, std::uint32_t width, std::uint32_t height);

// ---- Presets -----------------------------------------------------------------------------------------------------

struct Settings {
  std::string preset;                 // the preset these settings started from
  std::uint32_t width = limits::kDefaultWidth, height = limits::kDefaultHeight;
  std::uint32_t debris = limits::kDefaultDebrisCap;  // debris cap the canonical traces are re-simulated with
  std::uint32_t steps = limits::kDefaultRaySteps;
  std::uint32_t frameStep = 1;        // render every k-th tick (k divides 6 or is 6)
  std::uint32_t runs = 1;             // 1 (single) or 4 (multi)
  std::uint32_t warmupTicks = limits::kBenchWarmupTicks;
  std::uint32_t verifyFrames = limits::kBenchVerifyFrames;  // strict frames per run checked against the CPU reference
  std::uint32_t verifyWidth = limits::kBenchVerifyWidth, verifyHeight = limits::kBenchVerifyHeight;
  frame::Accuracy accuracy = frame::Accuracy::Fast;
  // The workload scored: 0 = the full reference workload (every effect evaluated, comparable with every other
  // score); shade::SAVE_ALL (`--effects needed`) = the engine with its savings.
  std::uint32_t savings = 0;
  std::uint32_t framesPerRun() const { return kRunTicks / frameStep; }  // what a run renders, hence verifies at most
};
Result<Settings> presetSettings(std::string_view name); // any case; "RTX 5090" and "rtx5090" both name the 720p preset
// What of the workload the command line changed from the preset it names: "size", "debris", "steps", "frame step"
// (runs, verification and mode are the protocol's choices, not the preset's). A score is the preset's only without any.
std::vector<std::string> presetChanges(const Settings& s);
// "extreme", or "extreme (changed: size, debris)": how summaries and reports name the settings.
std::string presetLabel(const Settings& s);
Status checkSettings(const Settings& s);

// ---- Protocol ----------------------------------------------------------------------------------------------------

struct TraceInfo {
  std::string name;         // bench_1 ...
  std::uint64_t fileHash = 0;   // XXH3 of the file's bytes
  std::uint64_t finalHash = 0;  // state hash after the last tick (as recorded, and verified before the run)
  std::uint32_t ticks = 0;
};

// The final state hash each canonical trace (bench_warmup, bench_1..4) must end in; 0 for any other name. The same
// hashes are traces/golden.txt's (Bench.CanonicalHashesAreTheGoldenOnes keeps them equal). Scores are comparable only
// over these very traces, so the benchmark refuses a file under their names that ends elsewhere.
std::uint64_t canonicalFinalHash(std::string_view name);

struct Verification {
  std::uint32_t run = 0, tick = 0;
  std::uint64_t referenceHash = 0, testHash = 0;  // HDR hashes: CPU reference, back end under test
  bool identical() const { return referenceHash == testHash; }
};

struct Progress {
  std::string phase;  // "warm-up", "run 2/4", "verify run 2"
  std::uint32_t frame = 0, frames = 0;
  double fpsSoFar = 0.0;
};

struct Environment {
  std::string backend, device, driver, vulkanVersion;
  bool gpuClock = true;  // the frame times are GPU timestamps (frame::Renderer::timesOnGpu), else the CPU's clock
  std::string build, machine;
};

struct BenchResult {
  Settings settings;
  Environment environment;
  std::vector<TraceInfo> traces;
  std::vector<Sample> samples;
  std::vector<Verification> verifications;
  std::vector<FrameHash> frameHashes;  // strict mode: every measured frame (reference.h)
  ReferenceCheck reference;            // strict mode: those hashes against the shipped list for these settings
  Scored scored;
  bool complete = true;       // false when stopped early (Ctrl-C): what was measured is kept
  bool rescored = false;      // re-scored from a telemetry file: settings other than the size are unknown
  std::string started;        // local time, "2026-12-13 10:15:00"
  double wallSeconds = 0.0;
  bool verified() const;      // every verification identical and at least one ran; the reference list agrees
};

struct RunHooks {
  std::function<void(const Progress&)> progress;  // called after every frame
  const std::atomic<bool>* stop = nullptr;         // set (e.g. by SIGINT) to stop after the current frame
};

// Runs the protocol with `renderer` (the back end measured) and `reference` (the CPU reference for the verification).
// `onSample` (the play window's live sample score) sees every telemetry sample of a measured run as it completes,
// exactly as the result will hold it; it changes nothing measured.
Result<BenchResult> runBenchmark(const Settings& settings, const std::string& tracesDir, frame::Renderer& renderer,
                                 frame::Renderer& reference, const RunHooks& hooks,
                                 const std::function<void(const Sample&)>& onSample = {});

// ---- Results -----------------------------------------------------------------------------------------------------

std::string resultJson(const BenchResult& r);
// One HTML file with the charting library inlined: opens offline.
std::string reportHtml(const BenchResult& r);
// "benchmark_2026-12-13_101500" from the result's start time.
std::string resultBaseName(const BenchResult& r);
// The verification in one line, as the summary, the JSON and the report give it ("verified (2 strict frames
// bit-identical to the CPU reference)", "not verified (...)", "NOT verified: differs ... at run 1 tick 800").
std::string verificationText(const BenchResult& r);
// The stability as the summary and the report print it: "0.973", or "n/a (one run)" where there is nothing to compare.
std::string stabilityText(const Scored& s);
// What the numbers themselves warn of (run-over-run throttling, too many outliers), as the summary, `score`, the JSON
// and the report give it.
std::vector<std::string> scoreWarnings(const Scored& s);

// The canonical inputs re-simulated with another debris cap; 0 switches debris off from the first tick.
replay::Trace traceWithDebris(const replay::Trace& trace, std::uint32_t debris);

// ---- Accuracy ----------------------------------------------------------------------------------------------------

// A test frame against the reference. PSNR of the display image (8-bit, all channels); +inf when identical.
struct ImageError {
  double hdrMeanAbs = 0.0, hdrMaxAbs = 0.0;
  double displayMeanLevels = 0.0;
  int displayMaxLevels = 0;
  int displayP99Levels = 0;        // 99th percentile over the pixels of a pixel's worst channel (nearest rank)
  double shareOverOneLevel = 0.0;  // display pixels with a channel off by more than one level
  double psnr = 0.0;
  std::uint64_t nonFinite = 0;
};
ImageError imageError(const frame::Frame& reference, const frame::Frame& test);
// Whether a viewer could not see the error: 99 % of the pixels within one level (limits::kInvisibleShare/Levels).
bool invisible(const ImageError& e);

// ---- Interleaved timing (the accuracy sweep's clock discipline) ----

// How long to keep timing a knob's settings (defaults in base/limits.h, "The accuracy sweep's timing").
struct TimingPlan {
  std::uint32_t minRounds = limits::kAccuracyMinRounds;
  std::uint32_t maxRounds = limits::kAccuracyMaxRounds;
  double targetSpread = limits::kAccuracyTargetSpread;  // IQR / median
  double timeLimitS = limits::kAccuracyTimeLimitS;       // of timed rounds, per knob; checked after each round
};
Status checkTimingPlan(const TimingPlan& plan);

// One setting's timed rounds: every round's time and their quartiles (percentile(), linear between ranks).
struct TimeSpread {
  std::vector<double> ms;  // in the order measured
  double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0;
  double spread() const { return median > 0.0 ? (q3 - q1) / median : 0.0; }  // IQR / median
};
TimeSpread spreadOf(std::vector<double> ms);
// Two settings whose ranges (min to max over their rounds: the page's whiskers) overlap: neither was faster in every
// round than the other in every round, so neither may be called the faster. (The IQR decides how long to time; with
// three rounds on a busy machine it is too narrow to rank by.)
bool indistinguishable(const TimeSpread& a, const TimeSpread& b);
// Whether both have the rounds a spread is judged from (limits::kAccuracySpreadRounds).
bool spreadsMeasured(const TimeSpread& a, const TimeSpread& b);
// Why two indistinguishable times are: "within the spread", or "with too few rounds to tell apart" (fewer than
// limits::kAccuracySpreadRounds timed rounds, so no spread was measured).
std::string_view sameTimeWords(const TimeSpread& a, const TimeSpread& b);

enum class Pass { WarmUp, Timed };
// Renders setting `setting` once and returns its time in ms (ignored for a warm-up), or nullopt when stopped (Ctrl-C).
using TimePass = std::function<Result<std::optional<double>>(std::size_t setting, Pass pass)>;

struct Interleaved {
  std::vector<TimeSpread> settings;  // one per setting, in the order given
  std::uint32_t rounds = 0;          // complete rounds
  std::string stoppedBy;             // "spread", "time limit", "max rounds", "stopped"
  bool complete = true;              // false when stopped (Ctrl-C)
};
// Times `settings` settings: one untimed pass of each (0, 1, 2 ...), then timed rounds in the same order (0 1 2, 0 1 2
// ...) until the plan says stop; `nowSeconds` is the clock the time limit is read from (a fake one in the tests).
Result<Interleaved> timeInterleaved(std::size_t settings, const TimingPlan& plan, const TimePass& pass,
                                    const std::function<double()>& nowSeconds);

// ---- The sweep ----

struct AccuracyConfig {
  std::uint32_t width = 128, height = 72;
  std::vector<std::uint32_t> ticks;           // frames of the trace
  TimingPlan timing;
  std::vector<std::string> knobs;             // steps, shadow-steps, epsilon, mode, debris, effects
  frame::Accuracy baseMode = frame::Accuracy::Fast;  // every setting but the swept one stays at the default
};
std::vector<std::string> accuracyKnobs();

struct AccuracyPoint {
  std::string knob, label;
  double value = 0.0;                // the setting (what its knob's x axis is ordered by)
  bool costOnly = false;             // debris: a different scene, so no error is measured
  bool isDefault = false;            // the setting every other knob's sweep uses
  TimeSpread ms;                     // per round: the mean time per frame (GPU timestamps, or the CPU's render time)
  ImageError error;                  // mean over the frames (max for the maxima and the P99, min PSNR)
};

// How a knob's timing ended.
struct KnobTiming {
  std::string knob;
  std::uint32_t rounds = 0;
  std::string stoppedBy;
};

struct Picture {
  std::string title;
  std::uint32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

struct AccuracyReport {
  AccuracyConfig config;
  std::string traceName, backend, reference, started;
  std::string traceFile;  // the file read (the default bench_2 may come from the source tree's traces/)
  bool gpuClock = true;  // frame::Renderer::timesOnGpu of the back end measured
  std::vector<AccuracyPoint> points;
  std::vector<KnobTiming> timings;
  std::vector<Picture> pictures;     // the reference; the frontier's knee and its difference (x8); the next cheaper
  double referenceMs = 0.0;
  double wallSeconds = 0.0;
  bool complete = true;
};

Result<AccuracyReport> runAccuracySweep(const AccuracyConfig& config, const replay::Trace& trace,
                                        frame::Renderer& renderer, frame::Renderer& reference, const RunHooks& hooks);

// ---- What the page says (computed here, so that it is tested; the page's script only draws it) ----

struct KnobSummary {
  std::string knob;
  std::vector<std::size_t> order;            // indices into the report's points, ordered by setting (never by time)
  std::optional<std::size_t> defaultPoint;
  std::optional<std::size_t> cheapestInvisible;  // the fastest setting of the knob whose error cannot be seen
  std::string verdict;                       // one line in words
};
struct AccuracySummary {
  // Settings with an error against the reference (not debris, not effects) that no other such setting beats on
  // both error and time (median), by time ascending.
  std::vector<std::size_t> frontier;
  // The cheapest frontier setting whose error cannot be seen; where invisible settings (on the frontier or not)
  // cannot be told from it in time, the default among them, else the one of less work (fewer steps, a larger epsilon).
  std::optional<std::size_t> knee;
  std::optional<std::size_t> nextCheaper;  // the frontier setting just cheaper than the knee whose error shows
  std::vector<KnobSummary> knobs;          // in the order of the report's knobs
};
AccuracySummary summarizeAccuracy(const AccuracyReport& r);

std::string accuracyJson(const AccuracyReport& r);
// `pngBase64[i]` is pictures[i] encoded (the caller owns image encoding).
std::string accuracyHtml(const AccuracyReport& r, std::span<const std::string> pngBase64);

}  // namespace rad::bench
