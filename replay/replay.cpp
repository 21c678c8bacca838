// replay/replay.cpp — recording, verification, seeking and diffing of traces, and trace file IO.
#include <fmt/format.h>
#include <zstd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "base/text.h"

#include <unistd.h>

#include "replay.h"

namespace rad::replay {
namespace {

constexpr int kKeyframeCompressionLevel = 19;
constexpr std::uintmax_t kMaxTraceFileBytes = 256u << 20u;

}  // namespace

Keyframe encodeKeyframe(const sim::State& state) {
  const std::vector<std::uint8_t> raw = sim::serializeState(state);
  Keyframe k;
  k.tick = state.game.tick;
  k.rawSize = static_cast<std::uint32_t>(raw.size());
  k.compressed.resize(ZSTD_compressBound(raw.size()));
  const std::size_t n = ZSTD_compress(k.compressed.data(), k.compressed.size(), raw.data(), raw.size(),
                                      kKeyframeCompressionLevel);
  k.compressed.resize(ZSTD_isError(n) ? 0 : n);
  return k;
}

namespace {

std::vector<sim::Part> differingParts(const TickHashes& a, const TickHashes& b) {
  std::vector<sim::Part> parts;
  for (int p = 0; p < sim::kPartCount; ++p) {
    if (a.parts[p] != b.parts[p]) parts.push_back(static_cast<sim::Part>(p));
  }
  return parts;
}

}  // namespace

// ---- Trace -------------------------------------------------------------------------------------------------------

std::optional<std::string> checkRenderSetting(RenderSetting setting, float value) {
  if (!std::isfinite(value)) return "not a finite number";
  switch (setting) {
    case RenderSetting::Brightness:
      if (value >= 0.0f && value <= limits::kMaxBrightness) return std::nullopt;
      return fmt::format("brightness must be in 0..{}", limits::kMaxBrightness);
    case RenderSetting::Glow:
      if (value >= 0.0f && value <= limits::kMaxGlow) return std::nullopt;
      return fmt::format("glow must be in 0..{}", limits::kMaxGlow);
    case RenderSetting::Steps:
      if (value >= float(limits::kMinRaySteps) && value <= float(limits::kMaxRaySteps) && value == std::floor(value)) {
        return std::nullopt;
      }
      return fmt::format("steps must be an integer in {}..{}", limits::kMinRaySteps, limits::kMaxRaySteps);
  }
  return "unknown setting";
}

std::string_view renderSettingName(RenderSetting setting) {
  switch (setting) {
    case RenderSetting::Brightness: return "brightness";
    case RenderSetting::Glow: return "glow";
    case RenderSetting::Steps: return "steps";
  }
  return "?";
}

TickHashes tickHashes(const sim::StateHash& h) {
  TickHashes t{};
  t.whole = h.whole;
  for (int p = 0; p < sim::kPartCount; ++p) t.parts[p] = static_cast<std::uint16_t>(h.parts[p] & 0xffffu);
  return t;
}

sim::StartOptions startOptions(const Metadata& m) {
  return sim::StartOptions{m.seed, m.level, m.debrisCap, m.autoplay};
}

RenderSettings renderSettingsAt(const Trace& t, std::uint32_t tick) {
  RenderSettings s = t.meta.render;
  for (const RenderEvent& e : t.events) {
    if (e.tick > tick) break;
    switch (e.setting) {
      case RenderSetting::Brightness: s.brightness = e.value; break;
      case RenderSetting::Glow: s.glow = e.value; break;
      case RenderSetting::Steps: s.steps = static_cast<std::uint32_t>(e.value); break;
    }
  }
  return s;
}

// ---- Files -------------------------------------------------------------------------------------------------------

Result<std::vector<std::uint8_t>> readFileBytes(const std::string& path, std::string_view what, std::uintmax_t maxBytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return badInput(fmt::format("{}: no such file", path));
  if (std::filesystem::is_directory(status)) return badInput(fmt::format("{}: is a directory, not {}", path, what));
  if (!std::filesystem::is_regular_file(status)) return badInput(fmt::format("{}: not a regular file", path));
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return badInput(fmt::format("{}: cannot read size: {}", path, ec.message()));
  if (size > maxBytes) {
    return badInput(fmt::format("{}: {} bytes is far larger than {} (limit {} MiB)", path, size, what, maxBytes >> 20u));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return badInput(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (in.gcount() != static_cast<std::streamsize>(bytes.size())) return badInput(fmt::format("{}: read failed", path));
  return bytes;
}

Result<Trace> readTraceFile(const std::string& path) {
  auto bytes = readFileBytes(path, "a trace", kMaxTraceFileBytes);
  if (!bytes) return bytes.error();
  return decodeTrace(*bytes, path);
}

namespace {
// One write at a time holds the name (the commands write their files one after another); a lock-free flag and a
// fixed buffer, because a signal handler reads them.
char gTemporaryName[4096];
std::atomic<bool> gWritingTemporary{false};

struct TemporaryInProgress {
  explicit TemporaryInProgress(const std::string& name) {
    if (name.size() >= sizeof gTemporaryName || gWritingTemporary.load()) return;
    std::memcpy(gTemporaryName, name.c_str(), name.size() + 1);
    gWritingTemporary.store(true);
    held = true;
  }
  ~TemporaryInProgress() {
    if (held) gWritingTemporary.store(false);
  }
  bool held = false;
};
}  // namespace

const char* temporaryFileInProgress() { return gWritingTemporary.load() ? gTemporaryName : nullptr; }

Status writeFileAtomically(const std::string& path, std::span<const std::uint8_t> bytes) {
  std::error_code ec;
  const auto existing = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(existing) && !std::filesystem::is_regular_file(existing)) {
    // Renaming over a directory or a device (say /dev/null) would be wrong; refuse instead.
    return badInput(fmt::format("{}: exists and is not a regular file", path));
  }
  const std::string tmp = fmt::format("{}.tmp-{}", path, ::getpid());
  const TemporaryInProgress inProgress(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return badInput(fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      return environmentError(fmt::format("{}: write failed: {}", path, std::strerror(errno)));
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return badInput(fmt::format("{}: cannot write: {}", path, ec.message()));
  }
  return success();
}

Status writeTraceFile(const std::string& path, const Trace& trace) {
  return writeFileAtomically(path, encodeTrace(trace));
}

// ---- Record ------------------------------------------------------------------------------------------------------

Trace record(const Metadata& meta, const Script& script) {
  Trace t;
  t.meta = meta;
  t.inputs = script.inputs;
  t.inputs.resize(meta.ticks);
  t.events = script.events;
  t.hashes.reserve(meta.ticks);
  sim::State state = sim::makeInitialState(startOptions(meta));
  for (std::uint32_t i = 0; i < meta.ticks; ++i) {
    sim::step(state, t.inputs[i]);
    t.hashes.push_back(tickHashes(sim::hashState(state)));
    if (meta.keyframeInterval != 0 && state.game.tick % meta.keyframeInterval == 0) {
      t.keyframes.push_back(encodeKeyframe(state));
    }
  }
  return t;
}

Trace withDebrisCap(const Trace& trace, std::uint32_t cap) {
  if (cap == trace.meta.debrisCap) return trace;
  Metadata meta = trace.meta;
  meta.debrisCap = cap;
  return record(meta, Script{trace.inputs, trace.events});
}

// ---- Replay ------------------------------------------------------------------------------------------------------

std::string describe(const Divergence& d) {
  std::string parts;
  for (sim::Part p : d.parts) parts += fmt::format("{}{}", parts.empty() ? "" : ", ", sim::partName(p));
  if (parts.empty()) parts = "whole-state hash only";
  return fmt::format("first divergence at tick {} ({}): {}", d.tick, d.what, parts);
}

Result<VerifyReport> verify(const Trace& t, std::uint32_t lastTick) {
  VerifyReport report;
  sim::State state = sim::makeInitialState(startOptions(t.meta));
  std::size_t nextKeyframe = 0;
  for (std::uint32_t i = 0; i < std::min(t.meta.ticks, lastTick); ++i) {
    sim::step(state, t.inputs[i]);
    const sim::StateHash h = sim::hashState(state);
    report.ticksChecked = i + 1;
    report.finalHash = h.whole;
    const TickHashes now = tickHashes(h);
    if (now != t.hashes[i]) {
      report.divergence = Divergence{state.game.tick, differingParts(t.hashes[i], now), "hash"};
      return report;
    }
    if (nextKeyframe < t.keyframes.size() && t.keyframes[nextKeyframe].tick == state.game.tick) {
      auto recorded = decodeKeyframe(t.keyframes[nextKeyframe], t.meta.name);
      if (!recorded) return recorded.error();
      const sim::StateHash kh = sim::hashState(*recorded);
      if (kh.whole != h.whole) {
        report.divergence = Divergence{state.game.tick, differingParts(tickHashes(kh), now), "keyframe"};
        return report;
      }
      ++nextKeyframe;
      ++report.keyframesChecked;
    }
  }
  return report;
}

sim::State stateFromStart(const Trace& t, std::uint32_t tick) {
  sim::State state = sim::makeInitialState(startOptions(t.meta));
  for (std::uint32_t i = 0; i < tick && i < t.meta.ticks; ++i) sim::step(state, t.inputs[i]);
  return state;
}

Result<sim::State> stateAt(const Trace& t, std::uint32_t tick) {
  if (tick > t.meta.ticks) {
    return badInput(fmt::format("tick {} is past the end of the trace ({} ticks)", tick, t.meta.ticks));
  }
  const Keyframe* best = nullptr;
  for (const Keyframe& k : t.keyframes) {
    if (k.tick <= tick) best = &k;
  }
  if (best == nullptr) return stateFromStart(t, tick);
  auto state = decodeKeyframe(*best, t.meta.name);
  if (!state) return state.error();
  for (std::uint32_t i = best->tick; i < tick; ++i) sim::step(*state, t.inputs[i]);
  return state;
}

namespace {
std::string describeEvent(const RenderEvent* e) {
  return e ? fmt::format("{} {}", renderSettingName(e->setting), e->value) : std::string("no change");
}
}  // namespace

std::optional<std::string> firstEventDifference(const std::vector<RenderEvent>& a, const std::vector<RenderEvent>& b) {
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const RenderEvent* x = i < a.size() ? &a[i] : nullptr;
    const RenderEvent* y = i < b.size() ? &b[i] : nullptr;
    if (x && y && *x == *y) continue;
    // Events are in tick order: the earlier of the two is where the frames start to differ.
    if (x && y && x->tick != y->tick) (x->tick < y->tick ? y : x) = nullptr;
    const std::uint32_t tick = x ? x->tick : y->tick;
    return fmt::format("tick {}: {} vs {}", tick, describeEvent(x), describeEvent(y));
  }
  return std::nullopt;
}

DiffReport diff(const Trace& a, const Trace& b) {
  DiffReport r;
  auto note = [&](const char* field, const auto& x, const auto& y) {
    if (x != y) r.metadataDifferences.push_back(fmt::format("{}: {} vs {}", field, x, y));
  };
  // Quoted with their own quotes and backslashes escaped, so that a name holding " reads unambiguously, and control
  // characters as \xNN: a trace from elsewhere must not reach the terminal raw.
  const auto quoted = [](const std::string& name) {
    std::string out = "\"";
    for (char c : name) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    return withoutControls(out + "\"");
  };
  if (a.meta.name != b.meta.name) r.namesDiffer = fmt::format("{} vs {}", quoted(a.meta.name), quoted(b.meta.name));
  if (a.meta.keyframeInterval != b.meta.keyframeInterval) {
    r.keyframesDiffer = fmt::format("{} vs {}", a.meta.keyframeInterval, b.meta.keyframeInterval);
  }
  note("seed", a.meta.seed, b.meta.seed);
  note("level", a.meta.level + 1, b.meta.level + 1);  // numbered from 1, as record and play take it
  note("debris_cap", a.meta.debrisCap, b.meta.debrisCap);
  note("autoplay", a.meta.autoplay, b.meta.autoplay);
  note("ticks", a.meta.ticks, b.meta.ticks);
  note("render.brightness", a.meta.render.brightness, b.meta.render.brightness);
  note("render.glow", a.meta.render.glow, b.meta.render.glow);
  note("render.steps", a.meta.render.steps, b.meta.render.steps);
  r.firstEventDifference = firstEventDifference(a.events, b.events);
  r.commonTicks = std::min(a.meta.ticks, b.meta.ticks);
  r.lengthsDiffer = a.meta.ticks != b.meta.ticks;
  for (std::uint32_t i = 0; i < r.commonTicks; ++i) {
    if (a.inputs[i] != b.inputs[i]) {
      r.firstInputDifference = i;
      break;
    }
  }
  // Tick 0, the state before any tick, is no recorded hash but follows from the metadata (a seed, a level).
  const TickHashes startA = tickHashes(sim::hashState(stateFromStart(a, 0)));
  const TickHashes startB = tickHashes(sim::hashState(stateFromStart(b, 0)));
  if (startA != startB) {
    r.divergence = Divergence{0, differingParts(startA, startB), "initial state"};
    return r;
  }
  for (std::uint32_t i = 0; i < r.commonTicks; ++i) {
    if (a.hashes[i] != b.hashes[i]) {
      r.divergence = Divergence{i + 1, differingParts(a.hashes[i], b.hashes[i]), "hash"};
      break;
    }
  }
  return r;
}

}  // namespace rad::replay
