// tools/report/container.cpp — the .rreport container: encoding and the defensive decoder (docs/REPORT_FORMAT.md).
//
//   Layout ........... header (40 bytes), chunks RMAN, TRCE, FPNG... (16-byte head, payload, 8-byte XXH3-64)
//   Manifest ......... the RMAN chunk's JSON, both ways
//   Encode/Decode .... encodeReport(), decodeReport(); the embedded trace goes through replay::decodeTrace
//   PNG .............. decodePng: libpng from memory, size checked before any pixel is allocated
//   Trim ............. trimTrace
#include <fmt/format.h>
#include <png.h>
#include <xxhash.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>

#include "base/text.h"
#include "internal.h"
#include "replay/chunks.h"

namespace rad::report {
namespace {

// A float as the double nearest its shortest decimal ("0.001", not 0.0010000000474974513): JSON shows what was typed,
// and the double read back rounds to the same float bits (a 9-digit decimal survives the double's 53 bits).
double shortestFloat(float v) { return std::stod(fmt::format("{}", v)); }


using nlohmann::json;
using replay::appendChunk;
using replay::Chunk;
using replay::ChunkScan;
using replay::fourcc;
using replay::fourccText;
using replay::scanChunks;
using replay::shallowJson;

// ---- Layout ------------------------------------------------------------------------------------------------------

constexpr std::array<std::uint8_t, 8> kMagic = replay::kReportMagic;
constexpr std::uint32_t kByteOrderMark = 0x0A0B0C0Du;
constexpr std::size_t kHeaderSize = 40;
constexpr std::size_t kMaxManifestBytes = 1024 * 1024;
constexpr std::size_t kMaxFrames = 4096;
constexpr std::uintmax_t kMaxReportFileBytes = std::uintmax_t{1} << 31;  // 2 GiB: far beyond 4096 frames of 4K PNGs in practice

constexpr std::uint32_t kManifest = fourcc("RMAN");
constexpr std::uint32_t kTraceChunk = fourcc("TRCE");
constexpr std::uint32_t kFrame = fourcc("FRAM");

std::uint64_t getLe(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t{p[i]} << (8 * i);
  return v;
}


// ---- Manifest ----------------------------------------------------------------------------------------------------

json deviceObject(const Device& d) {
  return {{"name", d.name}, {"type", d.type}, {"driver", d.driver}, {"driver_info", d.driverInfo},
          {"driver_version", d.driverVersion}, {"vulkan", d.vulkan}, {"uuid", d.uuid}, {"vendor_id", d.vendorId},
          {"device_id", d.deviceId}, {"float_controls_known", d.floatControlsKnown},
          {"denorm_preserve_float32", d.denormPreserveFloat32}, {"denorm_flush_to_zero_float32", d.denormFlushToZeroFloat32},
          {"rounding_mode_rte_float32", d.roundingModeRteFloat32},
          {"signed_zero_inf_nan_preserve_float32", d.signedZeroInfNanPreserveFloat32}};
}

// Reads the manifest's fields with one message style: "<name>: manifest field 'x' ...".
class Fields {
 public:
  Fields(std::string_view name) : name_(name) {}
  const json* find(const json& o, const char* key) const {
    const auto it = o.find(key);
    return it == o.end() ? nullptr : &*it;
  }
  Status object(const json& o, const char* key, const json*& out) const {
    out = find(o, key);
    if (!out || !out->is_object()) return missing(key, "an object");
    return success();
  }
  Status string(const json& o, const char* key, std::string& out) const {
    const json* v = find(o, key);
    if (!v || !v->is_string()) return missing(key, "a string");
    out = v->get<std::string>();
    return success();
  }
  Status boolean(const json& o, const char* key, bool& out) const {
    const json* v = find(o, key);
    if (!v || !v->is_boolean()) return missing(key, "a boolean");
    out = v->get<bool>();
    return success();
  }
  template <typename T>
  Status unsignedInt(const json& o, const char* key, std::uint64_t lo, std::uint64_t hi, T& out) const {
    const json* v = find(o, key);
    if (!v || !v->is_number_unsigned()) return missing(key, "an unsigned integer");
    const std::uint64_t x = v->get<std::uint64_t>();
    if (x < lo || x > hi) return badInput(fmt::format("{}: manifest field '{}' = {} is outside {}..{}", name_, key, x, lo, hi));
    out = static_cast<T>(x);
    return success();
  }
  Status hash(const json& o, const char* key, std::uint64_t& out) const {
    std::string s;
    if (auto st = string(o, key, s); !st) return st;
    if (s.size() != 18 || !s.starts_with("0x") || !lowerHex(std::string_view(s).substr(2))) {
      return badInput(fmt::format("{}: manifest field '{}' is not a 64-bit hash (0x + 16 hex digits)", name_, key));
    }
    out = std::stoull(s.substr(2), nullptr, 16);
    return success();
  }
  // A device's UUID as `radiance devices` prints it: 32 lower-case hex digits.
  Status uuid(const json& o, const char* key, std::string& out) const {
    if (auto st = string(o, key, out); !st) return st;
    if (out.size() != 32 || !lowerHex(out)) {
      return badInput(fmt::format("{}: manifest field '{}' is not a device UUID (32 hex digits)", name_, key));
    }
    return success();
  }
  static bool lowerHex(std::string_view s) {
    return std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
  }
  Error missing(const char* key, const char* what) const {
    return badInput(fmt::format("{}: manifest field '{}' missing or not {}", name_, key, what));
  }

