// frame/frame.h — the one narrow interface both renderers implement: render this sequence of sim states with these
// settings. The benchmark, validation, accuracy, the play window and bug reports sit on it and never ask which back
// end runs. Public interface of `radiance_frame`, the component between replay (traces) and the back ends.
//
//   Options .......... size, march budgets, accuracy mode, threads, diagnostics
//   Frames ........... which ticks to render (`A:B[:STEP]`), sizes and presets
//   Frame ............ what a renderer hands back: HDR and display images, diagnostics, counts, timing
//   Profile .......... time per pass; with RenderOptions::profile, time and counted work per render stage
//   Frame sources .... the states to render, one per frame: a trace walk, or a live game (the play window)
//   Renderer ......... the interface
//   Scene packing .... sim state -> the std430 scene both back ends read (shared, so both see the same bytes)
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/limits.h"
#include "replay/replay.h"
#include "shade/contract.h"

namespace rad::frame {

using replay::RenderSettings;
using replay::Trace;

// ---- Options -----------------------------------------------------------------------------------------------------

enum class Accuracy { Strict, Fast };
std::string_view accuracyName(Accuracy a);
std::vector<std::string> accuracyNames();  // every mode's name, as `--mode` offers them: strict, fast

// `--effects`: "needed" = every saving (shade::SAVE_ALL), "all" = none (the full reference workload), and back.
inline constexpr std::uint32_t kNoSavings = 0u;  // --effects all
std::uint32_t savingsOf(std::string_view effects);
std::uint32_t savingsFor(bool fullWorkload);  // kNoSavings for the full workload, else shade::SAVE_ALL
std::string_view effectsName(std::uint32_t savings);
std::vector<std::string> effectsNames();  // needed, all

inline constexpr std::uint32_t kMaxWidth = limits::kMaxWidth;
inline constexpr std::uint32_t kMaxHeight = limits::kMaxHeight;
static_assert(limits::kMaxRaySteps == shade::MAX_RAY_STEPS && limits::kMaxShadowSteps == shade::MAX_SHADOW_STEPS &&
              limits::kMaxDebrisCap == shade::MAX_DEBRIS, "base/limits.h and shade/contract.h must agree");

// The one settings struct every front end fills (render, validate, bench, accuracy, the play window, bug reports).
struct RenderOptions {
  std::uint32_t width = limits::kDefaultWidth;
  std::uint32_t height = limits::kDefaultHeight;
  std::optional<std::uint32_t> steps;  // primary-ray budget; default: the trace's setting at each frame
  std::uint32_t shadowSteps = limits::kMaxShadowSteps;
  float hitEpsilon = limits::kHitEpsilon;
  Accuracy accuracy = Accuracy::Strict;
  unsigned threads = 0;  // CPU back end: 0 = every core
  bool diagnostics = false;
  bool images = true;  // false: timing and counts only (the benchmark); a GPU then reads nothing back
  bool displayOnly = false;  // with images: only the display image (a window); hdr, diagnostics and counts stay empty
  // Work the renderer may skip because it cannot change a bit of the frame (shade::SAVE_*): every saving by default;
  // 0 (`--effects all`) evaluates every object at every step and runs every pass: the full reference workload.
  std::uint32_t savings = shade::SAVE_ALL;
  // `render --profile`: each frame also gets a Profile. The GPU renders the frame's render kernel again, truncated
  // after each stage `profileRepeats` times, and once counting its work (the frame's own images and times stay those
  // of its real render).
  bool profile = false;
  std::uint32_t profileRepeats = limits::kProfileRepeats;
};
Status checkOptions(const RenderOptions& options);

// ---- Frames ------------------------------------------------------------------------------------------------------

struct FrameSet {
  std::vector<std::uint32_t> ticks;  // ascending; tick t renders the state after t ticks
};
// "A:B[:STEP]" (inclusive) or a single tick "A"; every tick must lie within 0..lastTick.
Result<FrameSet> parseFrames(std::string_view spec, std::uint32_t lastTick);

struct Size {
  std::uint32_t width, height;
};
// "WxH" or a preset: 480p, 720p, 1080p, 2.5k, 4k.
Result<Size> parseSize(std::string_view spec);

// ---- Frame -------------------------------------------------------------------------------------------------------

struct SceneCounts {
  std::uint32_t bricks = 0, balls = 0, debris = 0, lights = 0;
};

// ---- Profile -----------------------------------------------------------------------------------------------------

// The passes of a frame, in the order they run. The GPU times each one's dispatches with timestamps (physics: the
// frame's ticks, with the spawned particles' uploads; shapes: with the particles' copy for the physics check); the
// CPU reference times its own passes (render: the shading pass; composite: with the display conversion).
enum class Pass { Physics, Shapes, Render, BloomDown, BlurX, BlurY, Composite };
inline constexpr std::size_t kPassCount = 7;
std::string_view passName(Pass p);  // "physics", "shapes", "render", "bloom_down", "blur_x", "blur_y", "composite"
using PassTimes = std::array<double, kPassCount>;  // ms per pass, indexed by Pass; 0 for a pass that did not run
std::map<std::string, double> byPassName(const PassTimes& ms);  // what render.json and the bench JSON write

// Work counted in one stage of the render kernel, indexed by shade::COUNT_*.
using StageWork = std::array<std::uint64_t, shade::PROFILE_COUNTERS>;
std::string_view stageName(std::uint32_t stage);      // shade::STAGE_*: "primary", "normals", "key_light", ...
std::string_view counterName(std::uint32_t counter);  // shade::COUNT_*: "rays", "scene_evals", "bricks", ...
// Whether a frame with `lights` ball lights runs the stage at all (ball lights past the frame's own do not exist).
bool stageExists(std::uint32_t stage, std::uint32_t lights);

// One statistic a driver reports about the compiled render kernel (names and meanings are the driver's own).
struct KernelStatistic {
  std::string name, value, description;
};

// The render kernel stage by stage. The times are not in-kernel timestamps: `truncatedMs[s]` is the GPU time of the
// render kernel truncated after stage s (the fastest of RenderOptions::profileRepeats renders; the last stage's
// kernel is the whole one), and `stageMs[s]` its difference from the previous existing stage's. Truncated kernels
// may compile a little leaner than their part of the whole, and the times carry noise, so a small stage can come
// out slightly negative. The counts are exact.
struct Profile {
  bool timed = false;  // stage times measured (the GPU back end); the CPU reference counts only
  std::array<double, shade::PROFILE_STAGES> truncatedMs{}, stageMs{};
  std::array<StageWork, shade::PROFILE_STAGES> work{};
  // The render kernel that rendered the frame, as the driver compiled it (a GPU whose driver reports statistics).
  std::vector<KernelStatistic> kernel;
};

struct Frame {
  std::uint32_t tick = 0;
  std::uint32_t width = 0, height = 0;
  std::vector<float> hdr;             // linear RGB, bloom included, row-major from the top-left
  std::vector<std::uint8_t> display;  // sRGB 8-bit RGB
  // Diagnostics (filled when RenderOptions::diagnostics is set):
  std::vector<float> depth;           // ray distance, 100 on a miss
  std::vector<std::uint8_t> material; // shade::MAT_*
  std::vector<std::uint16_t> steps;   // primary-ray march steps
  SceneCounts counts;
  std::uint32_t maxSteps = 0;         // the budget this frame was rendered with
  double milliseconds = 0.0;          // wall time (CPU) or GPU time (GPU) of this frame
  // When the frame's work started and finished, in ms on the back end's own clock (GPU timestamps, or the CPU's
  // steady clock): frame-to-frame differences of finishedMs are the wall time between frames, gaps included.
  double startedMs = 0.0, finishedMs = 0.0;
  std::uint64_t rays = 0;             // primary and shadow rays
  std::uint64_t evals = 0;            // scene SDF evaluations
  PassTimes passMs{};                 // the frame's own passes (their sum is at most `milliseconds`)
  std::optional<Profile> profile;     // with RenderOptions::profile
};
std::uint64_t hashHdr(const Frame& f);
std::uint64_t hashDisplay(const Frame& f);

// Frame against frame (reference first): what validation reports. HDR compared as float32 bit patterns.
struct FrameDiff {
  std::uint32_t tick = 0;
  std::uint64_t pixels = 0;
  std::uint64_t hdrDifferingPixels = 0;      // any channel's bits differ
  double hdrMaxAbs = 0.0;
  std::uint64_t hdrMaxUlp = 0;
  std::uint64_t nonFinite = 0;               // NaN or infinity in the tested frame
  std::uint64_t displayDifferingPixels = 0;
  int displayMaxLevels = 0;                  // largest 8-bit difference of any channel
  double displayMeanLevels = 0.0;            // mean absolute 8-bit difference over all channels
  std::uint64_t displayOverOneLevel = 0;     // pixels with a channel off by more than one level
  // Where diagnostics were rendered: pixels whose primary ray already differs (geometry), which tells a march
  // divergence from a shading one.
  std::uint64_t stepsDiffering = 0, materialDiffering = 0, depthDiffering = 0;
  std::int64_t firstDifferingPixel = -1;     // row-major index, -1 when none
  std::vector<std::uint32_t> ulpMap;         // per pixel: largest ULP distance of its channels (heat maps)
  bool identical() const { return hdrDifferingPixels == 0 && displayDifferingPixels == 0 && nonFinite == 0; }
};
FrameDiff compareFrames(const Frame& reference, const Frame& test);
// A heat map of FrameDiff::ulpMap as 8-bit RGB, one pixel per entry: black where equal, brighter with log2 of the
// ULP distance, magenta for NaN or infinity (`validate --heatmaps` and the bug report's check page).
std::vector<std::uint8_t> ulpHeatmap(const std::vector<std::uint32_t>& ulpMap);
// ULP distance between two finite floats (ordered-integer metric; +0 and -0 are 1 apart).
std::uint64_t ulpDistance(float a, float b);

// ---- Renderer ----------------------------------------------------------------------------------------------------

// Called once per rendered frame, in tick order; an error stops the render and is returned by render().
using FrameSink = std::function<Status(const Frame&)>;

// ---- Frame sources -----------------------------------------------------------------------------------------------

// What a renderer renders: one sim state per frame, and every tick stepped between two frames (a GPU back end steps
// the debris of each of those ticks with its own physics kernel, so it must see them all).
enum class Advance {
  Continue,  // state() is the previous frame's state stepped tick by tick; onTick saw each of those ticks
  Jump,      // state() was replaced (the first frame, a seek, a restart): a renderer re-uploads what it keeps
  End,       // no more frames
};
// Called after every tick stepped between two frames with the state after it and what the tick did.
using TickHook = std::function<Status(const sim::State& after, const sim::TickReport& report)>;

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Moves to the next frame to render.
  virtual Result<Advance> advance(const TickHook& onTick) = 0;
  // The state and the render settings of the current frame (valid after an advance that did not return End).
  virtual const sim::State& state() const = 0;
  virtual RenderSettings settings() const = 0;
};

