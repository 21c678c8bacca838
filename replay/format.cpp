// replay/format.cpp — the .rtrace container: encoding and the defensive decoder (docs/TRACE_FORMAT.md).
//
//   Layout ........... header (48 bytes), chunks (16-byte head, payload, 8-byte checksum), INDX chunk last
//   Encode ........... encodeTrace()
//   Decode ........... header checks, chunk scan, index cross-check, per-chunk payload decoders
//
// The decoder trusts nothing: every length is checked against the bytes present before anything is allocated, every
// chunk's checksum is verified, counts are cross-checked between chunks, and every failure names the byte offset.
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <xxhash.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "base/text.h"
#include "bytes.h"
#include "chunks.h"
#include "replay.h"

namespace rad::replay {
namespace {

// ---- Layout ------------------------------------------------------------------------------------------------------

// PNG-style magic: a high-bit byte catches 7-bit transfers, CR LF catches line-ending conversion, ^Z stops DOS `type`.
constexpr std::array<std::uint8_t, 8> kMagic = kTraceMagic;
constexpr std::uint32_t kByteOrderMark = 0x0A0B0C0Du;
constexpr std::size_t kHeaderSize = 48;
constexpr std::size_t kTickHashBytes = 8 + 2 * sim::kPartCount;
constexpr std::size_t kRenderEventBytes = 4 + 1 + 4;
constexpr std::size_t kIndexEntryBytes = 4 + 8 + 8 + 4;
constexpr std::size_t kMaxMetadataBytes = 64 * 1024;
constexpr std::size_t kMaxStateBytes = 2048 + 4 + sizeof(sim::Particle) * sim::kMaxDebrisCap;

constexpr std::uint32_t kMeta = fourcc("META");
constexpr std::uint32_t kInputs = fourcc("INPT");
constexpr std::uint32_t kHashes = fourcc("HASH");
constexpr std::uint32_t kEvents = fourcc("RSET");
constexpr std::uint32_t kKeyframe = fourcc("KEYF");
constexpr std::uint32_t kIndex = fourcc("INDX");

// ---- Encode ------------------------------------------------------------------------------------------------------

nlohmann::json metadataObject(const Metadata& m) {
  return {
      {"name", m.name},
      {"seed", m.seed},
      {"level", m.level},
      {"debris_cap", m.debrisCap},
      {"autoplay", m.autoplay},
      {"tick_rate", m.tickRate},
      {"ticks", m.ticks},
      {"keyframe_interval", m.keyframeInterval},
      {"render", {{"brightness", m.render.brightness}, {"glow", m.render.glow}, {"steps", m.render.steps}}},
      {"recorded_by",
       {{"version", m.recordedBy.version},
        {"compiler", m.recordedBy.compiler},
        {"flags", m.recordedBy.flags},
        {"build_type", m.recordedBy.buildType},
        {"machine", m.recordedBy.machine}}},
  };
}

std::vector<std::uint8_t> encodeInputs(const std::vector<sim::Input>& inputs) {
  // Run-length pairs (ticks, button mask): an autoplay run is a handful of bytes.
  ByteWriter w;
  std::vector<std::pair<std::uint64_t, std::uint16_t>> runs;
  for (const sim::Input& in : inputs) {
    if (!runs.empty() && runs.back().second == in.buttons) {
      runs.back().first += 1;
    } else {
      runs.emplace_back(1, in.buttons);
    }
  }
  w.u32(static_cast<std::uint32_t>(runs.size()));
  for (const auto& [length, mask] : runs) {
    w.varint(length);
    w.varint(mask);
  }
  return std::move(w.data());
}

struct ChunkRecord {
  std::uint32_t type;
  std::uint64_t offset;
  std::uint64_t length;
  std::uint32_t tick;
};

void writeChunk(ByteWriter& w, std::vector<ChunkRecord>& index, std::uint32_t type, std::span<const std::uint8_t> payload,
                std::uint32_t tick = 0) {
  index.push_back({type, w.size(), payload.size(), tick});
  appendChunk(w.data(), type, payload);
}

}  // namespace

std::vector<std::uint8_t> encodeTrace(const Trace& t) {
  ByteWriter w;
  w.bytes(kMagic);
  w.u32(kByteOrderMark);
  w.u16(kContainerVersion);
  w.u16(static_cast<std::uint16_t>(sim::kSimSemanticsVersion));
  w.u32(0);  // flags
  const std::uint32_t chunkCount = 4u + static_cast<std::uint32_t>(t.keyframes.size()) + 1u;
  w.u32(chunkCount);
  const std::size_t indexOffsetAt = w.size();
  w.u64(0);  // index offset, patched below
  const std::size_t fileSizeAt = w.size();
  w.u64(0);  // file size, patched below
  w.u64(0);  // header checksum, patched below

  std::vector<ChunkRecord> index;
  writeChunk(w, index, kMeta, [&] {
    const std::string text = metadataObject(t.meta).dump();
    return std::vector<std::uint8_t>(text.begin(), text.end());
  }());
  writeChunk(w, index, kInputs, encodeInputs(t.inputs));
  {
    ByteWriter h;
    for (const TickHashes& th : t.hashes) {
      h.u64(th.whole);
      for (std::uint16_t p : th.parts) h.u16(p);
    }
    writeChunk(w, index, kHashes, h.data());
  }
  {
    ByteWriter e;
    e.u32(static_cast<std::uint32_t>(t.events.size()));
    for (const RenderEvent& ev : t.events) {
      e.u32(ev.tick);
      e.u8(static_cast<std::uint8_t>(ev.setting));
      e.f32(ev.value);
    }
    writeChunk(w, index, kEvents, e.data());
  }
  for (const Keyframe& k : t.keyframes) {
    ByteWriter kf;
    kf.u32(k.tick);
    kf.u32(k.rawSize);
    kf.bytes(k.compressed);
    writeChunk(w, index, kKeyframe, kf.data(), k.tick);
  }
  const std::size_t indexOffset = w.size();
  {
    ByteWriter ix;
    ix.u32(static_cast<std::uint32_t>(index.size()));
    for (const ChunkRecord& r : index) {
      ix.u32(r.type);
      ix.u64(r.offset);
      ix.u64(r.length);
      ix.u32(r.tick);
    }
    std::vector<ChunkRecord> ignored;
    writeChunk(w, ignored, kIndex, ix.data());
  }
  w.patchU64(indexOffsetAt, indexOffset);
  w.patchU64(fileSizeAt, w.size());
  w.patchU64(kHeaderSize - 8, XXH3_64bits(w.data().data(), kHeaderSize - 8));
  return std::move(w.data());
}

// ---- Decode ------------------------------------------------------------------------------------------------------

namespace {

// A keyframe's state, or what is wrong with its bytes ("keyframe at tick 600 does not decompress").
Result<sim::State> keyframeState(const Keyframe& k) {
  const unsigned long long declared = ZSTD_getFrameContentSize(k.compressed.data(), k.compressed.size());
  if (declared != k.rawSize) return badInput(fmt::format("keyframe at tick {} is damaged (bad compressed frame)", k.tick));
  std::vector<std::uint8_t> raw(k.rawSize);
  const std::size_t got = ZSTD_decompress(raw.data(), raw.size(), k.compressed.data(), k.compressed.size());
  if (ZSTD_isError(got) || got != k.rawSize) {
    return badInput(fmt::format("keyframe at tick {} does not decompress", k.tick));
  }
  auto state = sim::deserializeState(raw);
  if (!state || state->game.tick != k.tick) {
    return badInput(fmt::format("keyframe at tick {} holds an invalid state", k.tick));
  }
  return std::move(*state);
}

class Decoder {
 public:
  Decoder(std::span<const std::uint8_t> bytes, std::string_view name) : bytes_(bytes), name_(name) {}