 private:
  std::string_view name_;
};

#define REPORT_TRY(expr) \
  if (auto s_ = (expr); !s_) return s_.error()

Result<Device> readDevice(const Fields& f, const json& o) {
  Device d;
  REPORT_TRY(f.string(o, "name", d.name));
  REPORT_TRY(f.string(o, "type", d.type));
  REPORT_TRY(f.string(o, "driver", d.driver));
  REPORT_TRY(f.string(o, "driver_info", d.driverInfo));
  REPORT_TRY(f.string(o, "driver_version", d.driverVersion));
  REPORT_TRY(f.string(o, "vulkan", d.vulkan));
  REPORT_TRY(f.uuid(o, "uuid", d.uuid));
  REPORT_TRY(f.unsignedInt(o, "vendor_id", 0, UINT32_MAX, d.vendorId));
  REPORT_TRY(f.unsignedInt(o, "device_id", 0, UINT32_MAX, d.deviceId));
  REPORT_TRY(f.boolean(o, "float_controls_known", d.floatControlsKnown));
  REPORT_TRY(f.boolean(o, "denorm_preserve_float32", d.denormPreserveFloat32));
  REPORT_TRY(f.boolean(o, "denorm_flush_to_zero_float32", d.denormFlushToZeroFloat32));
  REPORT_TRY(f.boolean(o, "rounding_mode_rte_float32", d.roundingModeRteFloat32));
  REPORT_TRY(f.boolean(o, "signed_zero_inf_nan_preserve_float32", d.signedZeroInfNanPreserveFloat32));
  return d;
}

// Everything but the trace and the PNGs, which come from their own chunks.
// What the manifest says of the other chunks, checked against them once they are read.
struct ChunkSizes {
  std::vector<std::uint64_t> pngBytes;  // per frame
  std::uint32_t traceTicks = 0;         // the embedded trace's
  std::optional<std::uint64_t> traceFinalHash;  // its last tick's state hash (reports before it was written: none)
};

// The reporter's comparison is of the images the frame's own hashes name: no display pixel differs exactly where the
// display hashes are equal, and no HDR pixel differs only where the HDR hashes are (equal HDR hashes may still count
// differing pixels: a non-finite value never matches, frame::compareFrames). Where they disagree the file was edited
// behind valid checksums (a hash changed, its comparison not).
Status checkComparisonFitsHashes(const FrameRecord& frame, const ReferenceComparison& c, std::string_view name) {
  if ((c.hdrDifferingPixels == 0 && c.hdrHash != frame.hdrHash) ||
      (c.displayDifferingPixels == 0) != (c.displayHash == frame.displayHash)) {
    return badInput(fmt::format("{}: the frame at tick {} has a comparison with the reference that contradicts its "
                                "hashes (a damaged or edited report)",
                                name, frame.tick));
  }
  return success();
}

Status readManifest(std::string_view text, std::string_view name, Report& r, ChunkSizes& sizes) {
  if (!shallowJson(text)) return badInput(fmt::format("{}: manifest JSON is nested too deeply", name));
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return badInput(fmt::format("{}: the manifest is not a JSON object", name));
  const Fields f(name);
  std::string format;
  REPORT_TRY(f.string(j, "format", format));
  if (format != "radiance-report") return badInput(fmt::format("{}: manifest format '{}' is not radiance-report", name, format));
  REPORT_TRY(f.string(j, "created", r.created));
  REPORT_TRY(f.string(j, "note", r.note));
  REPORT_TRY(f.string(j, "backend", r.backend));
  if (r.backend != "gpu" && r.backend != "cpu") return badInput(fmt::format("{}: unknown back end '{}'", name, r.backend));
  REPORT_TRY(f.string(j, "renderer", r.renderer));
  const json* by = nullptr;
  REPORT_TRY(f.object(j, "built_by", by));
  REPORT_TRY(f.string(*by, "version", r.build.version));
  REPORT_TRY(f.string(*by, "compiler", r.build.compiler));
  REPORT_TRY(f.string(*by, "flags", r.build.flags));
  REPORT_TRY(f.string(*by, "build_type", r.build.buildType));
  REPORT_TRY(f.string(*by, "machine", r.build.machine));
  const json* device = f.find(j, "device");
  if (!device || !(device->is_null() || device->is_object())) return f.missing("device", "an object or null");
  if (device->is_object()) {
    auto d = readDevice(f, *device);
    if (!d) return d.error();
    r.device = std::move(*d);
  }
  if (device->is_object() != (r.backend == "gpu")) {  // a GPU's frames name their device; the CPU reference has none
    return badInput(fmt::format("{}: back end '{}' with {}", name, r.backend,
                                device->is_object() ? "a GPU device" : "no device"));
  }

  const json* s = nullptr;
  REPORT_TRY(f.object(j, "settings", s));
  frame::RenderOptions& o = r.options;
  REPORT_TRY(f.unsignedInt(*s, "width", 1, frame::kMaxWidth, o.width));
  REPORT_TRY(f.unsignedInt(*s, "height", 1, frame::kMaxHeight, o.height));
  const json* steps = f.find(*s, "steps");
  if (!steps || !(steps->is_null() || steps->is_number_unsigned())) return f.missing("steps", "an unsigned integer or null");
  if (!steps->is_null()) {
    std::uint32_t n = 0;
    REPORT_TRY(f.unsignedInt(*s, "steps", limits::kMinRaySteps, limits::kMaxRaySteps, n));
    o.steps = n;
  }
  REPORT_TRY(f.unsignedInt(*s, "shadow_steps", 1, limits::kMaxShadowSteps, o.shadowSteps));
  const json* eps = f.find(*s, "hit_epsilon");
  if (!eps || !eps->is_number()) return f.missing("hit_epsilon", "a number");
  o.hitEpsilon = static_cast<float>(eps->get<double>());  // written from a float: reads back to the same bits
  std::string mode;
  REPORT_TRY(f.string(*s, "mode", mode));
  if (mode != "strict" && mode != "fast") return badInput(fmt::format("{}: unknown mode '{}'", name, mode));
  o.accuracy = mode == "fast" ? frame::Accuracy::Fast : frame::Accuracy::Strict;
  REPORT_TRY(f.unsignedInt(*s, "savings", 0, shade::SAVE_ALL, o.savings));
  if (auto st = frame::checkOptions(o); !st) return badInput(fmt::format("{}: settings: {}", name, st.error().message));

  const json* t = nullptr;
  REPORT_TRY(f.object(j, "trace", t));
  REPORT_TRY(f.string(*t, "name", r.traceName));
  REPORT_TRY(f.unsignedInt(*t, "original_ticks", 0, replay::kMaxTicks, r.originalTicks));
  REPORT_TRY(f.unsignedInt(*t, "ticks", 0, replay::kMaxTicks, sizes.traceTicks));
  if (f.find(*t, "final_hash")) {
    std::uint64_t h = 0;
    REPORT_TRY(f.hash(*t, "final_hash", h));
    sizes.traceFinalHash = h;
  }

  const json* frames = f.find(j, "frames");
  if (!frames || !frames->is_array()) return f.missing("frames", "an array");
  if (frames->empty() || frames->size() > kMaxFrames) {
    return badInput(fmt::format("{}: the manifest lists {} frames (1..{})", name, frames->size(), kMaxFrames));
  }
  for (const json& fr : *frames) {
    if (!fr.is_object()) return f.missing("frames[]", "an object");
    FrameRecord rec;
    std::uint64_t bytes = 0;
    REPORT_TRY(f.unsignedInt(fr, "tick", 0, replay::kMaxTicks, rec.tick));
    if (!r.frames.empty() && rec.tick <= r.frames.back().tick) {
      return badInput(fmt::format("{}: frame ticks are not ascending ({} after {})", name, rec.tick, r.frames.back().tick));
    }
    REPORT_TRY(f.hash(fr, "hdr_hash", rec.hdrHash));
    REPORT_TRY(f.hash(fr, "display_hash", rec.displayHash));
    REPORT_TRY(f.hash(fr, "rays_hash", rec.raysHash));
    REPORT_TRY(f.unsignedInt(fr, "png_bytes", 1, UINT32_MAX, bytes));
    const json* ref = f.find(fr, "reference");
    if (!ref || !(ref->is_null() || ref->is_object())) return f.missing("reference", "an object or null");
    if (ref->is_object()) {
      ReferenceComparison c;
      REPORT_TRY(f.hash(*ref, "hdr_hash", c.hdrHash));
      REPORT_TRY(f.hash(*ref, "display_hash", c.displayHash));
      const std::uint64_t maxPixels = std::uint64_t{o.width} * o.height;
      REPORT_TRY(f.unsignedInt(*ref, "hdr_differing_pixels", 0, maxPixels, c.hdrDifferingPixels));
      REPORT_TRY(f.unsignedInt(*ref, "hdr_max_ulp", 0, UINT64_MAX, c.hdrMaxUlp));
      REPORT_TRY(f.unsignedInt(*ref, "display_differing_pixels", 0, maxPixels, c.displayDifferingPixels));
      REPORT_TRY(f.unsignedInt(*ref, "display_max_levels", 0, 255, c.displayMaxLevels));
      REPORT_TRY(f.unsignedInt(*ref, "steps_differing", 0, maxPixels, c.stepsDiffering));
      REPORT_TRY(f.unsignedInt(*ref, "material_differing", 0, maxPixels, c.materialDiffering));
      REPORT_TRY(f.unsignedInt(*ref, "depth_differing", 0, maxPixels, c.depthDiffering));
      REPORT_TRY(checkComparisonFitsHashes(rec, c, name));
      rec.reference = c;
    }
    sizes.pngBytes.push_back(bytes);
    r.frames.push_back(std::move(rec));
  }
  return success();
}

}  // namespace

std::string hex64(std::uint64_t v) { return fmt::format("{:#018x}", v); }

// The whole-state hash after the trace's last tick (0 for a trace of no ticks).
std::uint64_t finalHash(const replay::Trace& t) { return t.hashes.empty() ? 0 : t.hashes.back().whole; }

json manifestObject(const Report& r) {
  json frames = json::array();
  for (const FrameRecord& f : r.frames) {
    json ref = nullptr;
    if (f.reference) {
      const ReferenceComparison& c = *f.reference;
      ref = {{"hdr_hash", hex64(c.hdrHash)}, {"display_hash", hex64(c.displayHash)},
             {"hdr_differing_pixels", c.hdrDifferingPixels}, {"hdr_max_ulp", c.hdrMaxUlp},
             {"display_differing_pixels", c.displayDifferingPixels}, {"display_max_levels", c.displayMaxLevels},
             {"steps_differing", c.stepsDiffering}, {"material_differing", c.materialDiffering},
             {"depth_differing", c.depthDiffering}};
    }
    frames.push_back({{"tick", f.tick}, {"hdr_hash", hex64(f.hdrHash)}, {"display_hash", hex64(f.displayHash)},
                      {"rays_hash", hex64(f.raysHash)}, {"png_bytes", f.png.size()}, {"reference", ref}});
  }
  const frame::RenderOptions& o = r.options;
  return {
      {"format", "radiance-report"},
      {"created", r.created},
      {"note", r.note},
      {"backend", r.backend},
      {"renderer", r.renderer},
      {"built_by",
       {{"version", r.build.version}, {"compiler", r.build.compiler}, {"flags", r.build.flags},
        {"build_type", r.build.buildType}, {"machine", r.build.machine}}},
      {"device", r.device ? deviceObject(*r.device) : json(nullptr)},
      {"settings",
       {{"width", o.width}, {"height", o.height}, {"steps", o.steps ? json(*o.steps) : json(nullptr)},
        {"shadow_steps", o.shadowSteps}, {"hit_epsilon", shortestFloat(o.hitEpsilon)}, {"mode", frame::accuracyName(o.accuracy)},
        {"savings", o.savings}}},
      {"trace", {{"name", r.traceName}, {"original_ticks", r.originalTicks}, {"ticks", r.trace.meta.ticks},
                 {"final_hash", hex64(finalHash(r.trace))}}},
      {"frames", frames},
  };
}

std::vector<std::uint8_t> encodeReport(const Report& r) {
  // The header is written in place (zeros first, fields after): appending to an empty vector trips GCC 12's false
  // stringop-overflow warning.
  std::vector<std::uint8_t> out(kHeaderSize, 0);
  auto setLe = [&](std::size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  };
  std::copy(kMagic.begin(), kMagic.end(), out.begin());
  setLe(8, kByteOrderMark, 4);
  setLe(12, kReportVersion, 2);
  setLe(20, 2 + r.frames.size(), 4);  // reserved (14), flags (16), size (24) and checksum (32) follow below
  const std::string manifest = manifestObject(r).dump();
  appendChunk(out, kManifest, {reinterpret_cast<const std::uint8_t*>(manifest.data()), manifest.size()});
  appendChunk(out, kTraceChunk, replay::encodeTrace(r.trace));
  for (const FrameRecord& f : r.frames) {
    const std::size_t tiles = tileCount(r.options.width, r.options.height);  // always this many (0 where unknown)
    std::vector<std::uint8_t> payload(4 + f.png.size() + 4 * tiles);
    auto set32 = [&](std::size_t at, std::uint32_t v) {
      for (int i = 0; i < 4; ++i) payload[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
    };
    set32(0, f.tick);
    if (!f.png.empty()) std::memcpy(payload.data() + 4, f.png.data(), f.png.size());
    for (std::size_t i = 0; i < tiles && i < f.hdrTiles.size(); ++i) set32(4 + f.png.size() + 4 * i, f.hdrTiles[i]);
    appendChunk(out, kFrame, payload);
  }
  setLe(24, out.size(), 8);
  setLe(32, XXH3_64bits(out.data(), kHeaderSize - 8), 8);
  return out;
}

Result<Report> decodeReport(std::span<const std::uint8_t> b, std::string_view name) {
  auto fail = [&](std::size_t at, const std::string& what) {
    return badInput(fmt::format("{}: {} (at byte {})", name, what, at));
  };
  // ---- header: magic, byte order and version before the checksum, so that a newer file says so
  if (b.empty()) return badInput(fmt::format("{}: empty file, not a bug report", name));
  if (b.size() >= 4 && std::equal(replay::kTraceMagic.begin(), replay::kTraceMagic.begin() + 4, b.begin())) {
    return fail(0, "this is a trace (.rtrace), not a bug report: see `radiance trace info`");
  }
  if (b.size() < kHeaderSize) {
    if (b.size() >= kMagic.size() && !std::equal(kMagic.begin(), kMagic.end(), b.begin())) {
      return fail(0, "not a Radiance bug report (wrong magic bytes)");
    }
    return badInput(fmt::format("{}: truncated: {}, shorter than the {}-byte report header", name,
                                counted(b.size(), "byte"), kHeaderSize));
  }
  if (!std::equal(kMagic.begin(), kMagic.end(), b.begin())) {
    if (b[0] == kMagic[0] && b[1] == 'R' && b[2] == 'R' && b[3] == 'P') {
      return fail(0, "damaged magic bytes: the file was probably transferred in text mode (line endings changed)");
    }
    return fail(0, "not a Radiance bug report (wrong magic bytes)");
  }
  const std::uint32_t bom = static_cast<std::uint32_t>(getLe(b.data() + 8, 4));
  if (bom == 0x0D0C0B0Au) return fail(8, "report was written with big-endian byte order, which this build cannot read");
  if (bom != kByteOrderMark) return fail(8, fmt::format("bad byte-order mark {:#010x}", bom));
  const auto version = static_cast<std::uint16_t>(getLe(b.data() + 12, 2));
  if (version > kReportVersion) {
    return fail(12, fmt::format("report version {} is newer than this build reads (up to {}); update Radiance", version,
                                kReportVersion));
  }
  if (version == 0) return fail(12, "unknown report version 0");
  if (getLe(b.data() + 32, 8) != XXH3_64bits(b.data(), kHeaderSize - 8)) return fail(32, "header checksum mismatch (the file is damaged)");
  if (getLe(b.data() + 14, 2) != 0 || getLe(b.data() + 16, 4) != 0) return fail(14, "unknown header flags");
  const std::uint64_t chunkCount = getLe(b.data() + 20, 4);
  const std::uint64_t declared = getLe(b.data() + 24, 8);
  if (declared > b.size()) return fail(b.size(), fmt::format("truncated: header says {} bytes, file has {}", declared, b.size()));
  if (declared < b.size()) return fail(declared, fmt::format("{} unexpected bytes after the end of the report", b.size() - declared));
  if (chunkCount < 3 || chunkCount > kMaxFrames + 2) return fail(20, fmt::format("chunk count {} is impossible", chunkCount));

  // ---- chunks
  ChunkScan scan = scanChunks(b, kHeaderSize, chunkCount);
  if (!scan.ok()) return fail(scan.errorAt, scan.error);
  const std::vector<Chunk>& chunks = scan.chunks;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const std::uint32_t expected = i == 0 ? kManifest : i == 1 ? kTraceChunk : kFrame;
    if (chunks[i].type != expected) {
      return fail(chunks[i].offset, fmt::format("chunk '{}' where '{}' belongs (order: RMAN, TRCE, FRAM...)",
                                                fourccText(chunks[i].type), fourccText(expected)));
    }
  }
  if (chunks.size() != chunkCount) return fail(b.size(), fmt::format("header declares {} chunks, file holds {}", chunkCount, chunks.size()));

  // ---- manifest, trace, frames
  Report r;
  const Chunk& man = chunks[0];
  if (man.payload.size() > kMaxManifestBytes) return fail(man.offset, "the manifest is over 1 MiB");
  ChunkSizes sizes;
  if (auto s = readManifest({reinterpret_cast<const char*>(man.payload.data()), man.payload.size()}, name, r, sizes); !s) {
    return s.error();
  }
  if (r.frames.size() != chunks.size() - 2) {
    return fail(chunks[1].offset, fmt::format("the manifest lists {} frames, the file holds {} images", r.frames.size(), chunks.size() - 2));
  }
  auto trace = replay::decodeTrace(chunks[1].payload, fmt::format("{}: embedded trace", name));
  if (!trace) return trace.error();
  r.trace = std::move(*trace);
  if (sizes.traceTicks != r.trace.meta.ticks) {
    return fail(chunks[1].offset, fmt::format("the manifest says the embedded trace holds {} ticks, it holds {}",
                                              sizes.traceTicks, r.trace.meta.ticks));
  }
  // Ticks alike, another trace could still sit in its place (the frames' hashes would then blame the reporter's
  // device): the manifest's final hash names the one the frames were rendered from.
  if (sizes.traceFinalHash && *sizes.traceFinalHash != finalHash(r.trace)) {
    return fail(chunks[1].offset, fmt::format("the embedded trace ends in state {}, the manifest's trace in {}: it is "
                                              "not the trace the frames were rendered from",
                                              hex64(finalHash(r.trace)), hex64(*sizes.traceFinalHash)));
  }
  if (r.trace.meta.ticks > r.originalTicks) {
    return fail(chunks[1].offset, fmt::format("the embedded trace holds {} ticks, more than the {} of the trace it was "
                                              "cut from", r.trace.meta.ticks, r.originalTicks));
  }
  if (r.frames.back().tick > r.trace.meta.ticks) {
    return fail(chunks[1].offset, fmt::format("frame tick {} lies past the embedded trace's {} ticks",
                                              r.frames.back().tick, r.trace.meta.ticks));
  }
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const Chunk& c = chunks[i + 2];
    FrameRecord& f = r.frames[i];
    const std::size_t tiles = tileCount(r.options.width, r.options.height);
    if (c.payload.size() < 4 || getLe(c.payload.data(), 4) != f.tick || c.payload.size() - 4 < 4 * tiles ||
        c.payload.size() - 4 - 4 * tiles != sizes.pngBytes[i]) {
      return fail(c.offset, fmt::format("image {} does not match the manifest's frame at tick {}", i, f.tick));
    }
    const auto png = c.payload.subspan(4, static_cast<std::size_t>(sizes.pngBytes[i]));
    f.png.assign(png.begin(), png.end());
    f.hdrTiles.resize(tiles);
    for (std::size_t k = 0; k < tiles; ++k) {
      f.hdrTiles[k] = static_cast<std::uint32_t>(getLe(c.payload.data() + 4 + png.size() + 4 * k, 4));
    }
    auto pixels = decodePng(f.png, r.options.width, r.options.height);
    if (!pixels) return fail(c.offset, fmt::format("frame at tick {}: {}", f.tick, pixels.error().message));
    // The PNG is the reporter's display image, which its display_hash names: an image swapped or edited after the
    // report was made would otherwise be compared as if the reporter's GPU had drawn it.
    if (XXH3_64bits(pixels->data(), pixels->size()) != f.displayHash) {
      return fail(c.offset, fmt::format("frame at tick {}: the image does not match its display_hash (the report "
                                        "was altered)", f.tick));
    }
  }
  return r;
}

