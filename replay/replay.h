// replay/replay.h — traces: record, read, write, verify, seek and diff (docs/RULES.md, "Traces"). Public interface of `radiance_replay`.
//
//   Trace ............ the in-memory form of an .rtrace file
//   Files ............ encode/decode and file IO (docs/TRACE_FORMAT.md is the byte-level description)
//   Scripts .......... `TICK ACTION [ARG]` input scripts
//   Record ........... simulate from a seed and inputs into a Trace
//   Replay ........... verify every tick, seek through keyframes, diff two traces
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/limits.h"
#include "base/result.h"
#include "sim/sim.h"

namespace rad::replay {

// ---- Trace -------------------------------------------------------------------------------------------------------

inline constexpr std::uint16_t kContainerVersion = 1;
inline constexpr std::uint32_t kDefaultKeyframeInterval = limits::kDefaultKeyframeInterval;
inline constexpr std::uint32_t kMaxTicks = limits::kMaxTicks;

// Render settings a trace carries: initial values in the metadata, changes as timed events.
struct RenderSettings {
  float brightness = limits::kDefaultBrightness;
  float glow = limits::kDefaultGlow;
  std::uint32_t steps = limits::kDefaultRaySteps;
  bool operator==(const RenderSettings&) const = default;
};
enum class RenderSetting : std::uint8_t { Brightness = 0, Glow = 1, Steps = 2 };
inline constexpr int kRenderSettingCount = 3;
struct RenderEvent {
  std::uint32_t tick;  // takes effect for frames rendered from the state after `tick` ticks onwards
  RenderSetting setting;
  float value;
  bool operator==(const RenderEvent&) const = default;
};
// Range check for one setting value (limits in base/limits.h); nothing when valid, else what is wrong.
std::optional<std::string> checkRenderSetting(RenderSetting setting, float value);
std::string_view renderSettingName(RenderSetting setting);

struct BuildInfo {
  std::string version, compiler, flags, buildType, machine;
  bool operator==(const BuildInfo&) const = default;
};

struct Metadata {
  std::string name;
  std::uint64_t seed = 1;
  std::uint32_t level = 0;
  std::uint32_t debrisCap = sim::kDefaultDebrisCap;
  bool autoplay = false;
  std::uint32_t tickRate = sim::kTicksPerSecond;
  std::uint32_t ticks = 0;
  std::uint32_t keyframeInterval = kDefaultKeyframeInterval;
  RenderSettings render;
  BuildInfo recordedBy;
};

// The hashes recorded after each tick: the whole-state hash in full, each part's hash truncated to 16 bits (enough to
// name the part that diverged; the whole hash is what proves equality).
struct TickHashes {
  std::uint64_t whole;
  std::uint16_t parts[sim::kPartCount];
  bool operator==(const TickHashes&) const = default;
};
TickHashes tickHashes(const sim::StateHash& h);

// A keyframe: the canonical state bytes after `tick` ticks, zstd-compressed; decoded only when a reader seeks.
struct Keyframe {
  std::uint32_t tick;
  std::uint32_t rawSize;
  std::vector<std::uint8_t> compressed;
};

struct Trace {
  Metadata meta;
  std::vector<sim::Input> inputs;   // inputs[i] drives tick i (state i -> state i+1)
  std::vector<TickHashes> hashes;   // hashes[i]: the state after tick i+1
  std::vector<Keyframe> keyframes;  // ascending tick
  std::vector<RenderEvent> events;  // ascending tick
};

sim::StartOptions startOptions(const Metadata& meta);
// The metadata as the META chunk stores it: JSON text (`trace info --json` builds on it).
std::string metadataJson(const Metadata& meta);
RenderSettings renderSettingsAt(const Trace& trace, std::uint32_t tick);

// ---- Files -------------------------------------------------------------------------------------------------------

// The file's bytes. Deterministic: the same Trace always gives the same bytes.
std::vector<std::uint8_t> encodeTrace(const Trace& trace);
// Checks every length against the data before allocating and every checksum; `name` prefixes error messages.
Result<Trace> decodeTrace(std::span<const std::uint8_t> bytes, std::string_view name);
Result<sim::State> decodeKeyframe(const Keyframe& keyframe, std::string_view name);
Keyframe encodeKeyframe(const sim::State& state);

// A whole regular file (refusing a directory, a device or anything over maxBytes); `what` names the expected
// content in messages ("a trace").
Result<std::vector<std::uint8_t>> readFileBytes(const std::string& path, std::string_view what, std::uintmax_t maxBytes);
Result<Trace> readTraceFile(const std::string& path);
// Writes through a temporary file and a rename, so a failed write never leaves a half-written trace behind.
Status writeFileAtomically(const std::string& path, std::span<const std::uint8_t> bytes);
// The temporary file writeFileAtomically is writing now, or null: a process ended mid-write (a second Ctrl-C) removes
// it, so that nothing half-written stays behind. Safe to read from a signal handler.
const char* temporaryFileInProgress();
Status writeTraceFile(const std::string& path, const Trace& trace);

// ---- Scripts -----------------------------------------------------------------------------------------------------

struct Script {
  std::vector<sim::Input> inputs;  // one per tick
  std::vector<RenderEvent> events;
};
// Parses `TICK ACTION [ARG]` lines ('#' starts a comment) for a run of `ticks` ticks.
Result<Script> parseScript(std::string_view text, std::string_view name, std::uint32_t ticks);
Result<Script> readScriptFile(const std::string& path, std::uint32_t ticks);
// Every action a script understands, for help texts and error messages.
std::string scriptActions();

// ---- Record ------------------------------------------------------------------------------------------------------

// `meta.ticks` and `script.inputs.size()` must agree.
Trace record(const Metadata& meta, const Script& script);
// The same inputs re-simulated with another debris cap. The debris draws from its own RNG stream, so balls and
// bricks play out exactly as recorded; only the debris differs. Returns the trace unchanged when the cap is its own.
Trace withDebrisCap(const Trace& trace, std::uint32_t cap);

// ---- Replay ------------------------------------------------------------------------------------------------------

struct Divergence {
  std::uint32_t tick = 0;          // the first tick that differs: the state after this many ticks (0: the start)
  std::vector<sim::Part> parts;    // the parts whose hashes differ there
  std::string what;                // "hash", "keyframe" or (a diff of two traces only) "initial state"
};
std::string describe(const Divergence& d);

struct VerifyReport {
  std::uint32_t ticksChecked = 0;
  std::uint32_t keyframesChecked = 0;
  std::optional<Divergence> divergence;
  std::uint64_t finalHash = 0;
};
// Re-simulates from tick 0, compares the hash of every tick and the bytes of every keyframe, up to `lastTick` (the
// whole trace unless given: a command that renders up to a tick need not simulate the hours after it).
Result<VerifyReport> verify(const Trace& trace, std::uint32_t lastTick = kMaxTicks);

// The state after `tick` ticks, starting from the nearest keyframe at or before it.
Result<sim::State> stateAt(const Trace& trace, std::uint32_t tick);
// The same, always from tick 0 (the reference that seeking must equal).
sim::State stateFromStart(const Trace& trace, std::uint32_t tick);

struct DiffReport {
  std::vector<std::string> metadataDifferences;
  // The name: a label, reported but not a difference (a re-recording of the same game under another name is the same
  // game).
  std::optional<std::string> namesDiffer;
  // The keyframe interval, likewise: how often the file stores a seek point, not what happens ("600 vs 0").
  std::optional<std::string> keyframesDiffer;
  std::optional<std::uint32_t> firstInputDifference;  // first tick whose inputs differ
  std::optional<Divergence> divergence;  // first tick whose recorded hashes differ
  // The first timed render-setting change that differs ("tick 900: brightness 2 vs no change"): the states stay
  // the same, the frames do not.
  std::optional<std::string> firstEventDifference;
  std::uint32_t commonTicks = 0;
  bool lengthsDiffer = false;
  bool identical() const {
    return metadataDifferences.empty() && !firstInputDifference && !divergence && !firstEventDifference && !lengthsDiffer;
  }
};
DiffReport diff(const Trace& a, const Trace& b);
std::optional<std::string> firstEventDifference(const std::vector<RenderEvent>& a, const std::vector<RenderEvent>& b);

}  // namespace rad::replay
