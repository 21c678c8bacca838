// tools/report/report.h — bug reports (issue 14): one `.rreport` file that carries a rendering glitch from one
// machine to another, and the check that says where the machines part. Public interface of `radiance_report`.
//
//   Report ........... the in-memory form of a .rreport file (docs/REPORT_FORMAT.md is the byte-level description)
//   Files ............ encode/decode and file IO; the defensive reader the fuzzer drives
//   Create ........... render the frames, record hashes, PNGs and (optionally) the comparison with the CPU reference
//   Check ............ re-render on this machine's GPU and CPU reference and classify every frame
//   Pages ............ `report info --json` and the offline HTML page of a check
//
// The library never opens a device itself: callers hand in the renderers (the command line, tools/cmd_report.cpp, and
// the play window's F12 key, tools/play/report_window.cpp, which calls createReport with the session's trace so far
// and its own GPU renderer).
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "frame/frame.h"
#include "replay/replay.h"

namespace rad::report {

// ---- Report ------------------------------------------------------------------------------------------------------

inline constexpr std::uint16_t kReportVersion = 1;

// The reporter's Vulkan device: what `radiance devices` prints (render_gpu::DeviceInfo, copied by the caller so that
// this component needs no back end: cli::reportDevice in tools/play/play.h, for both front ends).
struct Device {
  std::string name, type, driver, driverInfo, vulkan, driverVersion, uuid;
  std::uint32_t vendorId = 0, deviceId = 0;
  bool floatControlsKnown = false;
  bool denormPreserveFloat32 = false, denormFlushToZeroFloat32 = false;
  bool roundingModeRteFloat32 = false, signedZeroInfNanPreserveFloat32 = false;
  bool operator==(const Device&) const = default;
};

// The reporter's comparison of one frame against the CPU reference (`--with-reference`).
struct ReferenceComparison {
  std::uint64_t hdrHash = 0, displayHash = 0;  // the reference's own hashes
  std::uint64_t hdrDifferingPixels = 0, hdrMaxUlp = 0, displayDifferingPixels = 0;
  std::int64_t displayMaxLevels = 0;
  std::uint64_t stepsDiffering = 0, materialDiffering = 0, depthDiffering = 0;  // primary rays
  bool operator==(const ReferenceComparison&) const = default;
};

struct FrameRecord {
  std::uint32_t tick = 0;
  std::uint64_t hdrHash = 0, displayHash = 0;
  std::uint64_t raysHash = 0;  // primary rays: steps, material and depth (frame diagnostics)
  std::vector<std::uint8_t> png;  // the display image, 8-bit RGB PNG (lossless: its pixels are the display bytes)
  // Per 16x16 tile (row-major, edge tiles clipped): the low 32 bits of XXH3-64 over the tile's HDR floats, so that a
  // receiver can say where the reporter's HDR image differs without the image itself.
  std::vector<std::uint32_t> hdrTiles;
  std::optional<ReferenceComparison> reference;
};

struct Report {
  std::string created;  // UTC, ISO 8601
  std::string note;
  std::string backend;   // "gpu" or "cpu": what rendered the frames
  std::string renderer;  // frame::Renderer::name()
  replay::BuildInfo build;  // build and machine (CPU, OS) that made the report
  std::optional<Device> device;
  frame::RenderOptions options;  // width, height, steps, shadow steps, epsilon, accuracy, savings (the rest unused)
  std::string traceName;       // the trace file the report was made from
  std::uint32_t originalTicks = 0;
  replay::Trace trace;  // cut at the last frame (trimTrace)
  std::vector<FrameRecord> frames;  // ascending tick
};

// The trace up to `lastTick`: inputs, hashes, keyframes and render events past it dropped; still verifies.
replay::Trace trimTrace(const replay::Trace& trace, std::uint32_t lastTick);
// The hash of a frame's primary rays (0 when the frame has no diagnostics).
std::uint64_t hashRays(const frame::Frame& f);
inline constexpr std::uint32_t kTileSize = 16;
inline std::size_t tileCount(std::uint32_t width, std::uint32_t height) {
  return std::size_t{(width + kTileSize - 1) / kTileSize} * ((height + kTileSize - 1) / kTileSize);
}
std::vector<std::uint32_t> hdrTileHashes(const frame::Frame& f);

// ---- Files -------------------------------------------------------------------------------------------------------

std::vector<std::uint8_t> encodeReport(const Report& report);
// Checks every length before allocating, every checksum, the manifest's every field, the embedded trace and that
// each PNG is an 8-bit RGB image of the report's size; `name` prefixes error messages. Errors are exit status 2.
Result<Report> decodeReport(std::span<const std::uint8_t> bytes, std::string_view name);
Result<Report> readReportFile(const std::string& path);
// Through a temporary file and a rename: nothing half-written.
Status writeReportFile(const std::string& path, const Report& report);
// A PNG's pixels as 8-bit RGB, refused unless it is exactly width x height.
Result<std::vector<std::uint8_t>> decodePng(std::span<const std::uint8_t> png, std::uint32_t width, std::uint32_t height);

// ---- Create ------------------------------------------------------------------------------------------------------

struct CreateOptions {
  frame::FrameSet frames;         // ascending, within the trace
  frame::RenderOptions options;   // diagnostics and images are forced on
  std::string backend = "gpu";    // recorded: which kind of renderer `renderer` is
  std::optional<Device> device;   // the GPU's description, when the renderer is one
  std::string note;
  std::string traceName;
  replay::BuildInfo build;        // cli::currentBuild()
  const std::atomic<bool>* stop = nullptr;  // set: stop after the current frame, return an error (nothing made)
  std::function<void(std::uint32_t tick, const char* what)> progress;
};
// Renders `frames` of `trace` on `renderer` and, when `cpuReference` is given, on the CPU reference too (strict),
// recording the comparison. The report's trace is `trace` cut at the last frame.
Result<Report> createReport(const CreateOptions& options, const replay::Trace& trace, frame::Renderer& renderer,
                            frame::Renderer* cpuReference);

// ---- Check -------------------------------------------------------------------------------------------------------

enum class Verdict {
  AllAgree,           // strict: reporter = local GPU = reference
  GpusAgree,          // fast mode: reporter = local GPU (the strict reference never matches native arithmetic)
  ReporterDiffers,    // local GPU = reference, the reporter differs: the reporter's driver or device
  LocalDiffers,       // reporter = reference, the local GPU differs: this machine's driver or device
  AllDiffer,          // no two agree
  GpusDiffer,         // fast mode: the local GPU differs from the reporter's (the reference is strict, never equal)
  BothGpusDiffer,     // strict: reporter = local GPU, but both differ from the reference
};
std::string_view verdictText(Verdict v);
// Whether the frame reproduced: all agree (strict) or the two GPUs agree (fast).
inline bool reproduces(Verdict v) { return v == Verdict::AllAgree || v == Verdict::GpusAgree; }

struct FrameCheck {
  std::uint32_t tick = 0;
  Verdict verdict = Verdict::AllAgree;
  bool reporterEqualsLocal = false, reporterEqualsReference = false, localEqualsReference = false;
  std::uint64_t pixels = 0;
  // The reporter's display image (decoded from its PNG) against the reference's and the local GPU's: pixels off.
  std::uint64_t reporterVsReferencePixels = 0, reporterVsLocalPixels = 0;
  int reporterVsReferenceMaxLevels = 0;
  std::uint64_t tiles = 0, reporterVsReferenceTiles = 0;  // 16x16 tiles whose HDR differs (tile hashes)
  bool reporterRaysDiffer = false;  // the reporter's primary rays differ from the reference's
  frame::FrameDiff local;           // local GPU against the reference (HDR bits, ulps, primary rays)
  std::vector<std::uint8_t> reporterImage, localImage, referenceImage;  // display RGB8 (kept for the page)
  std::vector<std::uint8_t> reporterHeat, localHeat;                    // heat maps against the reference, RGB8
};

struct CheckOptions {
  std::optional<frame::Accuracy> mode;  // default: the report's
  unsigned threads = 0;                 // CPU reference
  bool keepImages = true;               // keep each frame's images and heat maps (for checkPage); off: counts only
  const std::atomic<bool>* stop = nullptr;
  std::function<void(std::uint32_t tick, const char* what)> progress;
  replay::BuildInfo build;  // this machine's (cli::currentBuild()), shown beside the reporter's on the page
};

struct CheckResult {
  std::optional<replay::Divergence> desync;  // set: the sim parts before any frame is rendered
  replay::VerifyReport verify;
  frame::Accuracy mode = frame::Accuracy::Strict;
  std::string localRenderer, referenceRenderer;
  std::optional<Device> localDevice;
  replay::BuildInfo localBuild;
  std::vector<FrameCheck> frames;
  bool reproduced() const;  // no desync and every frame reproduces (AllAgree, or GpusAgree in fast mode)
};
// Verifies the trace, then renders every frame on `gpu` (the report's settings, `mode` if given) and on `cpu`
// (strict), and classifies each frame. A desync stops before rendering.
Result<CheckResult> checkReport(const Report& report, frame::Renderer& gpu, std::optional<Device> gpuDevice,
                                frame::Renderer& cpu, const CheckOptions& options);

// ---- Pages -------------------------------------------------------------------------------------------------------

// What `report info --json` prints: the manifest, plus the sizes of the parts.
std::string infoJson(const Report& report, std::string_view path, std::uint64_t fileBytes);
std::string infoText(const Report& report, std::string_view path, std::uint64_t fileBytes);
// One HTML file that opens offline: per frame the three images side by side, the heat maps, the device table.
Result<std::string> checkPage(const Report& report, const CheckResult& result, std::string_view path);

}  // namespace rad::report
