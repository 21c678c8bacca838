// tools/play/session.h — the play loop (internal to tools/play/): what a session is given, the frame sources it
// renders (the live game, or a trace being watched), and the loop that hands frames from the renderer to the
// presenter and, at the end, writes the session's trace.
//
// The sim steps on a 60 ticks/s wall-clock accumulator (at most limits::kMaxCatchUpTicks per frame, the rest of a long
// stall is dropped: time, never determinism); every rendered frame shows the latest state; a tick that a
// screenshot or --quit-after-ticks names is always rendered (stepping stops there for that frame).
#pragma once
#include <array>
#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "actions.h"
#include "frame/frame.h"
#include "hud.h"
#include "mission_control.h"
#include "presenter.h"

namespace rad::play {

struct SessionOptions {
  frame::RenderOptions render;           // size, mode, effects; displayOnly
  std::uint32_t windowWidth = 0, windowHeight = 0;
  sim::StartOptions start;
  bool debrisOff = false;                // live play: debris switched off at the first tick (--debris 0)
  Vsync vsync = Vsync::Off;
  // The VSync the config file held: a --vsync on the command line is for its run only, so the file keeps this one
  // unless V changed the mode during the session. None: no config read (the session's mode is saved).
  std::optional<Vsync> savedVsync;
  PresenterKind presenter = PresenterKind::Window;
  std::string device;
  bool hud = true;
  std::string recordPath;                // live play: where the trace goes
  std::optional<replay::Script> script;  // live play: applied on top of the keyboard
  std::optional<std::uint32_t> quitAfterTicks;
  std::map<std::uint32_t, std::string> screenshots;  // tick -> PNG path
  std::optional<replay::Trace> watch;    // watch mode
  std::string watchPath;
  // Mission Control.
  bool panel = true;                     // shown at start (Tab toggles; --no-hud hides it with the HUD)
  std::string uiLayoutPath;              // --ui-layout: control rectangles as JSON, rewritten when they change
  std::string configPath;                // Mission Control's own state (empty: none kept)
  bool configDamaged = false;            // read damaged: the file is kept as .damaged when the state is written
  std::string benchOutput;               // where the window's benchmark writes its three files
  std::string benchTraces = "traces";
  BenchChoice benchChoice;               // the dialog's last settings (from the config file)
  std::string reportDir;                 // where F12 and "Save bug report" write their .rreport files
};

// Runs a session; the exit status of the `play` command.
Exit runSession(SessionOptions& options);

// The clock and the window plumbing that both sources share.
class PlaySource : public frame::FrameSource {
 public:
  PlaySource(Presenter& presenter, const SessionOptions& options, const std::atomic<bool>* interrupted);
  const sim::State& state() const override { return state_; }
  // After an End: was it for a restart (new render size) rather than the end of the session?
  bool restartRequested() const { return restart_; }
  void restart() {
    restart_ = false;
    jumpPending_ = true;
  }
  bool paused() const { return paused_; }
  bool showKeys() const { return showKeys_; }
  bool nativeResolution() const { return native_; }
  // Mission Control: controls post the Command of their row of the action table, as keys do.
  void post(const Command& c) { posted_.push_back(c); }
  void setMissionControl(MissionControl* mc) { mc_ = mc; }
  Keyboard* keyboard() { return keyboard_.get(); }
  // Render options the panel asked for (size, mode, effects), applied at the restart.
  std::optional<std::array<std::uint32_t, 2>> sizeChoice() const { return sizeChoice_; }
  std::optional<frame::Accuracy> accuracyChoice() const { return accuracy_; }
  std::optional<std::uint32_t> savingsChoice() const { return savings_; }
  // After an End: "Start" in the benchmark dialog (the session runs it, then restarts the game).
  bool benchmarkRequested() const { return bench_; }
  void benchmarkDone() { bench_ = false; }
  // After an End: F12 or "Save bug report" (the session writes the report between frames, then restarts the game).
  bool reportRequested() const { return report_; }
  void reportDone() { report_ = false; }

