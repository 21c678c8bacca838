// tools/play/mission_control.h — Mission Control (internal to tools/play/): the panel (every setting and every key of
// the action table as a control), the benchmark's dialog, its progress view and its results, the --ui-layout dump,
// and the panel's own state kept in a small config file.
//
// Every control is a row of the action table (actions.h): drawing it records its rectangle under the row's label and
// a click posts the row's Command to the frame source, where a key press of the same row lands too. The dialog's
// fields (preset, size, debris, VSync, steps, effects, runs) are the one exception: they edit the dialog's settings,
// and "Start" (a row of the table) hands them to the session.
#pragma once
#include <array>
#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "actions.h"
#include "hud.h"
#include "presenter.h"
#include "render_gpu/render_gpu.h"
#include "report_window.h"
#include "tools/bench/bench.h"

namespace rad::play {

// The dialog's choice: a quick preset, or custom (resolution, debris, VSync, steps, effects); 1 or 4 runs.
struct BenchChoice {
  std::string preset = "default";  // default, rtx5090, extreme, custom
  std::string size = "480p";       // custom: 480p, 720p, 1080p, 2.5k, 4k or WxH
  int debris = 80;                 // custom: 0, 80, 320, 640 (or any of 0, 8..8192)
  int steps = 72;                  // custom
  int frameStep = 1;               // custom: render every k-th tick (1, 2, 3 or 6), as `bench --frame-step`
  bool effectsAll = true;          // custom: effects all (the scored reference workload) or needed
  Vsync vsync = Vsync::Off;        // the window's presentation while it runs (measured frames are not presented)
  bool multi = false;              // 4 x 40 s instead of 1 x 40 s
};
// The settings `radiance bench` would run for the same choice, and that command line.
Result<bench::Settings> benchSettings(const BenchChoice& c);
std::string benchCommandLine(const BenchChoice& c);

// What the progress view shows (filled by the benchmark's thread, read by the window's).
struct BenchProgress {
  bench::Progress progress;
  std::optional<bench::Sample> sample;
  std::uint32_t width = 0, height = 0, frameStep = 1, runs = 1;
  bool cancelling = false;
};

// The results view.
struct BenchOutcome {
  bench::BenchResult result;
  std::string reportPath, error, vsyncNote, command;
  std::string openMessage;  // what "Open report" did
};

// The panel's state file: $XDG_CONFIG_HOME/radiance/mission_control.json (else ~/.config/radiance/...).
std::string defaultConfigPath();
struct McConfig {
  bool panel = true;
  std::optional<std::uint32_t> windowWidth, windowHeight;
  std::optional<Vsync> vsync;
  BenchChoice bench;
  // Read from a file that was damaged, whole or in part: writing keeps that file as PATH.damaged, so that what the
  // user wrote by hand is never lost to the defaults.
  bool damaged = false;
};
// A damaged file: the defaults (for the part, or the whole), and a warning on stderr.
McConfig readConfig(const std::string& path);
Status writeConfig(const std::string& path, const McConfig& c);

// What the panel shows of the live game.
struct PanelInfo {
  HudInfo hud;
  double fps = 0.0, gpuMs = 0.0;
  std::vector<float> fpsGraph, gpuGraph;  // the last 10 s
  frame::Accuracy accuracy = frame::Accuracy::Fast;
  bool effectsAll = false, native = false;
};

class MissionControl {
 public:
  MissionControl(bool panel, std::string layoutPath, const BenchChoice& bench);
  // A Command of the panel's own (Tab, the dialog and the results).
  void handle(const Command& c);
  bool panelShown() const { return panel_; }
  const BenchChoice& choice() const { return choice_; }
  // Between ImGui::NewFrame and ImGui::Render. `post` takes the Command of a clicked control.
  void drawLive(const PanelInfo& info, const std::function<void(const Command&)>& post);
  void drawBenchmark(const BenchProgress& p, const std::function<void(const Command&)>& post);
  // A window's rectangle for --ui-layout under `label` (the HUD's: "HUD window", "key map window", which no control
  // takes); nullopt: not shown this frame. After drawLive, which starts the layout anew.
  void recordWindow(const char* label, const std::optional<std::array<int, 4>>& rect);
  // After ImGui::Render: rewrites --ui-layout when a rectangle changed.
  void endFrame();
  void setOutcome(BenchOutcome o) { outcome_ = std::move(o); }
  // The last bug report's line, kept under "Save bug report".
  void setReportNotice(ReportNotice n) { report_ = std::move(n); }

 private:
  bool button(const char* control, const std::function<void(const Command&)>& post, bool selected = false);
  void record(const char* label);
  void drawDialog(const std::function<void(const Command&)>& post);
  void drawOutcome(const std::function<void(const Command&)>& post);
  void drawReportNotice();

  bool panel_;
  std::string layoutPath_;
  BenchChoice choice_;
  bool dialog_ = false;
  char sizeText_[32] = "96x54";
  std::optional<BenchOutcome> outcome_;
  std::optional<ReportNotice> report_;
  std::map<std::string, std::array<int, 4>> layout_, written_;
  std::map<std::string, float> pending_;  // a slider's value while it is held
};

// Runs the benchmark in the window: bench::runBenchmark (the engine of `radiance bench`) on its own thread with
// `renderer`, the window showing progress at 4 Hz over `lastFrame` (images stay off for the measured frames, as in
// the CLI); Esc, closing the window or Ctrl-C cancel (files kept, marked incomplete). Writes the three result files
// and prints the CLI's summary.
BenchOutcome runWindowBenchmark(Presenter& presenter, frame::Renderer& renderer, const render_gpu::DeviceInfo& device,
                                Keyboard* keyboard, MissionControl& mc, const BenchChoice& choice,
                                const std::string& tracesDir, const std::string& outputDir,
                                const std::vector<std::uint8_t>& lastFrame, std::uint32_t frameWidth,
                                std::uint32_t frameHeight, const std::atomic<bool>* interrupted);

}  // namespace rad::play