Result<Report> readReportFile(const std::string& path) {
  auto bytes = replay::readFileBytes(path, "a bug report", kMaxReportFileBytes);
  if (!bytes) return bytes.error();
  return decodeReport(*bytes, path);
}

Status writeReportFile(const std::string& path, const Report& report) {
  return replay::writeFileAtomically(path, encodeReport(report));
}

// ---- PNG ---------------------------------------------------------------------------------------------------------

namespace {
struct PngInput {
  std::span<const std::uint8_t> bytes;
  std::size_t at = 0;
};
void readFromSpan(png_structp png, png_bytep out, png_size_t length) {
  auto* in = static_cast<PngInput*>(png_get_io_ptr(png));
  if (in->bytes.size() - in->at < length) png_error(png, "truncated");
  std::memcpy(out, in->bytes.data() + in->at, length);
  in->at += length;
}
void quietWarning(png_structp, png_const_charp) {}
void errorExit(png_structp png, png_const_charp) { png_longjmp(png, 1); }

// The libpng calls alone: setjmp's frame holds nothing but pointers that never change after it, so a longjmp out of
// libpng leaves no local in doubt (and no destructor skipped: the vectors belong to the caller).
const char* readPng(png_structp png, png_infop info, PngInput* input, std::vector<std::uint8_t>* pixels,
                    std::vector<png_bytep>* rows, std::uint32_t width, std::uint32_t height) {
  if (setjmp(png_jmpbuf(png)) != 0) return "damaged PNG data";  // libpng reports errors by longjmp
  png_set_read_fn(png, input, readFromSpan);
  png_set_user_limits(png, frame::kMaxWidth, frame::kMaxHeight);
  png_read_info(png, info);
  if (png_get_image_width(png, info) != width || png_get_image_height(png, info) != height) {
    return "the PNG's size is not the report's";
  }
  if (png_get_bit_depth(png, info) != 8 || png_get_color_type(png, info) != PNG_COLOR_TYPE_RGB ||
      png_get_interlace_type(png, info) != PNG_INTERLACE_NONE) {
    return "the PNG is not 8-bit RGB";
  }
  pixels->resize(std::size_t{width} * height * 3);
  rows->resize(height);
  for (std::uint32_t y = 0; y < height; ++y) (*rows)[y] = pixels->data() + std::size_t{y} * width * 3;
  png_read_image(png, rows->data());
  png_read_end(png, nullptr);
  return nullptr;
}

}  // namespace