// The frames `frames` of `trace`: seeks through keyframes to the first, then steps the recorded inputs.
class TraceFrames final : public FrameSource {
 public:
  TraceFrames(const Trace& trace, const FrameSet& frames) : trace_(trace), frames_(frames) {}
  Result<Advance> advance(const TickHook& onTick) override;
  const sim::State& state() const override { return state_; }
  RenderSettings settings() const override;

 private:
  const Trace& trace_;
  const FrameSet& frames_;
  std::size_t next_ = 0;
  sim::State state_{};
};

// ---- Renderer ----------------------------------------------------------------------------------------------------

class Renderer {
 public:
  virtual ~Renderer() = default;
  virtual std::string name() const = 0;  // "cpu (oneTBB, 2 threads)", "gpu: NVIDIA H100 ...", ...
  // What Frame::milliseconds measures: GPU timestamps (true) or the host's steady clock around the passes (false).
  virtual bool timesOnGpu() const = 0;
  // Renders every frame `frames` yields until End, calling `sink` for each in order.
  virtual Status renderFrames(FrameSource& frames, const RenderOptions& options, const FrameSink& sink) = 0;
  // The frames `frames` of `trace`.
  Status render(const Trace& trace, const FrameSet& frames, const RenderOptions& options, const FrameSink& sink) {
    TraceFrames source(trace, frames);
    return renderFrames(source, options, sink);
  }
};

// ---- Scene packing -----------------------------------------------------------------------------------------------

struct PackedScene {
  shade::SceneData data;
  std::vector<shade::DebrisShape> debris;
  // BRICK_GROUPS brick groups, then one group per eight debris entries (see shade::CullBounds).
  std::vector<shade::CullBounds> cull;
  std::vector<std::uint32_t> grid;  // the debris grid (shade::GRID_*): header, cell starts, indices
  SceneCounts counts;
};
PackedScene packScene(const sim::State& state, const RenderSettings& settings, const RenderOptions& options);
shade::DebrisShape debrisShape(const sim::Particle& p);

}  // namespace rad::frame
