// tools/bench/reference.cpp — the deterministic benchmark (reference.h): frame hashes, the reference list's format,
// its lookup and the check, and the generator's cross-check against the CPU reference.
//
//   Frame hashes ..... strict mode hashes every measured frame
//   Format ........... parse and write the text list
//   Check ............ lookup by settings, applicability, frame-by-frame comparison, the summary lines, JSON
//   Generator ........ the result as a list; the GPU list's cross-check on one frame in 50
#include "reference.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <xxhash.h>

#include "bench.h"
#include "reference_json.h"
#include "render_with_hooks.h"

namespace rad::bench {

// ---- Frame hashes ------------------------------------------------------------------------------------------------

bool hashesFrames(const Settings& s) { return s.accuracy == frame::Accuracy::Strict; }

void recordFrameHash(BenchResult& r, std::uint32_t run, const frame::Frame& f) {
  if (!hashesFrames(r.settings)) return;
  r.frameHashes.push_back({run, f.tick, frame::hashHdr(f), frame::hashDisplay(f)});
}

// ---- Format ------------------------------------------------------------------------------------------------------

namespace {

constexpr std::string_view kMagic = "radiance-reference";
constexpr std::uint32_t kVersion = 1;

std::string hex(std::uint64_t v) { return fmt::format("{:#018x}", v); }

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

template <typename T>
bool parseNumber(std::string_view s, T& out, int base = 10) {
  if (base == 16) {
    if (s.size() < 3 || s[0] != '0' || (s[1] != 'x' && s[1] != 'X')) return false;
    s.remove_prefix(2);
  }
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out, base);
  return ec == std::errc{} && end == s.data() + s.size();
}

bool parseSize(std::string_view s, std::uint32_t& w, std::uint32_t& h) {
  const std::size_t x = s.find('x');
  return x != std::string_view::npos && parseNumber(s.substr(0, x), w) && parseNumber(s.substr(x + 1), h);
}

}  // namespace

Result<ReferenceList> parseReferenceList(std::string_view text) {
  ReferenceList list;
  bool magic = false, sized = false, debris = false, steps = false, shadow = false, step = false;
  std::int64_t expectedFrames = -1;
  std::uint32_t lineNo = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++lineNo;
    const auto bad = [&](std::string_view why) { return badInput(fmt::format("line {}: {}", lineNo, why)); };
    if (!line.empty() && line[0] == '#') {
      std::string_view p = line.substr(1);
      if (!p.empty() && p[0] == ' ') p.remove_prefix(1);
      list.provenance.emplace_back(p);
      continue;
    }
    const auto w = words(line);
    if (w.empty()) continue;
    if (!magic) {
      std::uint32_t version = 0;
      if (w.size() != 2 || w[0] != kMagic || !parseNumber(w[1], version)) return bad("expected 'radiance-reference 1'");
      if (version != kVersion) return bad(fmt::format("format version {} (this build reads {})", version, kVersion));
      magic = true;
      continue;
    }
    if (expectedFrames >= 0) {  // frame lines
      FrameHash f;
      if (w.size() != 4 || !parseNumber(w[0], f.run) || !parseNumber(w[1], f.tick) || !parseNumber(w[2], f.hdr, 16) ||
          !parseNumber(w[3], f.display, 16)) {
        return bad("expected 'RUN TICK 0xHDR 0xDISPLAY'");
      }
      if (!list.frames.empty()) {
        const FrameHash& p = list.frames.back();
        if (f.run < p.run || (f.run == p.run && f.tick <= p.tick)) return bad("frames out of order (ascending run, then tick)");
      }
      if (std::none_of(list.traces.begin(), list.traces.end(), [&](const ReferenceTrace& t) { return t.run == f.run; })) {
        return bad(fmt::format("run {} has no trace line", f.run));
      }
      list.frames.push_back(f);
      continue;
    }
    const std::string_view key = w[0];
    if (key == "trace") {
      ReferenceTrace t;
      if (w.size() != 4 || !parseNumber(w[1], t.run) || !parseNumber(w[3], t.fileHash, 16)) {
        return bad("expected 'trace RUN NAME 0xFILEHASH'");
      }
      t.name = w[2];
      list.traces.push_back(t);
      continue;
    }
    if (w.size() != 2) return bad(fmt::format("expected '{} VALUE'", key));
    bool ok = true;
    if (key == "size") ok = sized = parseSize(w[1], list.width, list.height);
    else if (key == "debris") ok = debris = parseNumber(w[1], list.debris);
    else if (key == "steps") ok = steps = parseNumber(w[1], list.steps);
    else if (key == "shadow_steps") ok = shadow = parseNumber(w[1], list.shadowSteps);
    else if (key == "frame_step") ok = step = parseNumber(w[1], list.frameStep);
    else if (key == "frames") {
      std::uint32_t n = 0;
      ok = parseNumber(w[1], n);
      if (ok && !(sized && debris && steps && shadow && step && !list.traces.empty())) {
        return bad("'frames' before size, debris, steps, shadow_steps, frame_step and a trace line");
      }
      expectedFrames = n;
    } else {
      return bad(fmt::format("unknown key '{}'", key));
    }
    if (!ok) return bad(fmt::format("bad value for '{}'", key));
  }
  if (!magic) return badInput("empty: no 'radiance-reference 1' line");
  if (expectedFrames < 0) return badInput("no 'frames' line");
  if (static_cast<std::int64_t>(list.frames.size()) != expectedFrames) {
    return badInput(fmt::format("'frames {}' but {} frame lines", expectedFrames, list.frames.size()));
  }
  return list;
}

