// tools/play/session.cpp — the play loop: renderer -> presenter, the HUD's data, screenshots, the native-resolution
// restart, and at the end the session's trace (rebuilt by replay::record from the inputs and events, so hashes and
// keyframes come from the same code as `record`, then checked against the live state and written atomically).
#include "session.h"

#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "base/clock.h"
#include "tools/cli.h"
#include "tools/images.h"
#include "render_gpu/render_gpu.h"
#include "report_window.h"
#include "tools/play/play.h"

namespace rad::play {

// ---- PlaySource ----------------------------------------------------------------------------------------------------

PlaySource::PlaySource(Presenter& presenter, const SessionOptions& options, const std::atomic<bool>* interrupted)
    : presenter_(presenter), options_(options), interrupted_(interrupted), quitAt_(options.quitAfterTicks) {}

bool PlaySource::poll(std::vector<Command>& rest) {
  if (GLFWwindow* w = presenter_.window()) {
    glfwPollEvents();
    if (glfwWindowShouldClose(w)) return false;
  }
  if (interrupted_ != nullptr && interrupted_->load()) return false;
  // Keys and the panel's clicks: the same Commands, from the same rows of the action table.
  std::vector<Command> commands;
  if (keyboard_) {
    const std::span<const Binding> table = options_.watch ? watchBindings() : liveBindings();
    for (Action a : keyboard_->takePresses()) {
      const Binding* b = bindingFor(table, a);
      commands.push_back(b != nullptr ? commandFor(*b) : Command{a});
    }
  }
  commands.insert(commands.end(), posted_.begin(), posted_.end());
  posted_.clear();
  for (const Command& c : commands) {
    switch (c.action) {
      case Action::Quit: return false;
      case Action::Pause:
        paused_ = !paused_;
        break;
      case Action::KeyMap: showKeys_ = !showKeys_; break;
      case Action::CycleVsync: {
        const Vsync now = presenter_.state().requested;
        presenter_.setVsync(now == Vsync::Off ? Vsync::On : now == Vsync::On ? Vsync::Triple : Vsync::Off);
        break;
      }
      case Action::SetVsync: presenter_.setVsync(static_cast<Vsync>(std::clamp(static_cast<int>(c.value), 0, 2))); break;
      case Action::NativeResolution:
        native_ = !native_;
        restart_ = true;
        break;
      case Action::SetSize: {
        const auto i = static_cast<std::size_t>(std::clamp(static_cast<int>(c.value), 0, 4));
        sizeChoice_ = std::array<std::uint32_t, 2>{kSizeChoices[i][0], kSizeChoices[i][1]};
        native_ = false;
        restart_ = true;
        break;
      }
      case Action::SetMode:
        accuracy_ = c.value != 0.0f ? frame::Accuracy::Strict : frame::Accuracy::Fast;
        restart_ = true;
        break;
      case Action::SetEffects:
        savings_ = frame::savingsFor(c.value != 0.0f);
        restart_ = true;
        break;
      case Action::StartBenchmark:
        if (mc_ != nullptr) {
          bench_ = true;
          restart_ = true;
          mcHandle(c);
        }
        break;
      case Action::SaveReport:
        if (!options_.watch) {  // watching a trace has no F12 (its table has no such key); a live session only
          report_ = true;
          restart_ = true;
        }
        break;
      case Action::TogglePanel:
      case Action::OpenBenchDialog:
      case Action::CloseBenchDialog:
      case Action::OpenReport:
      case Action::CloseResults:
        mcHandle(c);
        break;
      default: rest.push_back(c);
    }
  }
  return true;
}

void PlaySource::mcHandle(const Command& c) {
  if (mc_ != nullptr) mc_->handle(c);
}

std::uint32_t PlaySource::ticksDue(double rate) {
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::chrono::duration<double>(now - last_).count();
  last_ = now;
  if (paused_) return 0;
  accumulator_ += dt * rate;
  auto n = static_cast<std::uint32_t>(accumulator_);
  accumulator_ -= n;
  // A stall's remaining time is dropped. The cap is per frame at 1x and grows with the speed, so that watching at
  // 8x keeps its speed at a frame rate an eighth of what 1x needs.
  const auto cap = static_cast<std::uint32_t>(limits::kMaxCatchUpTicks * std::max(1.0, rate / sim::kTicksPerSecond));
  return std::min(n, cap);
}

std::uint32_t PlaySource::limitTicks(std::uint32_t n) const {
  const std::uint32_t tick = state_.game.tick;
  std::uint32_t end = tick + n;
  auto shot = options_.screenshots.upper_bound(tick);
  if (shot != options_.screenshots.end() && shot->first < end) end = shot->first;
  if (quitAt_ && *quitAt_ > tick && *quitAt_ < end) end = *quitAt_;
  if (quitAt_ && *quitAt_ <= tick) end = tick;
  return end - tick;
}

// ---- The session ---------------------------------------------------------------------------------------------------

namespace {

// What the HUD shows of the game at a frame, kept from the advance that produced it (a GPU renders up to two
// frames ahead of the one being presented).
struct GameSnapshot {
  std::uint32_t tick, level, debrisCap;
  bool autoplay, debrisOn, paused;
  replay::RenderSettings settings;
};

GameSnapshot snapshot(const PlaySource& s) {
  const sim::State& st = s.state();
  return {st.game.tick, st.game.level, st.game.debrisCap, st.game.autoplay != 0, st.game.debrisEnabled != 0, s.paused(),
          s.settings()};
}

// The live session's trace up to now, rebuilt by replay::record (the code `record` runs) from what was played: at
// the end of the session and for a bug report.
replay::Trace liveTrace(const SessionOptions& o, const LiveSource& live) {
  replay::Metadata meta;
  meta.name = std::filesystem::path(o.recordPath).stem().string();
  meta.seed = o.start.seed;
  meta.level = o.start.level;
  meta.debrisCap = o.start.debrisCap;
  meta.autoplay = o.start.autoplay;
  meta.ticks = static_cast<std::uint32_t>(live.inputs().size());
  meta.render = live.initialSettings();
  meta.recordedBy = cli::currentBuild();
  return replay::record(meta, replay::Script{live.inputs(), live.events()});
}

// The recorded inputs must re-simulate to the live state; the internal error when they do not.
Status sameAsLive(const replay::Trace& trace, const LiveSource& live) {
  const std::uint64_t liveHash = sim::hashState(live.state()).whole;
  if (!trace.hashes.empty() && trace.hashes.back().whole == liveHash) return success();
  return checkFailed(fmt::format("internal error: the recorded inputs re-simulate to {}, the live game is at {}",
                                 trace.hashes.empty() ? std::string("(no ticks)") : cli::hex(trace.hashes.back().whole),
                                 cli::hex(liveHash)));
}

// A bug report of the live session so far (the job's trace is filled here).
ReportNotice saveSessionReport(Presenter& p, render_gpu::GpuRenderer& renderer, const SessionOptions& o,
                               const LiveSource& live, WindowReportJob job) {
  job.requested = std::chrono::steady_clock::now();
  if (live.inputs().empty()) return reportNotSaved("no tick played yet");
  const replay::Trace trace = liveTrace(o, live);
  if (auto s = sameAsLive(trace, live); !s) return reportNotSaved(s.error().message);
  job.trace = &trace;
  return saveWindowReport(p, renderer, job);
}

}  // namespace

Exit runSession(SessionOptions& o) {
  const bool watching = o.watch.has_value();
  if (!watching && o.recordPath.empty()) o.recordPath = formatNow("radiance_%Y-%m-%d_%H%M%S.rtrace");
  // What the session will write must be writable before it starts: a session cannot be played again.
  if (!watching) {
    if (auto s = cli::checkOutputFile(o.recordPath); !s) return cli::report(s.error());
  }
  for (const auto& [tick, path] : o.screenshots) {
    if (auto s = cli::checkOutputFile(path); !s) return cli::report(s.error());
  }
  if (!o.uiLayoutPath.empty()) {
    if (auto s = cli::checkOutputFile(o.uiLayoutPath); !s) {
      return cli::report(badInput(fmt::format("--ui-layout: {}", s.error().message)));
    }
  }

  cli::InterruptWatch interrupt;
  auto renderer = render_gpu::makeGpuRenderer(render_gpu::GpuOptions{o.device, {}});
  if (!renderer) return cli::report(renderer.error());
  PresenterOptions po;
  po.kind = o.presenter;
  po.width = o.windowWidth;
  po.height = o.windowHeight;
  po.vsync = o.vsync;
  po.rendererUuid = (*renderer)->device().uuid;
  po.hud = o.hud;
  po.title = watching ? fmt::format("Radiance — watching {}", o.watchPath) : "Radiance";
  auto presenter = makePresenter(po);
  if (!presenter) return cli::report(presenter.error());
  Presenter& p = **presenter;
  std::fprintf(stderr, "radiance: play: rendering on %s; presenting through %s; vsync %s%s%s\n",
               (*renderer)->name().c_str(), p.describe().c_str(), std::string(vsyncName(p.state().actual)).c_str(),
               p.state().note.empty() ? "" : " — ", p.state().note.c_str());

  std::unique_ptr<PlaySource> source;
  LiveSource* live = nullptr;
  WatchSource* watch = nullptr;
  if (watching) {
    auto w = std::make_unique<WatchSource>(p, o, interrupt.stop());
    watch = w.get();
    source = std::move(w);
  } else {
    auto l = std::make_unique<LiveSource>(p, o, interrupt.stop());
    live = l.get();
    source = std::move(l);
  }

  Hud hud;
  MissionControl mc(o.panel && o.hud, o.uiLayoutPath, o.benchChoice);
  if (live != nullptr && o.hud) live->setMissionControl(&mc);
  std::optional<ReportNotice> notice;  // the last bug report's, shown in the HUD for a while
  std::vector<std::uint8_t> lastImage;  // shown under the benchmark's and the bug report's progress views
  std::uint32_t lastWidth = 0, lastHeight = 0;
  std::deque<GameSnapshot> snapshots;
  std::map<std::uint32_t, std::string> shotsLeft = o.screenshots;
  frame::RenderOptions options = o.render;
  std::uint64_t frames = 0;
  double uploadMs = 0.0, recordMs = 0.0, waitMs = 0.0;
  std::chrono::steady_clock::time_point firstFrame{}, lastFrame{};
  const auto start = std::chrono::steady_clock::now();
  const std::string device = (*renderer)->device().name;

  struct Recorder final : frame::FrameSource {
    PlaySource& s;
    std::deque<GameSnapshot>& snaps;
    Recorder(PlaySource& src, std::deque<GameSnapshot>& q) : s(src), snaps(q) {}
    Result<frame::Advance> advance(const frame::TickHook& onTick) override {
      auto a = s.advance(onTick);
      if (a && *a != frame::Advance::End) snaps.push_back(snapshot(s));
      return a;
    }
    const sim::State& state() const override { return s.state(); }
    replay::RenderSettings settings() const override { return s.settings(); }
  } recorder(*source, snapshots);

  auto sink = [&](const frame::Frame& f) -> Status {
    GameSnapshot g = snapshots.empty() ? snapshot(*source) : snapshots.front();
    if (!snapshots.empty()) snapshots.pop_front();
    hud.addFrame(f.milliseconds);
    HudInfo info;
    info.tick = f.tick;
    info.bricks = f.counts.bricks;
    info.balls = f.counts.balls;
    info.debris = f.counts.debris;
    info.debrisCap = g.debrisCap;
    info.level = g.level;
    info.autoplay = g.autoplay;
    info.debrisOn = g.debrisOn;
    info.settings = g.settings;
    info.paused = g.paused;
    info.renderWidth = f.width;
    info.renderHeight = f.height;
    info.mode = std::string(frame::accuracyName(options.accuracy));
    info.effects = std::string(frame::effectsName(options.savings));
    info.device = device;
    info.present = p.state();
    if (watching) {
      info.watching = true;
      info.traceFile = o.watchPath;
      info.lastTick = o.watch->meta.ticks;
      info.speed = watch->speed();
      info.achievedSpeed = watch->achievedSpeed();
      info.finalHash = o.watch->hashes.empty() ? "(no ticks)" : cli::hex(o.watch->hashes.back().whole);
      info.desyncTick = watch->desync();
    } else {
      info.traceFile = o.recordPath;
    }
    // The last bug report: in Mission Control while it is shown, else in the HUD for a while (two lines, so that a
    // long path does not widen the HUD across the frame).
    const bool panelShown = live != nullptr && o.hud && mc.panelShown();
    if (notice && !panelShown && std::chrono::steady_clock::now() - notice->at < kNoticeTime) {
      info.notice = notice->ok ? fmt::format("bug report written to\n{}", notice->path) : notice->text;
      info.noticeOk = notice->ok;
    }
    const bool showKeys = source->showKeys();
    PanelInfo panel;
    const bool drawPanel = live != nullptr && o.hud;
    if (drawPanel) {
      panel.hud = info;
      panel.fps = hud.fps();
      panel.gpuMs = hud.gpuMs();
      panel.fpsGraph = hud.fpsGraph();
      panel.gpuGraph = hud.gpuGraph();
      panel.accuracy = options.accuracy;
      panel.effectsAll = options.savings == frame::kNoSavings;
      panel.native = source->nativeResolution();
    }
    auto drawHud = [&] {
      // With the panel shown the status window would lie under it in a small window; the panel carries its lines.
      hud.draw(info, watching ? watchBindings() : liveBindings(), showKeys, !panelShown);
      if (drawPanel) mc.drawLive(panel, [&](const Command& c) { source->post(c); });
      mc.recordWindow("HUD window", Hud::statusRect());
      mc.recordWindow("key map window", Hud::keysRect());
    };
    std::vector<std::uint8_t> shot;
    std::uint32_t sw = 0, sh = 0;
    auto wanted = shotsLeft.find(f.tick);
    const bool take = wanted != shotsLeft.end();
    if (auto s = p.present(f.display.data(), f.width, f.height, drawHud, take ? &shot : nullptr, &sw, &sh); !s) return s;
    mc.endFrame();
    if (drawPanel) {
      lastImage.assign(f.display.begin(), f.display.end());
      lastWidth = f.width;
      lastHeight = f.height;
    }
    if (take) {
      if (auto s = images::writePng(wanted->second, sw, sh, 3, shot); !s) return s;
      std::fprintf(stderr, "radiance: play: screenshot of tick %u (%ux%u) written to %s\n", f.tick, sw, sh,
                   wanted->second.c_str());
      shotsLeft.erase(wanted);
    }
    const auto now = std::chrono::steady_clock::now();
    if (frames == 0) {
      // Said once: the first frame can take seconds (a driver's first use of a kernel), and scripts that drive
      // the window (the play test) wait for this line before they send keys.
      firstFrame = now;
      std::fprintf(stderr, "radiance: play: first frame shown after %.1f s\n",
                   std::chrono::duration<double>(now - start).count());
    }
    lastFrame = now;
    ++frames;
    const PresentTimes t = p.lastTimes();
    uploadMs += t.uploadMs;
    recordMs += t.recordMs;
    waitMs += t.waitMs;
    return success();
  };

  Status rendered = success();
  for (;;) {
    rendered = (*renderer)->renderFrames(recorder, options, sink);
    if (!rendered || !source->restartRequested()) break;
    if (source->benchmarkRequested()) {
      // Mission Control's "Start": the benchmark in the window, then the game goes on where it was.
      BenchOutcome outcome = runWindowBenchmark(p, **renderer, (*renderer)->device(), source->keyboard(), mc,
                                                mc.choice(), cli::benchTracesDir(o.benchTraces), o.benchOutput,
                                                lastImage, lastWidth, lastHeight, interrupt.stop());
      mc.setOutcome(std::move(outcome));
      source->benchmarkDone();
    }
    if (source->reportRequested()) {
      // F12 / "Save bug report": on this thread, between two frames, on the session's renderer (report_window.cpp
      // says why); the game goes on where it was.
      WindowReportJob job;
      job.options = options;
      job.dir = o.reportDir;
      job.traceName = std::filesystem::path(o.recordPath).filename().string();
      job.lastFrame = &lastImage;
      job.frameWidth = lastWidth;
      job.frameHeight = lastHeight;
      job.hud = live != nullptr && o.hud;
      job.interrupted = interrupt.stop();
      notice = saveSessionReport(p, **renderer, o, *live, job);
      mc.setReportNotice(*notice);
      source->reportDone();
    }
    // P: the window's native resolution, or back to the requested size; the panel's size, mode and effects.
    if (source->sizeChoice()) {
      o.render.width = (*source->sizeChoice())[0];
      o.render.height = (*source->sizeChoice())[1];
    }
    if (source->accuracyChoice()) options.accuracy = *source->accuracyChoice();
    if (source->savingsChoice()) options.savings = *source->savingsChoice();
    std::uint32_t w = o.render.width, h = o.render.height;
    if (source->nativeResolution()) {
      p.nativeSize(w, h);
      w = std::min(w, frame::kMaxWidth);
      h = std::min(h, frame::kMaxHeight);
    }
    options.width = w;
    options.height = h;
    snapshots.clear();
    std::fprintf(stderr, "radiance: play: render size %ux%u\n", w, h);
    source->restart();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double steady = std::chrono::duration<double>(lastFrame - firstFrame).count();
  const double fps = frames > 1 && steady > 0.0 ? static_cast<double>(frames - 1) / steady : 0.0;
  const std::uint32_t ticks = source->state().game.tick;
  fmt::print(stderr,
             "radiance: play: {} frames, {:.2f} FPS over the {:.1f} s after the first ({:.1f} s with start-up); presenting "
             "cost per frame: upload {:.2f} ms, record+submit {:.2f} ms, waiting for an image {:.2f} ms; validation "
             "messages: {}\n",
             frames, fps, steady, seconds, frames ? uploadMs / static_cast<double>(frames) : 0.0,
             frames ? recordMs / static_cast<double>(frames) : 0.0, frames ? waitMs / static_cast<double>(frames) : 0.0, p.validationMessages() + (*renderer)->validationMessages());
  if (!o.configPath.empty() && live != nullptr) {
    McConfig cfg;
    cfg.damaged = o.configDamaged;
    // --no-hud hides the panel for this run only (scripted screenshots): the saved choice stays the user's.
    cfg.panel = o.hud ? mc.panelShown() : o.panel;
    cfg.vsync = p.state().requested;
    if (cfg.vsync == o.vsync && o.savedVsync) cfg.vsync = o.savedVsync;  // --vsync alone changes no saved default
    std::uint32_t ww = 0, wh = 0;
    p.nativeSize(ww, wh);
    if (ww >= 64 && wh >= 36) {
      cfg.windowWidth = ww;
      cfg.windowHeight = wh;
    }
    // A dialog value still being typed (a custom size such as "99x") is not saved: the last good one stays.
    cfg.bench = mc.choice();
    if (!benchSettings(cfg.bench)) cfg.bench.size = o.benchChoice.size;
    if (!benchSettings(cfg.bench)) cfg.bench = o.benchChoice;
    if (auto s = writeConfig(o.configPath, cfg); !s) {
      std::fprintf(stderr, "radiance: play: warning: %s\n", s.error().message.c_str());
    }
  }
  for (const auto& [tick, path] : shotsLeft) {
    std::fprintf(stderr, "radiance: play: no screenshot of tick %u (%s): the session ended before it\n", tick, path.c_str());
  }

  Exit exit = rendered ? Exit::Ok : rendered.error().exit;
  if (!rendered) cli::report(rendered.error());
  if (!shotsLeft.empty() && exit == Exit::Ok) exit = Exit::CheckFailed;
  if (watching) {
    const auto d = watch->desync();
    fmt::print("watched {}: ticks 0..{} of {}; {}\n", o.watchPath, ticks, o.watch->meta.ticks,
               d ? fmt::format("DESYNC at tick {}", *d) : std::string("in sync with the recording"));
    if (d && exit == Exit::Ok) exit = Exit::CheckFailed;
    return exit;
  }

  // The session's trace, whatever ended it.
  if (live->inputs().empty()) {
    fmt::print("played 0 ticks; no trace written\n");
    return exit;
  }
  const replay::Trace trace = liveTrace(o, *live);
  if (auto s = sameAsLive(trace, *live); !s) {  // written all the same: what was played is kept
    std::fprintf(stderr, "radiance: play: %s\n", s.error().message.c_str());
    exit = Exit::CheckFailed;
  }
  if (auto s = replay::writeTraceFile(o.recordPath, trace); !s) return cli::report(s.error());
  fmt::print("played {} ticks ({:.1f} s of game time), {} render events; trace written to {} (final hash {})\n",
             trace.meta.ticks, trace.meta.ticks / double(sim::kTicksPerSecond), trace.events.size(), o.recordPath,
             cli::hex(trace.hashes.back().whole));
  return exit;
}

}  // namespace rad::play