 protected:
  // Polls the window; false when the session ends (Q, window closed, Ctrl-C). Keys and posted controls become
  // Commands; window and Mission Control actions are handled here, the rest returned.
  bool poll(std::vector<Command>& rest);
  void mcHandle(const Command& c);
  // Ticks due on the clock at `rate` ticks per second of wall time (0 while paused), at most limits::kMaxCatchUpTicks
  // times the speed (rate over 60 ticks/s, at least 1).
  std::uint32_t ticksDue(double rate);
  // `n` ticks from the current tick, cut so that a screenshot tick or the quit tick is rendered.
  std::uint32_t limitTicks(std::uint32_t n) const;
  bool atQuitTick() const { return quitAt_ && state_.game.tick >= *quitAt_; }

  Presenter& presenter_;
  const SessionOptions& options_;
  const std::atomic<bool>* interrupted_;
  std::unique_ptr<Keyboard> keyboard_;
  sim::State state_{};
  bool jumpPending_ = true;
  bool restart_ = false;
  bool paused_ = false;
  bool showKeys_ = false;
  bool native_ = false;
  std::optional<std::uint32_t> quitAt_;
  std::deque<Command> posted_;
  MissionControl* mc_ = nullptr;
  std::optional<std::array<std::uint32_t, 2>> sizeChoice_;
  std::optional<frame::Accuracy> accuracy_;
  std::optional<std::uint32_t> savings_;
  bool bench_ = false;
  bool report_ = false;

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  double accumulator_ = 0.0;
};

// The live game: keyboard (and --script) in, every tick's input and every render-setting change kept.
class LiveSource final : public PlaySource {
 public:
  LiveSource(Presenter& presenter, const SessionOptions& options, const std::atomic<bool>* interrupted);
  Result<frame::Advance> advance(const frame::TickHook& onTick) override;
  replay::RenderSettings settings() const override { return settings_; }
  const std::vector<sim::Input>& inputs() const { return inputs_; }
  const std::vector<replay::RenderEvent>& events() const { return events_; }
  const replay::RenderSettings& initialSettings() const { return initial_; }

 private:
  void changeSetting(replay::RenderSetting setting, float value, std::uint32_t tick);
  // A poll's commands: sim buttons queued for their ticks, setting changes at the current tick.
  void takeCommands(const std::vector<Command>& commands);
  // The ticks due on the clock: their inputs kept, the sim stepped, `onTick` called after each.
  Status stepTicks(const frame::TickHook& onTick);
  std::vector<sim::Input> inputs_;
  std::vector<replay::RenderEvent> events_;
  replay::RenderSettings initial_, settings_;
  std::deque<std::uint16_t> pressed_;  // button presses waiting for their tick, oldest first
  std::uint16_t panelHeld_ = 0;        // paddle buttons held down in the panel since the last tick
  std::size_t nextScriptEvent_ = 0;
};

// A trace being watched: transport keys, seeking through keyframes, the recorded hashes checked every tick.
class WatchSource final : public PlaySource {
 public:
  WatchSource(Presenter& presenter, const SessionOptions& options, const std::atomic<bool>* interrupted);
  Result<frame::Advance> advance(const frame::TickHook& onTick) override;
  replay::RenderSettings settings() const override;
  double speed() const { return speed_; }
  // The speed the last second of playing reached (ticks stepped over wall time, over 60 ticks/s); 0 when not known
  // (paused, or less than a second since the last seek or speed change).
  double achievedSpeed() const { return achieved_; }
  std::optional<std::uint32_t> desync() const { return desync_; }

 private:
  Status seek(std::int64_t tick);
  void restartSpeedWindow();
  void measureSpeed(std::uint32_t stepped);
  const replay::Trace& trace_;
  double speed_ = 1.0;
  std::chrono::steady_clock::time_point windowStart_ = std::chrono::steady_clock::now();
  std::uint32_t windowTicks_ = 0;
  double achieved_ = 0.0;
  std::optional<std::uint32_t> desync_;
};

}  // namespace rad::play
