// tools/play/report_window.h — bug reports from the play window (internal to tools/play/): F12 and Mission Control's
// "Save bug report" write one .rreport (tools/report/report.h, docs/REPORT_FORMAT.md) of the current tick and the
// last seconds of the live session, rendered on the session's own GPU renderer at the play size, mode and effects,
// into --report-dir; the HUD, Mission Control and stdout say where.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "frame/frame.h"
#include "presenter.h"
#include "render_gpu/render_gpu.h"

namespace rad::play {

// The ticks a report from the window holds: `tick` and up to limits::kWindowReportFrames - 1 before it,
// limits::kWindowReportSpacingTicks apart, none before tick 0 (ascending).
frame::FrameSet windowReportTicks(std::uint32_t tick);
// `dir`/radiance_report_<local date>_<time>_tick<T>.rreport; _2, _3, ... appended while that name exists.
std::string windowReportPath(const std::string& dir, std::uint32_t tick);

// What the last report did, for the HUD and Mission Control.
struct ReportNotice {
  bool ok = false;
  std::string text;  // "bug report ... written to PATH" or "bug report not saved: why"
  std::string path;  // the file, when written
  std::chrono::steady_clock::time_point at = std::chrono::steady_clock::now();
};

struct WindowReportJob {
  const replay::Trace* trace = nullptr;  // the live session up to now (its last tick is the report's last frame)
  frame::RenderOptions options;          // the play's size, mode and effects
  std::string dir;                       // --report-dir
  std::string traceName;                 // the trace the session writes when it ends
  // Shown under the progress view (the last presented game frame); no view without the HUD.
  const std::vector<std::uint8_t>* lastFrame = nullptr;
  std::uint32_t frameWidth = 0, frameHeight = 0;
  bool hud = true;
  const std::atomic<bool>* interrupted = nullptr;  // Ctrl-C: stop after the current frame, nothing written
  std::chrono::steady_clock::time_point requested = std::chrono::steady_clock::now();  // the key press (timing)
};

// A notice of a report not saved, and its line on stderr.
ReportNotice reportNotSaved(const std::string& why);

// Renders the report's frames on `renderer` and writes the file (atomically: a temporary file, then a rename). Never
// ends the session: a failure is a notice (and a line on stderr). Prints the stdout line on success.
ReportNotice saveWindowReport(Presenter& presenter, render_gpu::GpuRenderer& renderer, const WindowReportJob& job);

}  // namespace rad::play