Result<std::vector<std::uint8_t>> decodePng(std::span<const std::uint8_t> bytes, std::uint32_t width, std::uint32_t height) {
  const auto bad = [](const char* why) { return badInput(fmt::format("frame image: {}", why)); };
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) return bad("not a PNG");
  // Deflate expands at most about 1032:1; a PNG that declares more pixels than its bytes can hold is refused before
  // anything of its size is allocated.
  const std::uint64_t raw = std::uint64_t{width} * height * 3 + height;
  if (raw > std::uint64_t{1100} * bytes.size() + 4096) return bad("the PNG is too small for its size");
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, errorExit, quietWarning);
  if (!png) return bad("libpng could not start");
  png_infop info = png_create_info_struct(png);
  std::vector<std::uint8_t> pixels;
  std::vector<png_bytep> rows;
  PngInput input{bytes};
  const char* why = info ? readPng(png, info, &input, &pixels, &rows, width, height) : "libpng could not start";
  png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  if (why) return bad(why);
  return pixels;
}

// ---- Trim --------------------------------------------------------------------------------------------------------

replay::Trace trimTrace(const replay::Trace& t, std::uint32_t lastTick) {
  replay::Trace out;
  const std::uint32_t n = std::min(lastTick, t.meta.ticks);
  out.meta = t.meta;
  out.meta.ticks = n;
  out.inputs.assign(t.inputs.begin(), t.inputs.begin() + n);
  out.hashes.assign(t.hashes.begin(), t.hashes.begin() + n);
  for (const replay::Keyframe& k : t.keyframes) {
    if (k.tick <= n) out.keyframes.push_back(k);
  }
  for (const replay::RenderEvent& e : t.events) {
    if (e.tick <= n) out.events.push_back(e);
  }
  return out;
}

}  // namespace rad::report
