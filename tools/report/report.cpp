// tools/report/report.cpp — making a bug report and checking one on this machine (tools/report/report.h).
//
//   Create ........... the reporter's renderer (and the CPU reference) over the frames; hashes, PNGs, comparison
//   Check ............ verify the trace, render on the local GPU and the CPU reference, classify each frame
#include <fmt/format.h>
#include <xxhash.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "base/clock.h"
#include "internal.h"
#include "tools/images.h"

namespace rad::report {
namespace {

Status stopped(const std::atomic<bool>* stop) {
  if (stop && stop->load()) return checkFailed("stopped: nothing written");
  return success();
}

// Display against display (8-bit levels): the largest channel difference per pixel, black where equal, red from the
// first level to yellow at 64 levels and more.
struct DisplayDiff {
  std::uint64_t pixels = 0;
  int maxLevels = 0;
  std::vector<std::uint8_t> heat;
};
DisplayDiff displayDiff(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  DisplayDiff d;
  d.heat.assign(a.size(), 0);
  for (std::size_t i = 0; i + 2 < a.size() && i + 2 < b.size(); i += 3) {
    int m = 0;
    for (std::size_t c = 0; c < 3; ++c) m = std::max(m, std::abs(int(a[i + c]) - int(b[i + c])));
    if (m == 0) continue;
    ++d.pixels;
    d.maxLevels = std::max(d.maxLevels, m);
    const double t = std::min(1.0, std::log2(double(m) + 1.0) / 6.0);
    d.heat[i] = static_cast<std::uint8_t>(96 + 159 * std::min(1.0, t * 2.0));
    d.heat[i + 1] = static_cast<std::uint8_t>(255.0 * std::max(0.0, t * 2.0 - 1.0));
    d.heat[i + 2] = 40;
  }
  return d;
}

bool sameImage(std::uint64_t hdrA, std::uint64_t displayA, std::uint64_t hdrB, std::uint64_t displayB) {
  return hdrA == hdrB && displayA == displayB;
}

}  // namespace

std::string base64(std::span<const std::uint8_t> b) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((b.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < b.size(); i += 3) {
    const std::uint32_t v = std::uint32_t{b[i]} << 16 | (i + 1 < b.size() ? std::uint32_t{b[i + 1]} << 8 : 0u) |
                            (i + 2 < b.size() ? std::uint32_t{b[i + 2]} : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < b.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < b.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

std::uint64_t hashRays(const frame::Frame& f) {
  if (f.steps.empty() && f.material.empty() && f.depth.empty()) return 0;
  XXH3_state_t* s = XXH3_createState();
  XXH3_64bits_reset(s);
  XXH3_64bits_update(s, f.steps.data(), f.steps.size() * sizeof(std::uint16_t));
  XXH3_64bits_update(s, f.material.data(), f.material.size());
  XXH3_64bits_update(s, f.depth.data(), f.depth.size() * sizeof(float));
  const std::uint64_t h = XXH3_64bits_digest(s);
  XXH3_freeState(s);
  return h;
}

std::vector<std::uint32_t> hdrTileHashes(const frame::Frame& f) {
  std::vector<std::uint32_t> out;
  if (f.hdr.size() != std::size_t{f.width} * f.height * 3) return out;
  out.reserve(tileCount(f.width, f.height));
  XXH3_state_t* s = XXH3_createState();
  for (std::uint32_t ty = 0; ty < f.height; ty += kTileSize) {
    for (std::uint32_t tx = 0; tx < f.width; tx += kTileSize) {
      XXH3_64bits_reset(s);
      const std::uint32_t w = std::min(kTileSize, f.width - tx);
      for (std::uint32_t y = ty; y < std::min(ty + kTileSize, f.height); ++y) {
        XXH3_64bits_update(s, f.hdr.data() + (std::size_t{y} * f.width + tx) * 3, std::size_t{w} * 3 * sizeof(float));
      }
      out.push_back(static_cast<std::uint32_t>(XXH3_64bits_digest(s)));
    }
  }
  XXH3_freeState(s);
  return out;
}

std::string_view verdictText(Verdict v) {
  switch (v) {
    case Verdict::AllAgree: return "all agree";
    case Verdict::GpusAgree: return "reporter and local GPU agree (fast mode: the strict reference is not expected to)";
    case Verdict::ReporterDiffers: return "reporter differs from the reference";
    case Verdict::LocalDiffers: return "local GPU differs from the reference";
    case Verdict::AllDiffer: return "all differ";
    case Verdict::GpusDiffer: return "local GPU differs from the reporter's";
    case Verdict::BothGpusDiffer: return "reporter and local GPU agree, both differ from the reference";
  }
  return "?";
}

bool CheckResult::reproduced() const {
  return !desync && !frames.empty() &&
         std::all_of(frames.begin(), frames.end(), [](const FrameCheck& f) { return reproduces(f.verdict); });
}

// ---- Create ------------------------------------------------------------------------------------------------------

Result<Report> createReport(const CreateOptions& o, const replay::Trace& trace, frame::Renderer& renderer,
                            frame::Renderer* cpuReference) {
  if (o.frames.ticks.empty()) return badInput("a bug report needs at least one frame");
  if (o.frames.ticks.size() > 4096) return badInput("a bug report holds at most 4096 frames");
  if (!std::is_sorted(o.frames.ticks.begin(), o.frames.ticks.end()) ||
      std::adjacent_find(o.frames.ticks.begin(), o.frames.ticks.end()) != o.frames.ticks.end()) {
    return badInput("the frames of a bug report must be ascending ticks");
  }
  const std::uint32_t last = o.frames.ticks.back();
  if (last > trace.meta.ticks) {
    return badInput(fmt::format("tick {} is past the end of the trace ({} ticks)", last, trace.meta.ticks));
  }
  if (auto s = frame::checkOptions(o.options); !s) return s.error();
  if (o.backend != "gpu" && o.backend != "cpu") return badInput(fmt::format("unknown back end '{}'", o.backend));

  Report r;
  r.created = formatNow("%Y-%m-%dT%H:%M:%SZ", true);
  r.note = o.note;
  r.backend = o.backend;
  r.renderer = renderer.name();
  r.build = o.build;
  r.device = o.device;
  r.options = o.options;
  r.options.diagnostics = true;  // the primary rays' hash tells a march divergence from a shading one
  r.options.images = true;
  r.options.displayOnly = false;
  r.traceName = o.traceName;
  r.originalTicks = trace.meta.ticks;
  r.trace = trimTrace(trace, last);
  // A trace this build does not replay as recorded would stop every check at its desync: refused here, where the
  // reporter can still act on it (`radiance trace verify` tells where and what).
  auto verified = replay::verify(r.trace);
  if (!verified) return verified.error();
  if (verified->divergence) {
    return checkFailed(fmt::format("the trace does not replay as recorded ({}): a report of it could not be checked "
                                   "anywhere; `radiance trace verify` shows the desync",
                                   replay::describe(*verified->divergence)));
  }

  std::map<std::uint32_t, frame::Frame> reference;
  if (cpuReference) {
    frame::RenderOptions ro = r.options;
    ro.accuracy = frame::Accuracy::Strict;  // the reference is always strict
    if (auto s = cpuReference->render(r.trace, o.frames, ro, [&](const frame::Frame& f) -> Status {
          if (o.progress) o.progress(f.tick, "reference");
          reference.emplace(f.tick, f);
          return stopped(o.stop);
        }); !s) {
      return s.error();
    }
  }
  if (auto s = renderer.render(r.trace, o.frames, r.options, [&](const frame::Frame& f) -> Status {
        if (o.progress) o.progress(f.tick, "render");
        FrameRecord rec;
        rec.tick = f.tick;
        rec.hdrHash = frame::hashHdr(f);
        rec.displayHash = frame::hashDisplay(f);
        rec.raysHash = hashRays(f);
        rec.hdrTiles = hdrTileHashes(f);
        auto png = images::encodePng(f.width, f.height, 3, f.display);
        if (!png) return png.error();
        rec.png = std::move(*png);
        if (const auto it = reference.find(f.tick); it != reference.end()) {
          const frame::FrameDiff d = frame::compareFrames(it->second, f);
          rec.reference = ReferenceComparison{frame::hashHdr(it->second), frame::hashDisplay(it->second),
                                              d.hdrDifferingPixels, d.hdrMaxUlp, d.displayDifferingPixels,
                                              d.displayMaxLevels, d.stepsDiffering, d.materialDiffering,
                                              d.depthDiffering};
        }
        r.frames.push_back(std::move(rec));
        return stopped(o.stop);
      }); !s) {
    return s.error();
  }
  if (r.frames.size() != o.frames.ticks.size()) {
    return checkFailed(fmt::format("the renderer returned {} of {} frames", r.frames.size(), o.frames.ticks.size()));
  }
  return r;
}

// ---- Check -------------------------------------------------------------------------------------------------------

Result<CheckResult> checkReport(const Report& report, frame::Renderer& gpu, std::optional<Device> gpuDevice,
                                frame::Renderer& cpu, const CheckOptions& o) {
  CheckResult result;
  result.mode = o.mode.value_or(report.options.accuracy);
  if (result.mode == frame::Accuracy::Fast && report.options.accuracy == frame::Accuracy::Strict) {
    // Fast frames equal only fast frames of the same device: every one would "differ" from the reporter's strict ones.
    return badInput("this report's frames are strict: a fast local render cannot be compared with them bit for bit "
                    "(check it in strict mode, the default)");
  }
  result.localRenderer = gpu.name();
  result.referenceRenderer = cpu.name();
  result.localDevice = std::move(gpuDevice);
  result.localBuild = o.build;
  if (o.progress) o.progress(report.trace.meta.ticks, "verify");
  auto verified = replay::verify(report.trace);
  if (!verified) return verified.error();
  result.verify = *verified;
  if (verified->divergence) {
    result.desync = verified->divergence;
    return result;
  }

  const std::uint32_t w = report.options.width, h = report.options.height;
  std::map<std::uint32_t, std::vector<std::uint8_t>> reporterImages;
  frame::FrameSet frames;
  for (const FrameRecord& f : report.frames) {
    auto pixels = decodePng(f.png, w, h);
    if (!pixels) return badInput(fmt::format("frame at tick {}: {}", f.tick, pixels.error().message));
    reporterImages.emplace(f.tick, std::move(*pixels));
    frames.ticks.push_back(f.tick);
  }

  frame::RenderOptions options = report.options;
  options.diagnostics = true;
  options.images = true;
  options.displayOnly = false;
  options.threads = o.threads;
  std::map<std::uint32_t, frame::Frame> reference;
  {
    frame::RenderOptions ro = options;
    ro.accuracy = frame::Accuracy::Strict;
    if (auto s = cpu.render(report.trace, frames, ro, [&](const frame::Frame& f) -> Status {
          if (o.progress) o.progress(f.tick, "reference");
          reference.emplace(f.tick, f);
          return stopped(o.stop);
        }); !s) {
      return s.error();
    }
  }
  options.accuracy = result.mode;
  std::size_t next = 0;
  if (auto s = gpu.render(report.trace, frames, options, [&](const frame::Frame& f) -> Status {
        if (o.progress) o.progress(f.tick, "local GPU");
        if (next >= report.frames.size() || report.frames[next].tick != f.tick || !reference.count(f.tick)) {
          return checkFailed(fmt::format("the renderer returned an unexpected frame at tick {}", f.tick));
        }
        const FrameRecord& rec = report.frames[next++];
        const frame::Frame& ref = reference.at(f.tick);
        FrameCheck c;
        c.tick = f.tick;
        c.pixels = std::uint64_t{f.width} * f.height;
        const std::uint64_t lh = frame::hashHdr(f), ld = frame::hashDisplay(f);
        const std::uint64_t ch = frame::hashHdr(ref), cd = frame::hashDisplay(ref);
        // A frame is its images and its primary rays (steps, material, depth): a march that parted and still
        // shaded the same bits is a difference too, and "reproduced exactly" must not hide it.
        const std::uint64_t lr = hashRays(f), cr = hashRays(ref);
        c.reporterEqualsLocal = sameImage(rec.hdrHash, rec.displayHash, lh, ld) && rec.raysHash == lr;
        c.reporterEqualsReference = sameImage(rec.hdrHash, rec.displayHash, ch, cd) && rec.raysHash == cr;
        c.localEqualsReference = sameImage(lh, ld, ch, cd) && lr == cr;
        c.reporterRaysDiffer = rec.raysHash != cr;
        c.reporterImage = std::move(reporterImages.at(f.tick));
        const DisplayDiff rr = displayDiff(c.reporterImage, ref.display);
        c.reporterVsReferencePixels = rr.pixels;
        c.reporterVsReferenceMaxLevels = rr.maxLevels;
        c.reporterHeat = rr.heat;
        // Where only the HDR differs: the reporter's tiles whose hashes differ from the reference's, dimly marked.
        const std::vector<std::uint32_t> refTiles = hdrTileHashes(ref);
        c.tiles = refTiles.size();
        const std::uint32_t tilesX = (f.width + kTileSize - 1) / kTileSize;
        for (std::size_t k = 0; k < refTiles.size() && k < rec.hdrTiles.size(); ++k) {
          if (refTiles[k] == rec.hdrTiles[k]) continue;
          ++c.reporterVsReferenceTiles;
          const std::uint32_t x0 = static_cast<std::uint32_t>(k % tilesX) * kTileSize;
          const std::uint32_t y0 = static_cast<std::uint32_t>(k / tilesX) * kTileSize;
          for (std::uint32_t y = y0; y < std::min(y0 + kTileSize, f.height); ++y) {
            for (std::uint32_t x = x0; x < std::min(x0 + kTileSize, f.width); ++x) {
              std::uint8_t* p = c.reporterHeat.data() + (std::size_t{y} * f.width + x) * 3;
              if (p[0] == 0 && p[1] == 0 && p[2] == 0) p[0] = 70, p[1] = 20, p[2] = 90;
            }
          }
        }
        // The tiles are hashes of the same HDR image that hdr_hash covers: all equal to the reference's exactly when
        // the whole is. A file where they disagree was damaged or edited behind valid checksums, and its verdict
        // would contradict itself ("HDR differs in 0 of 6 tiles").
        if ((rec.hdrHash == ch) != (c.reporterVsReferenceTiles == 0 && rec.hdrTiles.size() == refTiles.size())) {
          return badInput(fmt::format("the report's frame at tick {} has an HDR hash and tile hashes that disagree "
                                      "(a damaged or edited report)",
                                      f.tick));
        }
        c.reporterVsLocalPixels = displayDiff(c.reporterImage, f.display).pixels;
        c.local = frame::compareFrames(ref, f);
        c.localHeat = frame::ulpHeatmap(c.local.ulpMap);
        c.local.ulpMap.clear();
        c.local.ulpMap.shrink_to_fit();
        if (result.mode == frame::Accuracy::Fast) {
          // Fast mode is native arithmetic: the strict reference never matches; the reporter's own device does.
          c.verdict = c.reporterEqualsLocal ? Verdict::GpusAgree : Verdict::GpusDiffer;
        } else if (c.reporterEqualsReference && c.localEqualsReference) {
          c.verdict = Verdict::AllAgree;
        } else if (c.localEqualsReference) {
          c.verdict = Verdict::ReporterDiffers;
        } else if (c.reporterEqualsReference) {
          c.verdict = Verdict::LocalDiffers;
        } else if (c.reporterEqualsLocal) {
          c.verdict = Verdict::BothGpusDiffer;
        } else {
          c.verdict = Verdict::AllDiffer;
        }
        if (o.keepImages) {
          c.localImage = f.display;
          c.referenceImage = ref.display;
        } else {
          c.reporterImage.clear();
          c.reporterHeat.clear();
          c.localHeat.clear();
        }
        reference.erase(f.tick);
        result.frames.push_back(std::move(c));
        return stopped(o.stop);
      }); !s) {
    return s.error();
  }
  if (result.frames.size() != report.frames.size()) {
    return checkFailed(fmt::format("the renderer returned {} of {} frames", result.frames.size(), report.frames.size()));
  }
  return result;
}

}  // namespace rad::report