std::string formatReferenceList(const ReferenceList& list) {
  std::string out;
  for (const std::string& p : list.provenance) out += p.empty() ? "#\n" : "# " + p + "\n";
  out += fmt::format("{} {}\nsize {}x{}\ndebris {}\nsteps {}\nshadow_steps {}\nframe_step {}\n", kMagic, kVersion,
                     list.width, list.height, list.debris, list.steps, list.shadowSteps, list.frameStep);
  for (const ReferenceTrace& t : list.traces) out += fmt::format("trace {} {} {}\n", t.run, t.name, hex(t.fileHash));
  out += fmt::format("frames {}\n", list.frames.size());
  for (const FrameHash& f : list.frames) out += fmt::format("{} {} {} {}\n", f.run, f.tick, hex(f.hdr), hex(f.display));
  return out;
}

// ---- Check -------------------------------------------------------------------------------------------------------

std::string referenceFileName(const Settings& s) {
  return fmt::format("strict_{}x{}_debris{}_steps{}.hashes", s.width, s.height, s.debris, s.steps);
}

std::string referencePath(const std::string& tracesDir, const Settings& s) {
  return tracesDir + "/reference/" + referenceFileName(s);
}

namespace {

// Why `list` does not apply to `r`; empty when it does.
std::string inapplicable(const BenchResult& r, const ReferenceList& list) {
  const Settings& s = r.settings;
  if (list.width != s.width || list.height != s.height || list.debris != s.debris || list.steps != s.steps ||
      list.shadowSteps != limits::kMaxShadowSteps) {
    return fmt::format("the list is for {}x{}, {} debris, {} steps, {} shadow steps", list.width, list.height,
                       list.debris, list.steps, list.shadowSteps);
  }
  for (std::uint32_t run = 1; run <= r.traces.size(); ++run) {
    const TraceInfo& t = r.traces[run - 1];
    const auto it = std::find_if(list.traces.begin(), list.traces.end(),
                                 [&](const ReferenceTrace& lt) { return lt.run == run; });
    if (it == list.traces.end()) return fmt::format("the list does not cover run {}", run);
    if (it->name != t.name || it->fileHash != t.fileHash) {
      return fmt::format("run {}: the list was made from {} {}, this run measured {} {}", run, it->name,
                         hex(it->fileHash), t.name, hex(t.fileHash));
    }
  }
  return {};
}

}  // namespace