  Result<Trace> run() {
    if (auto s = header(); !s) return s.error();
    if (auto s = scanChunks(); !s) return s.error();
    if (auto s = checkIndex(); !s) return s.error();
    Trace t;
    if (auto s = metadata(t); !s) return s.error();
    if (auto s = hashes(t); !s) return s.error();
    if (auto s = inputs(t); !s) return s.error();
    if (auto s = events(t); !s) return s.error();
    if (auto s = keyframes(t); !s) return s.error();
    return t;
  }

 private:
  template <typename... Args>
  Error fail(std::size_t offset, fmt::format_string<Args...> f, Args&&... args) const {
    return badInput(fmt::format("{}: {} (at byte {})", name_, fmt::format(f, std::forward<Args>(args)...), offset));
  }
  template <typename... Args>
  Error fail(fmt::format_string<Args...> f, Args&&... args) const {
    return badInput(fmt::format("{}: {}", name_, fmt::format(f, std::forward<Args>(args)...)));
  }

  Status header() {
    if (bytes_.empty()) return fail("empty file, not a trace");
    // A short file is a truncated trace only if it starts as one: a few bytes of text are no trace at all.
    const std::size_t lead = std::min(bytes_.size(), kMagic.size());
    if (bytes_.size() < kHeaderSize && std::equal(kMagic.begin(), kMagic.begin() + lead, bytes_.begin())) {
      return fail("truncated: {}, shorter than the {}-byte trace header", counted(bytes_.size(), "byte"), kHeaderSize);
    }
    if (bytes_.size() < kMagic.size()) return fail(0, "not a Radiance trace (wrong magic bytes)");
    if (!std::equal(kMagic.begin(), kMagic.end(), bytes_.begin())) {
      if (bytes_[0] == kMagic[0] && bytes_[1] == 'R' && bytes_[2] == 'T' && bytes_[3] == 'R') {
        return fail(0, "damaged magic bytes: the file was probably transferred in text mode (line endings changed)");
      }
      if (bytes_.size() >= 4 && std::equal(kReportMagic.begin(), kReportMagic.begin() + 4, bytes_.begin())) {
        return fail(0, "this is a bug report (.rreport), not a trace: `radiance report extract` writes its trace");
      }
      return fail(0, "not a Radiance trace (wrong magic bytes)");
    }
    ByteReader r(bytes_.subspan(8, kHeaderSize - 8), 8);
    const std::uint32_t bom = r.u32();
    if (bom == 0x0D0C0B0Au) return fail(8, "trace was written with big-endian byte order, which this build cannot read");
    if (bom != kByteOrderMark) return fail(8, "bad byte-order mark {:#010x}", bom);
    const std::uint16_t container = r.u16();
    if (container > kContainerVersion) {
      return fail(12, "container version {} is newer than this build reads (up to {}); update Radiance", container,
                  kContainerVersion);
    }
    if (container == 0) return fail(12, "unknown container version 0");
    const std::uint16_t simVersion = r.u16();
    const std::uint32_t flags = r.u32();
    chunkCount_ = r.u32();
    indexOffset_ = r.u64();
    const std::uint64_t declaredSize = r.u64();
    const std::uint64_t checksum = r.u64();
    if (checksum != XXH3_64bits(bytes_.data(), kHeaderSize - 8)) return fail(40, "header checksum mismatch");
    if (simVersion != sim::kSimSemanticsVersion) {
      return fail(14, "sim-semantics version {}; this build replays version {} only", simVersion,
                  sim::kSimSemanticsVersion);
    }
    if (flags != 0) return fail(16, "unknown header flags {:#x}", flags);
    if (declaredSize != bytes_.size()) {
      if (declaredSize > bytes_.size()) {
        return fail(bytes_.size(), "truncated: header says {} bytes, file has {}", declaredSize, bytes_.size());
      }
      return fail(declaredSize, "{} unexpected bytes after the end of the trace", bytes_.size() - declaredSize);
    }
    return success();
  }

