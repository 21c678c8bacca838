// tools/cmd_trace.cpp — `radiance trace info|verify|dump|diff`.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>

#include "base/text.h"
#include "cli.h"

namespace rad::cli {
namespace {

using nlohmann::json;

// ---- info --------------------------------------------------------------------------------------------------------

json traceInfoJson(const std::string& path, const replay::Trace& t) {
  json keyframes = json::array();
  for (const replay::Keyframe& k : t.keyframes) {
    keyframes.push_back({{"tick", k.tick}, {"raw_bytes", k.rawSize}, {"compressed_bytes", k.compressed.size()}});
  }
  json events = json::array();
  for (const replay::RenderEvent& e : t.events) {
    events.push_back({{"tick", e.tick}, {"setting", replay::renderSettingName(e.setting)}, {"value", e.value}});
  }
  json info = json::parse(replay::metadataJson(t.meta));
  info["file"] = path;
  info["container_version"] = replay::kContainerVersion;
  info["sim_semantics_version"] = sim::kSimSemanticsVersion;
  info["duration_s"] = t.meta.ticks / double(t.meta.tickRate);
  info["keyframes"] = keyframes;
  info["render_events"] = events;
  info["final_hash"] = t.hashes.empty() ? std::string() : hex(t.hashes.back().whole);
  return info;
}

// The first of a trace's timed render changes, one line each; --json lists them all.
constexpr std::size_t kRenderEventsListed = 12;

void printRenderEvents(const std::vector<replay::RenderEvent>& events) {
  for (std::size_t i = 0; i < events.size() && i < kRenderEventsListed; ++i) {
    fmt::print("    from tick {:<8}{} {}\n", events[i].tick, replay::renderSettingName(events[i].setting), events[i].value);
  }
  if (events.size() > kRenderEventsListed) {
    fmt::print("    and {} more (--json lists them all)\n", events.size() - kRenderEventsListed);
  }
}

Exit runInfo(const std::string& path, bool asJson) {
  auto t = replay::readTraceFile(path);
  if (!t) return report(t.error());
  if (asJson) {
    fmt::print("{}\n", traceInfoJson(path, *t).dump(2));
    return Exit::Ok;
  }
  const auto& m = t->meta;
  fmt::print("{}\n", path);
  fmt::print("  name            {}\n", withoutControls(m.name));  // a trace may come from anywhere
  fmt::print("  versions        container {}, sim semantics {}\n", replay::kContainerVersion, sim::kSimSemanticsVersion);
  fmt::print("  seed            {}\n", m.seed);
  fmt::print("  start           level {}, debris cap {}, autoplay {}\n", m.level + 1, m.debrisCap, m.autoplay ? "on" : "off");
  fmt::print("  ticks           {} ({:.2f} s at {} ticks/s)\n", m.ticks, m.ticks / double(m.tickRate), m.tickRate);
  if (m.keyframeInterval == 0) {
    fmt::print("  keyframes       none (keyframe interval 0: seeking re-simulates from tick 0)\n");
  } else {
    fmt::print("  keyframes       {} (one every {}{})\n", t->keyframes.size(), counted(m.keyframeInterval, "tick"),
               m.ticks < m.keyframeInterval ? "; the trace is shorter" : "");
  }
  fmt::print("  render          brightness {}, glow {}, steps {}; {}\n", m.render.brightness, m.render.glow,
             m.render.steps, counted(t->events.size(), "timed change"));
  printRenderEvents(t->events);
  fmt::print("  final hash      {}\n", t->hashes.empty() ? std::string("(none)") : hex(t->hashes.back().whole));
  fmt::print("  recorded by     radiance {} ({}, {}), {}\n", withoutControls(m.recordedBy.version),
             withoutControls(m.recordedBy.compiler), withoutControls(m.recordedBy.buildType),
             withoutControls(m.recordedBy.machine));
  return Exit::Ok;
}

// ---- verify ------------------------------------------------------------------------------------------------------

Exit runVerify(const std::string& path) {
  auto t = replay::readTraceFile(path);
  if (!t) return report(t.error());
  const auto start = std::chrono::steady_clock::now();
  auto r = replay::verify(*t);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!r) return report(r.error());
  if (r->divergence) {
    std::fprintf(stderr, "radiance: %s: DESYNC, %s\n", path.c_str(), replay::describe(*r->divergence).c_str());
    return Exit::CheckFailed;
  }
  fmt::print("{}: OK, {} and {} re-simulated bit-identically in {:.1f} ms ({:.0f} ticks/s); final hash {}\n", path,
             counted(r->ticksChecked, "tick"), counted(r->keyframesChecked, "keyframe"), ms, ms > 0 ? r->ticksChecked / (ms / 1000.0) : 0.0,
             hex(r->finalHash));
  return Exit::Ok;
}

// ---- dump --------------------------------------------------------------------------------------------------------

// Floats: nlohmann prints doubles with the shortest text that reads back to the same double, and a float widened to
// double is exact, so every number here reads back to the same float32 bits.
json stateJson(const sim::State& s) {
  json balls = json::array();
  for (const sim::Ball& b : s.balls) {
    balls.push_back({{"pos", {b.x, b.y}}, {"vel", {b.vx, b.vy}}, {"colour", fmt::format("#{:06x}", b.colour & 0xffffffu)},
                     {"active", b.state != sim::kBallInactive},
                     {"state", b.state == sim::kBallFlying ? "flying" : (b.state == sim::kBallHeld ? "held" : "inactive")}});
  }
  json bricks = json::array();
  for (const sim::Brick& b : s.bricks) {
    bricks.push_back({{"pos", {b.x, b.y}}, {"hits", b.hits}, {"colour", fmt::format("#{:06x}", b.colour & 0xffffffu)}});
  }
  json debris = json::array();
  for (const sim::Particle& p : s.debris) {
    debris.push_back({{"pos", {p.pos.x, p.pos.y, p.pos.z}}, {"vel", {p.vel.x, p.vel.y, p.vel.z}}, {"spin", p.vel.w},
                      {"rotation", p.color.w}, {"colour", {p.color.x, p.color.y, p.color.z}}, {"active", p.pos.w}});
  }
  const sim::StateHash h = sim::hashState(s);
  json parts = json::object();
  for (int p = 0; p < sim::kPartCount; ++p) parts[std::string(sim::partName(sim::Part(p)))] = hex(h.parts[p]);
  const sim::Game& g = s.game;
  return {
      {"tick", g.tick},
      {"hash", hex(h.whole)},
      {"part_hashes", parts},
      {"game",
       {{"level", g.level}, {"autoplay", g.autoplay != 0}, {"debris_enabled", g.debrisEnabled != 0},
        {"debris_cap", g.debrisCap}, {"bricks_destroyed", g.bricksDestroyed}, {"levels_cleared", g.levelsCleared},
        {"held_ticks", g.heldTicks}, {"respawn_ticks", g.respawnTicks}, {"cleared_ticks", g.clearedTicks}, {"idle_ticks", g.idleTicks}}},
      {"paddle", {{"pos", {s.paddle.x, s.paddle.y}}, {"half_size", {s.paddle.halfWidth, s.paddle.halfHeight}}}},
      {"balls", balls},
      {"bricks", bricks},
      {"debris", debris},
      {"rng",
       {{"game", {{"state", hex(s.rng.game.state)}, {"inc", hex(s.rng.game.inc)}}},
        {"debris", {{"state", hex(s.rng.debris.state)}, {"inc", hex(s.rng.debris.inc)}}}}},
  };
}

Exit runDump(const std::string& path, std::int64_t tick) {
  auto t = replay::readTraceFile(path);
  if (!t) return report(t.error());
  if (tick < 0 || tick > std::int64_t{t->meta.ticks}) {
    return report(badInput(fmt::format("--tick {} is outside the trace: 0 (the initial state) to {}", tick, t->meta.ticks)));
  }
  auto state = replay::stateAt(*t, static_cast<std::uint32_t>(tick));
  if (!state) return report(state.error());
  fmt::print("{}\n", stateJson(*state).dump(1));
  // The state printed is this build's simulation from the nearest keyframe: where that is not the recorded state, the
  // dump is no record of the game, and says so.
  if (tick > 0) {
    const std::uint64_t recorded = t->hashes[static_cast<std::size_t>(tick - 1)].whole;
    if (const std::uint64_t got = sim::hashState(*state).whole; got != recorded) {
      fmt::print(stderr,
                 "radiance: {}: the state at tick {} is not the recorded one (hash {}, recorded {}): the trace does not "
                 "replay as recorded on this build (`radiance trace verify` says where it parts)\n",
                 path, tick, hex(got), hex(recorded));
      return Exit::CheckFailed;
    }
  }
  return Exit::Ok;
}

// ---- diff --------------------------------------------------------------------------------------------------------

Exit runDiff(const std::string& pathA, const std::string& pathB) {
  auto a = replay::readTraceFile(pathA);
  if (!a) return report(a.error());
  auto b = replay::readTraceFile(pathB);
  if (!b) return report(b.error());
  const replay::DiffReport d = replay::diff(*a, *b);
  if (d.namesDiffer) fmt::print("names differ: {} (a label: not compared)\n", *d.namesDiffer);
  if (d.keyframesDiffer) {
    fmt::print("keyframe intervals differ: {} (where the files can seek, not the game: not compared)\n", *d.keyframesDiffer);
  }
  for (const std::string& m : d.metadataDifferences) fmt::print("metadata differs: {}\n", m);
  if (d.firstInputDifference) fmt::print("inputs first differ at tick {}\n", *d.firstInputDifference);
  if (d.divergence) fmt::print("state: {}\n", replay::describe(*d.divergence));
  if (d.firstEventDifference) {
    fmt::print("render settings first differ at {}{}\n", *d.firstEventDifference,
               d.divergence ? "" : " (the states agree; the frames do not)");
  }
  if (d.lengthsDiffer) fmt::print("lengths differ: {} vs {} ticks (compared the first {})\n", a->meta.ticks, b->meta.ticks, d.commonTicks);
  if (d.identical()) {
    fmt::print("identical: {}, same inputs, render settings and state every tick\n", counted(d.commonTicks, "tick"));
    return Exit::Ok;
  }
  return Exit::CheckFailed;
}

}  // namespace

