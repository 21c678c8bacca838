// tools/play/cmd_play.cpp — `radiance play`: options, their checks (bad input: exit 2 before anything opens or is
// written; no display: exit 3), then the session.
#include <chrono>
#include <cstdlib>

#include "base/limits.h"
#include "base/text.h"
#include "play.h"
#include "presenter.h"
#include "session.h"

namespace rad::cli {
namespace {

struct PlayArgs {
  std::string size;  // empty: 480p
  std::string window;
  std::uint32_t debris = sim::kDefaultDebrisCap;
  std::uint32_t level = 1;  // as the game shows it: 1..kLevelCount
  std::optional<std::uint64_t> seed;
  bool autoplay = false;
  std::string vsync;  // empty: the config file's, else off
  std::string mode = "fast";
  std::string effects = "needed";
  std::string device;
  std::string record;
  std::string trace;
  bool headless = false;
  std::string presenter = "auto";
  bool noHud = false;
  std::string script;
  std::optional<std::uint32_t> quitAfterTicks;
  std::vector<std::string> screenshots;
  std::string uiLayout;
  std::string output = kDefaultOutputRoot;
  std::string traces = "traces";
  std::string reportDir = std::string(kDefaultOutputRoot) + "/reports";
  std::string config;  // empty: $XDG_CONFIG_HOME/radiance/mission_control.json
  bool noConfig = false;
};

Result<play::SessionOptions> prepare(const PlayArgs& a) {
  play::SessionOptions o;
  auto vsync = play::parseVsync(a.vsync.empty() ? "off" : a.vsync);
  if (!vsync) return vsync.error();
  o.vsync = *vsync;
  auto size = frame::parseSize(a.size.empty() ? "480p" : a.size);
  if (!size) return size.error();
  o.render.width = size->width;
  o.render.height = size->height;
  // --mode, --effects and --presenter hold a name of their set (cli::oneOf checked and spelled them).
  o.render.accuracy = a.mode == "strict" ? frame::Accuracy::Strict : frame::Accuracy::Fast;
  o.render.savings = frame::savingsOf(a.effects);
  o.render.images = true;
  o.render.displayOnly = true;
  o.windowWidth = o.render.width;
  o.windowHeight = o.render.height;
  if (!a.window.empty()) {
    auto w = frame::parseSize(a.window);
    if (!w) return badInput(fmt::format("--window: {}", w.error().message));
    o.windowWidth = w->width;
    o.windowHeight = w->height;
  }
  if (a.presenter == "auto") {
    o.presenter = !a.headless ? play::PresenterKind::Window
                  : play::headlessSurfaceAvailable() ? play::PresenterKind::HeadlessSurface
                                                     : play::PresenterKind::Ring;
  } else if (a.presenter == "window") {
    o.presenter = play::PresenterKind::Window;
  } else if (a.presenter == "headless-surface") {
    o.presenter = play::PresenterKind::HeadlessSurface;
  } else {
    o.presenter = play::PresenterKind::Ring;
  }
  if (a.headless && o.presenter == play::PresenterKind::Window) {
    return badInput("--headless and --presenter window exclude each other");
  }
  o.device = a.device;
  o.hud = !a.noHud;
  o.uiLayoutPath = a.uiLayout;
  o.benchOutput = a.output;
  o.benchTraces = a.traces;
  o.reportDir = a.reportDir;
  // Mission Control's own state: read at start (a damaged file is ignored with a warning), written at the end of a
  // live session. The command line wins over it. Watching a trace takes the window and VSync as they were left too,
  // so that it opens as the game did, but never writes the file (session.cpp writes for a live game only).
  if (!a.noConfig) {
    o.configPath = a.config.empty() ? play::defaultConfigPath() : a.config;
    const play::McConfig c = play::readConfig(o.configPath);
    o.panel = c.panel;
    o.configDamaged = c.damaged;
    o.benchChoice = c.bench;
    if (a.vsync.empty() && c.vsync) o.vsync = *c.vsync;
    if (!a.vsync.empty()) o.savedVsync = c.vsync.value_or(play::SessionOptions{}.vsync);
    // The window as it was left, for a plain `radiance play`; --size or --window say what they mean.
    if (a.window.empty() && a.size.empty() && c.windowWidth && c.windowHeight) {
      o.windowWidth = *c.windowWidth;
      o.windowHeight = *c.windowHeight;
    }
  }
  o.quitAfterTicks = a.quitAfterTicks;
  for (const std::string& spec : a.screenshots) {
    const std::size_t colon = spec.find(':');
    std::uint32_t tick = 0;
    bool ok = colon != std::string::npos && colon > 0 && colon + 1 < spec.size();
    if (ok) {
      try {
        std::size_t used = 0;
        const unsigned long v = std::stoul(spec.substr(0, colon), &used);
        ok = used == colon && v <= replay::kMaxTicks;
        tick = static_cast<std::uint32_t>(v);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) return badInput(fmt::format("--screenshot: '{}' is not TICK:FILE.png", spec));
    if (!lowercase(spec.substr(colon + 1)).ends_with(".png")) {
      return badInput(fmt::format("--screenshot: '{}' must name a .png file (screenshots are written as PNG)", spec));
    }
    if (a.quitAfterTicks && tick > *a.quitAfterTicks) {
      return badInput(fmt::format("--screenshot: tick {} is after --quit-after-ticks {}", tick, *a.quitAfterTicks));
    }
    o.screenshots[tick] = spec.substr(colon + 1);
  }
  if (!a.trace.empty()) {
    if (!a.record.empty()) return badInput("--trace (watch a trace) and --record exclude each other");
    if (!a.script.empty()) return badInput("--trace (watch a trace) and --script exclude each other");
    auto t = replay::readTraceFile(a.trace);
    if (!t) return t.error();
    for (const auto& [tick, file] : o.screenshots) {
      if (tick > t->meta.ticks) {
        return badInput(fmt::format("--screenshot: tick {} is after the end of {} ({} ticks)", tick, a.trace, t->meta.ticks));
      }
    }
    // Without a window nobody can press Q: watching headless ends with the trace.
    if (o.presenter != play::PresenterKind::Window && !o.quitAfterTicks) o.quitAfterTicks = t->meta.ticks;
    o.watch = std::move(*t);
    o.watchPath = a.trace;
    return o;
  }
  o.start.seed = a.seed ? *a.seed
                        : static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  o.start.level = a.level - 1;  // the simulation counts from 0
  // 0: no debris, as the benchmark's --debris 0 and the panel's "no debris" have it; the game starts with the
  // default cap and the debris switch pressed at its first tick, which is all a trace can record.
  o.start.debrisCap = a.debris == 0 ? sim::kDefaultDebrisCap : a.debris;
  o.debrisOff = a.debris == 0;
  o.start.autoplay = a.autoplay;
  o.recordPath = a.record;
  if (!a.script.empty()) {
    auto s = replay::readScriptFile(a.script, a.quitAfterTicks ? *a.quitAfterTicks : replay::kMaxTicks);
    if (!s) return s.error();
    o.script = std::move(*s);
  }
  return o;
}

Exit runPlay(const PlayArgs& a) {
  auto o = prepare(a);
  if (!o) return report(o.error());
  if (o->presenter == play::PresenterKind::Window && !play::displayAvailable()) {
    return report(environmentError("play: no display (DISPLAY and WAYLAND_DISPLAY are unset); run it where there is "
                                   "one, or use --headless"));
  }
  if (o->presenter == play::PresenterKind::HeadlessSurface && !play::headlessSurfaceAvailable()) {
    return report(environmentError("play: the Vulkan loader offers no VK_EXT_headless_surface; use --presenter ring"));
  }
  return play::runSession(*o);
}

}  // namespace

void addPlayCommand(CLI::App& app, Runner& run) {
  auto a = std::make_shared<PlayArgs>();
  CLI::App* cmd = app.add_subcommand("play", "Play the game in a window (the live Vulkan render), or watch a trace; "
                                             "every session is written as a trace");
  cmd->footer(exitStatuses("a watched trace desyncs, or a --screenshot tick is never reached",
                           "3 also: no display without --headless."));
  cmd->add_option("--size", a->size, "Render resolution: 480p, 720p, 1080p, 2.5k, 4k or WxH (default 480p)");
  cmd->add_option("--window", a->window, "Window (or offscreen target) size, WxH or a preset (default: the render size); "
                                         "the frame is scaled to it, letterboxed");
  cmd->add_option("--debris", a->debris, fmt::format("Debris particle cap, {}..{}, or 0: no debris (V switches it on)",
                                                     sim::kMinDebrisCap, sim::kMaxDebrisCap))
      ->check([](const std::string& v) {
        std::uint32_t n = 0;
        const bool ok = CLI::detail::lexical_cast(v, n) && limits::isDebrisSetting(n);
        return ok ? std::string() : fmt::format("must be 0 or {}..{}, not {}", sim::kMinDebrisCap, sim::kMaxDebrisCap, v);
      })
      ->capture_default_str();
  cmd->add_option("--level", a->level, "Starting level, numbered as the game shows it")
      ->check(CLI::Range(1, sim::kLevelCount))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "RNG seed (default: from the clock; the trace keeps it)")->check(cli::seedDigits());
  cmd->add_flag("--autoplay", a->autoplay, "Start with autoplay on");
  cmd->add_option("--vsync", a->vsync, "off (IMMEDIATE), on (FIFO) or triple (MAILBOX); default: as F2 or the panel last left it, else off")
      ->transform(oneOf({"off", "on", "triple"}));
  cmd->add_option("--mode", a->mode, "fast (default) or strict (bit-identical to the CPU reference)")
      ->transform(oneOf(frame::accuracyNames()));
  cmd->add_option("--effects", a->effects, "needed (default: skip work that cannot change a bit) or all")
      ->transform(oneOf(frame::effectsNames()));
  cmd->add_option("--device", a->device, "Vulkan device: index, UUID or part of the name (see `radiance devices`)");
  cmd->add_option("--record", a->record, "Where the session's trace goes (default: radiance_<date>_<time>.rtrace here)");
  cmd->add_option("--trace", a->trace, "Watch this trace instead of playing (pause, step, seek, speed)");
  cmd->add_flag("--headless", a->headless, "No display: a VK_EXT_headless_surface swapchain where offered, else an "
                                           "offscreen ring of images; watching a trace so ends with the trace");
  cmd->add_option("--presenter", a->presenter, "auto (default), window, headless-surface or ring")
      ->transform(oneOf({"auto", "window", "headless-surface", "ring"}));
  cmd->add_flag("--no-hud", a->noHud, "No HUD: the window shows the rendered frame only");
  cmd->add_option("--script", a->script, "Input script applied on top of the keyboard ('TICK ACTION [ARG]' lines, as "
                                         "for record)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--quit-after-ticks", a->quitAfterTicks, "End the session after this many ticks")
      ->check(CLI::Range(0u, replay::kMaxTicks));
  cmd->add_option("--screenshot", a->screenshots, "TICK:FILE.png: the presented frame at that tick, as the window "
                                                  "shows it (repeatable; that tick is always rendered)");
  cmd->add_option("--ui-layout", a->uiLayout, "Write every Mission Control control's rectangle, and the HUD's "
                                             "windows' (\"HUD window\", \"key map window\"), here as JSON ({label: [x, y, w, h]} "
                                             "in window pixels), rewritten when one changes");
  cmd->add_option("-o,--output", a->output, "Where Mission Control's benchmark writes its JSON, CSV and HTML files")
      ->capture_default_str();
  cmd->add_option("--traces", a->traces, "Directory holding the benchmark's canonical traces (default: ./traces, else "
                                         "the source tree's traces/)");
  cmd->add_option("--report-dir", a->reportDir, "Where F12 (Mission Control's \"Save bug report\") writes its .rreport "
                                                "files (created when needed)")
      ->capture_default_str();
  CLI::Option* config = cmd->add_option("--config", a->config, "Mission Control's state file (default "
                                         "$XDG_CONFIG_HOME/radiance/mission_control.json, else ~/.config/radiance/)");
  cmd->add_flag("--no-config", a->noConfig, "Neither read nor write Mission Control's state file")->excludes(config);
  cmd->callback([&run, a] { run = [a] { return runPlay(*a); }; });
}

}  // namespace rad::cli