  Status scanChunks() {
    ChunkScan scan = replay::scanChunks(bytes_, kHeaderSize, chunkCount_);
    if (!scan.ok()) return fail(scan.errorAt, "{}", scan.error);
    chunks_ = std::move(scan.chunks);
    if (chunks_.size() != chunkCount_) {
      return fail(bytes_.size(), "header declares {} chunks, file holds {}", chunkCount_, chunks_.size());
    }
    return success();
  }

  Status checkIndex() {
    if (chunks_.size() < 5 || chunks_[0].type != kMeta || chunks_[1].type != kInputs || chunks_[2].type != kHashes ||
        chunks_[3].type != kEvents || chunks_.back().type != kIndex) {
      return fail(kHeaderSize, "chunks are not in the order META, INPT, HASH, RSET, KEYF..., INDX");
    }
    for (std::size_t i = 4; i + 1 < chunks_.size(); ++i) {
      if (chunks_[i].type != kKeyframe) {
        return fail(chunks_[i].offset, "unexpected chunk '{}' among keyframes", fourccText(chunks_[i].type));
      }
    }
    const Chunk& ix = chunks_.back();
    if (ix.offset != indexOffset_) return fail(24, "index offset {} does not point at the index", indexOffset_);
    ByteReader r(ix.payload, ix.payloadOffset());
    const std::uint32_t n = r.u32();
    if (r.failed() || n != chunks_.size() - 1 || r.remaining() != std::size_t{n} * kIndexEntryBytes) {
      return fail(ix.payloadOffset(), "index lists {} chunks, file holds {}", n, chunks_.size() - 1);
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::size_t at = r.offset();
      const std::uint32_t type = r.u32();
      const std::uint64_t offset = r.u64();
      const std::uint64_t length = r.u64();
      const std::uint32_t tick = r.u32();
      const Chunk& c = chunks_[i];
      if (type != c.type || offset != c.offset || length != c.payload.size()) {
        return fail(at, "index entry {} does not match chunk '{}' at byte {}", i, fourccText(c.type), c.offset);
      }
      indexTicks_.push_back(tick);
    }
    return success();
  }