void addTraceCommands(CLI::App& app, Runner& run) {
  CLI::App* trace = app.add_subcommand("trace", "Inspect, verify, dump and compare trace files");
  trace->require_subcommand(1);

  {
    auto path = std::make_shared<std::string>();
    auto asJson = std::make_shared<bool>(false);
    CLI::App* cmd = trace->add_subcommand("info", "Print a trace's header, metadata and contents");
    cmd->footer(exitStatuses());
    cmd->add_option("file", *path, "Trace file")->required();
    cmd->add_flag("--json", *asJson, "Print JSON");
    cmd->callback([&run, path, asJson] { run = [path, asJson] { return runInfo(*path, *asJson); }; });
  }
  {
    auto path = std::make_shared<std::string>();
    CLI::App* cmd = trace->add_subcommand(
        "verify", "Re-simulate every tick and compare with the recorded hashes and keyframes (exit 1 on desync)");
    cmd->footer(exitStatuses("a tick's state is not the recorded one (desync)"));
    cmd->add_option("file", *path, "Trace file")->required();
    cmd->callback([&run, path] { run = [path] { return runVerify(*path); }; });
  }
  {
    auto path = std::make_shared<std::string>();
    auto tick = std::make_shared<std::int64_t>(0);  // wide, so that any number gets the range message
    CLI::App* cmd = trace->add_subcommand("dump", "Print the whole state after a given tick (seeks via keyframes)");
    cmd->footer(exitStatuses("that tick's state is not the recorded one"));
    cmd->add_option("file", *path, "Trace file")->required();
    cmd->add_option("--tick", *tick, "Tick (0 = the initial state)")->required();
    cmd->add_flag("--json")->description("Print JSON (the only format; accepted for clarity)");
    cmd->callback([&run, path, tick] { run = [path, tick] { return runDump(*path, *tick); }; });
  }
  {
    auto a = std::make_shared<std::string>();
    auto b = std::make_shared<std::string>();
    CLI::App* cmd = trace->add_subcommand(
        "diff", "Compare two traces: metadata, inputs, and the first tick where their states diverge (exit 1 if they differ)");
    cmd->footer(exitStatuses("the traces differ"));
    cmd->add_option("a", *a, "First trace")->required();
    cmd->add_option("b", *b, "Second trace")->required();
    cmd->callback([&run, a, b] { run = [a, b] { return runDiff(*a, *b); }; });
  }
}

}  // namespace rad::cli