ReferenceCheck compareWithReference(const BenchResult& r, const ReferenceList& list, const std::string& path) {
  ReferenceCheck c;
  c.path = path;
  c.state = ReferenceCheck::State::NoList;
  if (std::string why = inapplicable(r, list); !why.empty()) {
    c.reason = fmt::format("{}: {}", path, why);
    return c;
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, const FrameHash*> byFrame;
  for (const FrameHash& f : list.frames) byFrame[{f.run, f.tick}] = &f;
  for (const FrameHash& f : r.frameHashes) {
    if (byFrame.find({f.run, f.tick}) == byFrame.end()) {
      c.reason = fmt::format("{}: holds no frame for run {} tick {} (made every {} ticks)", path, f.run, f.tick,
                             list.frameStep);
      return c;
    }
  }
  c.state = ReferenceCheck::State::Compared;
  for (const FrameHash& f : r.frameHashes) {
    const FrameHash& e = *byFrame.at({f.run, f.tick});
    ++c.compared;
    if (e == f) continue;
    if (c.differing++ == 0) {
      c.firstExpected = e;
      c.firstActual = f;
    }
  }
  return c;
}

namespace {

// The list at `path`: nullopt when there is none, else what parsing it gave.
std::optional<Result<ReferenceList>> readReferenceList(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return parseReferenceList(std::string{std::istreambuf_iterator<char>(in), {}});
}

}  // namespace

Status checkReferenceReadable(const Settings& s, const std::string& tracesDir) {
  if (!hashesFrames(s)) return success();
  const std::string path = referencePath(tracesDir, s);
  auto list = readReferenceList(path);
  if (!list || list->ok()) return success();
  return badInput(fmt::format("the reference list {} is damaged ({}); restore it from the repository or remove it",
                              path, list->error().message));
}

ReferenceCheck checkReference(const BenchResult& r, const std::string& tracesDir) {
  ReferenceCheck c;
  if (!hashesFrames(r.settings)) return c;
  c.path = referencePath(tracesDir, r.settings);
  auto list = readReferenceList(c.path);
  if (!list) {
    c.state = ReferenceCheck::State::NoList;
    c.reason = fmt::format("{}: not shipped", c.path);
    return c;
  }
  if (!*list) {
    c.state = ReferenceCheck::State::Damaged;
    c.reason = fmt::format("{}: {}", c.path, list->error().message);
    return c;
  }
  return compareWithReference(r, **list, c.path);
}

std::vector<std::string> referenceSummary(const BenchResult& r) {
  const ReferenceCheck& c = r.reference;
  switch (c.state) {
    case ReferenceCheck::State::NotStrict: return {};
    case ReferenceCheck::State::NoList:
      return {fmt::format("no reference list for these settings ({}); {} frame hashes in the result", c.reason,
                          r.frameHashes.size())};
    case ReferenceCheck::State::Damaged: return {fmt::format("the reference list is DAMAGED: {}", c.reason)};
    case ReferenceCheck::State::Compared: break;
  }
  if (c.differing == 0) {
    return {fmt::format("verified: {} of {} frames bit-identical to the reference ({})", c.compared, c.compared, c.path)};
  }
  return {fmt::format("run {} tick {} DIFFERS from the reference (HDR/display hash {} {}, the list has {} {}): first of "
                      "{} of {} frames that differ ({})",
                      c.firstActual.run, c.firstActual.tick, hex(c.firstActual.hdr), hex(c.firstActual.display),
                      hex(c.firstExpected.hdr), hex(c.firstExpected.display), c.differing, c.compared, c.path)};
}

std::string referenceText(const BenchResult& r) {
  std::string out;
  for (const std::string& line : referenceSummary(r)) out += "; " + line;
  return out;
}

nlohmann::json referenceJson(const BenchResult& r) {
  using nlohmann::json;
  const ReferenceCheck& c = r.reference;
  static constexpr const char* kStates[] = {"fast mode", "no reference list", "damaged list", "compared"};
  json frames = json::array();
  for (const FrameHash& f : r.frameHashes) frames.push_back(json::array({f.run, f.tick, hex(f.hdr), hex(f.display)}));
  json check = {{"state", kStates[static_cast<int>(c.state)]}, {"list", c.path}, {"agrees", c.agrees()},
                {"compared", c.compared}, {"differing", c.differing}};
  if (!c.reason.empty()) check["reason"] = c.reason;
  if (c.differing > 0) {
    check["first_difference"] = {{"run", c.firstActual.run}, {"tick", c.firstActual.tick},
                                 {"hdr_hash", hex(c.firstActual.hdr)}, {"display_hash", hex(c.firstActual.display)},
                                 {"reference_hdr_hash", hex(c.firstExpected.hdr)},
                                 {"reference_display_hash", hex(c.firstExpected.display)}};
  }
  const std::vector<std::string> summary = referenceSummary(r);
  check["summary"] = summary.empty() ? "" : summary.front();
  return {{"note", "every measured frame read back and hashed (XXH3 of the float32 HDR image and of the 8-bit display "
                   "image); the readback is part of each frame's measured time"},
          {"reference", check},
          {"columns", json::array({"run", "tick", "hdr_hash", "display_hash"})},
          {"frames", frames}};
}

// ---- Generator ---------------------------------------------------------------------------------------------------

Result<CrossCheck> crossCheckFrames(const BenchResult& r, const std::string& tracesDir, frame::Renderer& reference,
                                    const RunHooks& hooks) {
  CrossCheck out;
  out.frames = static_cast<std::uint32_t>(r.frameHashes.size());
  frame::RenderOptions o;
  o.width = r.settings.width;
  o.height = r.settings.height;
  o.steps = r.settings.steps;
  o.accuracy = frame::Accuracy::Strict;
  o.savings = r.settings.savings;
  for (std::uint32_t run = 1; run <= r.traces.size(); ++run) {
    std::vector<const FrameHash*> picked;
    std::uint32_t index = 0;
    for (const FrameHash& f : r.frameHashes) {
      if (f.run != run) continue;
      if (index++ % kCrossCheckEvery == 0) picked.push_back(&f);
    }
    if (picked.empty()) continue;
    const TraceInfo& info = r.traces[run - 1];
    const std::string path = tracesDir + "/" + info.name + ".rtrace";
    std::ifstream in(path, std::ios::binary);
    if (!in) return badInput(fmt::format("cannot open {}", path));
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
    if (XXH3_64bits(bytes.data(), bytes.size()) != info.fileHash) {
      return checkFailed(fmt::format("{} changed since the benchmark read it", path));
    }
    auto trace = replay::decodeTrace({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, path);
    if (!trace) return trace.error();
    const replay::Trace withDebris = traceWithDebris(*trace, r.settings.debris);
    frame::FrameSet set;
    for (const FrameHash* f : picked) set.ticks.push_back(f->tick);
    std::size_t i = 0;
    auto done = renderTimed(reference, withDebris, set, o, hooks, fmt::format("cross-check run {} (CPU reference)", run),
                            [&](const frame::Frame& f) {
                              const FrameHash* e = picked[i++];
                              ++out.checked;
                              if (frame::hashHdr(f) != e->hdr || frame::hashDisplay(f) != e->display) {
                                out.differing.push_back(fmt::format("run {} tick {}", run, f.tick));
                              }
                            });
    if (!done) return done.error();
    if (!*done) return checkFailed("stopped during the cross-check");
  }
  return out;
}

Result<ReferenceList> referenceListOf(const BenchResult& r, std::vector<std::string> provenance) {
  if (!hashesFrames(r.settings)) return badInput("--write-reference needs --mode strict (fast frames are not exact)");
  if (!r.complete) return checkFailed("the benchmark was stopped early: no reference list written");
  // The sampled verification, not the old list: a list is regenerated exactly when the images changed on purpose.
  const bool sampled = !r.verifications.empty() &&
                       std::all_of(r.verifications.begin(), r.verifications.end(),
                                   [](const Verification& v) { return v.identical(); });
  if (!sampled) return checkFailed("the run's strict frames are not verified against the CPU reference: no list written");
  ReferenceList list;
  list.provenance = std::move(provenance);
  list.width = r.settings.width;
  list.height = r.settings.height;
  list.debris = r.settings.debris;
  list.steps = r.settings.steps;
  list.shadowSteps = limits::kMaxShadowSteps;
  list.frameStep = r.settings.frameStep;
  for (std::uint32_t run = 1; run <= r.traces.size(); ++run) {
    list.traces.push_back({run, r.traces[run - 1].name, r.traces[run - 1].fileHash});
  }
  list.frames = r.frameHashes;
  return list;
}

Result<std::string> makeReferenceList(const BenchResult& r, const std::string& tracesDir, frame::Renderer& reference,
                                      const RunHooks& hooks, bool crossCheck) {
  const Settings& s = r.settings;
  std::vector<std::string> provenance = {
      "Radiance strict-mode frame hashes: the deterministic benchmark's reference (tools/bench/reference.h).",
      fmt::format("Made by: radiance bench --preset {} --size {}x{} --debris {} --steps {} --runs {} --frame-step {} "
                  "--mode strict --effects {} --backend {} --write-reference FILE",
                  s.preset, s.width, s.height, s.debris, s.steps, s.runs, s.frameStep, frame::effectsName(s.savings),
                  crossCheck ? "gpu" : "cpu"),
      fmt::format("Renderer: {}; device: {}; driver: {}", r.environment.backend, r.environment.device,
                  r.environment.driver),
      fmt::format("Build: {}; {}", r.environment.build, r.started)};
  if (crossCheck) {
    auto check = crossCheckFrames(r, tracesDir, reference, hooks);
    if (!check) return check.error();
    if (!check->differing.empty()) {
      std::string which;
      for (const std::string& d : check->differing) which += (which.empty() ? "" : ", ") + d;
      return checkFailed(fmt::format("cross-check: {} of {} re-rendered frames differ from the CPU reference ({}): no "
                                     "reference list written", check->differing.size(), check->checked, which));
    }
    provenance.push_back(fmt::format("Cross-check: {} of {} frames (one in {} per run) re-rendered by {}: identical",
                                     check->checked, check->frames, kCrossCheckEvery, reference.name()));
  } else {
    provenance.push_back(fmt::format("Cross-check: none needed, every frame was rendered by the CPU reference"));
  }
  auto list = referenceListOf(r, std::move(provenance));
  if (!list) return list.error();
  return formatReferenceList(*list);
}

}  // namespace rad::bench