  Status metadata(Trace& t) {
    const Chunk& c = chunks_[0];
    if (c.payload.size() > kMaxMetadataBytes) return fail(c.offset, "metadata is {} bytes, over the 64 KiB limit", c.payload.size());
    const std::string_view text(reinterpret_cast<const char*>(c.payload.data()), c.payload.size());
    if (!shallowJson(text)) return fail(c.payloadOffset(), "metadata JSON is nested too deeply");
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) return fail(c.payloadOffset(), "metadata is not a JSON object");

    const std::size_t at = c.payloadOffset();
    auto unsignedField = [&](const nlohmann::json& o, const char* key, std::uint64_t lo, std::uint64_t hi,
                             std::uint64_t& out) -> Status {
      const auto it = o.find(key);
      if (it == o.end() || !it->is_number_unsigned()) return fail(at, "metadata field '{}' missing or not an unsigned integer", key);
      out = it->get<std::uint64_t>();
      if (out < lo || out > hi) return fail(at, "metadata field '{}' = {} is outside {}..{}", key, out, lo, hi);
      return success();
    };
    auto stringField = [&](const nlohmann::json& o, const char* key, std::string& out) -> Status {
      const auto it = o.find(key);
      if (it == o.end() || !it->is_string()) return fail(at, "metadata field '{}' missing or not a string", key);
      out = it->get<std::string>();
      return success();
    };
    auto floatField = [&](const nlohmann::json& o, const char* key, RenderSetting s, float& out) -> Status {
      const auto it = o.find(key);
      if (it == o.end() || !it->is_number()) return fail(at, "metadata field 'render.{}' missing or not a number", key);
      out = static_cast<float>(it->get<double>());
      if (auto why = checkRenderSetting(s, out)) return fail(at, "metadata field 'render.{}': {}", key, *why);
      return success();
    };

    Metadata& m = t.meta;
    std::uint64_t v = 0;
    if (auto s = stringField(j, "name", m.name); !s) return s;
    if (auto s = unsignedField(j, "seed", 0, UINT64_MAX, m.seed); !s) return s;
    if (auto s = unsignedField(j, "level", 0, sim::kLevelCount - 1, v); !s) return s;
    m.level = static_cast<std::uint32_t>(v);
    if (auto s = unsignedField(j, "debris_cap", sim::kMinDebrisCap, sim::kMaxDebrisCap, v); !s) return s;
    m.debrisCap = static_cast<std::uint32_t>(v);
    if (auto s = unsignedField(j, "tick_rate", sim::kTicksPerSecond, sim::kTicksPerSecond, v); !s) return s;
    m.tickRate = static_cast<std::uint32_t>(v);
    if (auto s = unsignedField(j, "ticks", 0, kMaxTicks, v); !s) return s;
    m.ticks = static_cast<std::uint32_t>(v);
    if (auto s = unsignedField(j, "keyframe_interval", 0, kMaxTicks, v); !s) return s;
    m.keyframeInterval = static_cast<std::uint32_t>(v);
    const auto autoplay = j.find("autoplay");
    if (autoplay == j.end() || !autoplay->is_boolean()) return fail(at, "metadata field 'autoplay' missing or not a boolean");
    m.autoplay = autoplay->get<bool>();

    const auto render = j.find("render");
    if (render == j.end() || !render->is_object()) return fail(at, "metadata field 'render' missing or not an object");
    if (auto s = floatField(*render, "brightness", RenderSetting::Brightness, m.render.brightness); !s) return s;
    if (auto s = floatField(*render, "glow", RenderSetting::Glow, m.render.glow); !s) return s;
    if (auto s = unsignedField(*render, "steps", limits::kMinRaySteps, limits::kMaxRaySteps, v); !s) return s;
    m.render.steps = static_cast<std::uint32_t>(v);

    const auto by = j.find("recorded_by");
    if (by == j.end() || !by->is_object()) return fail(at, "metadata field 'recorded_by' missing or not an object");
    if (auto s = stringField(*by, "version", m.recordedBy.version); !s) return s;
    if (auto s = stringField(*by, "compiler", m.recordedBy.compiler); !s) return s;
    if (auto s = stringField(*by, "flags", m.recordedBy.flags); !s) return s;
    if (auto s = stringField(*by, "build_type", m.recordedBy.buildType); !s) return s;
    if (auto s = stringField(*by, "machine", m.recordedBy.machine); !s) return s;
    return success();
  }

  Status hashes(Trace& t) {
    const Chunk& c = chunks_[2];
    // This check bounds every per-tick allocation below by the file's own size.
    if (c.payload.size() != std::size_t{t.meta.ticks} * kTickHashBytes) {
      return fail(c.offset, "hash chunk holds {} bytes; {} ticks need {}", c.payload.size(), t.meta.ticks,
                  std::size_t{t.meta.ticks} * kTickHashBytes);
    }
    ByteReader r(c.payload, c.payloadOffset());
    t.hashes.resize(t.meta.ticks);
    for (TickHashes& h : t.hashes) {
      h.whole = r.u64();
      for (std::uint16_t& p : h.parts) p = r.u16();
    }
    return success();
  }

  Status inputs(Trace& t) {
    const Chunk& c = chunks_[1];
    ByteReader r(c.payload, c.payloadOffset());
    const std::uint32_t runs = r.u32();
    if (r.failed() || runs > t.meta.ticks || runs > c.payload.size()) {
      return fail(c.payloadOffset(), "input chunk declares {} runs for {} ticks", runs, t.meta.ticks);
    }
    t.inputs.reserve(t.meta.ticks);
    for (std::uint32_t i = 0; i < runs; ++i) {
      const std::size_t at = r.offset();
      const std::uint64_t length = r.varint();
      const std::uint64_t mask = r.varint();
      if (r.failed()) return fail(at, "truncated input run {}", i);
      if (length == 0) return fail(at, "input run {} is 0 ticks long (every run covers at least one tick)", i);
      if (length > t.meta.ticks - t.inputs.size()) {
        return fail(at, "input run {} of {} ticks overruns the trace's {} ticks", i, length, t.meta.ticks);
      }
      if (mask & ~std::uint64_t{sim::kKnownButtons}) return fail(at, "input run {} has unknown buttons {:#x}", i, mask);
      t.inputs.insert(t.inputs.end(), static_cast<std::size_t>(length), sim::Input{static_cast<std::uint16_t>(mask)});
    }
    if (r.remaining() != 0) return fail(r.offset(), "{} stray bytes after the input runs", r.remaining());
    if (t.inputs.size() != t.meta.ticks) {
      return fail(c.offset, "inputs cover {} ticks, metadata says {}", t.inputs.size(), t.meta.ticks);
    }
    return success();
  }

  Status events(Trace& t) {
    const Chunk& c = chunks_[3];
    ByteReader r(c.payload, c.payloadOffset());
    const std::uint32_t n = r.u32();
    if (r.failed() || r.remaining() != std::size_t{n} * kRenderEventBytes) {
      return fail(c.payloadOffset(), "render-event chunk declares {} events in {} bytes", n, c.payload.size());
    }
    t.events.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::size_t at = r.offset();
      RenderEvent e{};
      e.tick = r.u32();
      const std::uint8_t setting = r.u8();
      e.value = r.f32();
      if (setting >= kRenderSettingCount) return fail(at, "render event {} has unknown setting {}", i, setting);
      e.setting = static_cast<RenderSetting>(setting);
      if (e.tick > t.meta.ticks || (!t.events.empty() && e.tick < t.events.back().tick)) {
        return fail(at, "render event {} at tick {} is out of order or past the end", i, e.tick);
      }
      if (auto why = checkRenderSetting(e.setting, e.value)) return fail(at, "render event {}: {}", i, *why);
      t.events.push_back(e);
    }
    return success();
  }

  Status keyframes(Trace& t) {
    for (std::size_t i = 4; i + 1 < chunks_.size(); ++i) {
      const Chunk& c = chunks_[i];
      ByteReader r(c.payload, c.payloadOffset());
      Keyframe k;
      k.tick = r.u32();
      k.rawSize = r.u32();
      if (r.failed()) return fail(c.payloadOffset(), "truncated keyframe header");
      if (k.tick == 0 || k.tick > t.meta.ticks || (!t.keyframes.empty() && k.tick <= t.keyframes.back().tick)) {
        return fail(c.payloadOffset(), "keyframe at tick {} is out of order or past the end", k.tick);
      }
      if (k.tick != indexTicks_[i]) return fail(c.payloadOffset(), "keyframe tick {} disagrees with the index", k.tick);
      // The recorder keeps one at every multiple of the interval: any other tick is a damaged or edited file.
      const std::uint32_t expected = t.meta.keyframeInterval * static_cast<std::uint32_t>(t.keyframes.size() + 1);
      if (t.meta.keyframeInterval == 0 || k.tick != expected) {
        return fail(c.payloadOffset(), "keyframe at tick {} where keyframe_interval {} puts {}", k.tick,
                    t.meta.keyframeInterval, t.meta.keyframeInterval == 0 ? std::string("none")
                                                                         : fmt::format("one at tick {}", expected));
      }
      if (k.rawSize > kMaxStateBytes) return fail(c.payloadOffset(), "keyframe claims {} bytes of state", k.rawSize);
      const auto rest = r.take(r.remaining());
      k.compressed.assign(rest.begin(), rest.end());
      // Decoded here, where the file's name and the offset are known, so that every command (info and diff too, which
      // never seek) refuses a damaged keyframe alike.
      auto state = keyframeState(k);
      if (!state) return fail(c.payloadOffset(), "{}", state.error().message);
      // A keyframe is a copy of the state its tick's hash was taken of; one that is not would make a seek (dump, render)
      // show a state the trace never had.
      if (sim::hashState(*state).whole != t.hashes[k.tick - 1].whole) {
        return fail(c.payloadOffset(), "keyframe at tick {} is not the state whose hash is recorded for that tick",
                    k.tick);
      }
      t.keyframes.push_back(std::move(k));
    }
    const std::uint32_t expected = t.meta.keyframeInterval == 0 ? 0 : t.meta.ticks / t.meta.keyframeInterval;
    if (t.keyframes.size() != expected) {
      return fail(chunks_.back().offset, "{} keyframes where keyframe_interval {} over {} ticks puts {}",
                  t.keyframes.size(), t.meta.keyframeInterval, t.meta.ticks, expected);
    }
    return success();
  }

  std::span<const std::uint8_t> bytes_;
  std::string_view name_;
  std::uint32_t chunkCount_ = 0;
  std::uint64_t indexOffset_ = 0;
  std::vector<Chunk> chunks_;
  std::vector<std::uint32_t> indexTicks_;
};

}  // namespace

Result<Trace> decodeTrace(std::span<const std::uint8_t> bytes, std::string_view name) {
  return Decoder(bytes, name).run();
}

Result<sim::State> decodeKeyframe(const Keyframe& k, std::string_view name) {
  auto state = keyframeState(k);
  if (!state) return badInput(fmt::format("{}: {}", name, state.error().message));
  return state;
}

std::string metadataJson(const Metadata& m) { return metadataObject(m).dump(); }

}  // namespace rad::replay
