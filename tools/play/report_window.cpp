// tools/play/report_window.cpp — F12 / "Save bug report": the window's front end of report::createReport (the CLI's
// is `radiance report create`, tools/cmd_report.cpp), and the device description both front ends record.
//
// Where the work runs: on the play thread, between two game frames (the session ends the current render, calls
// saveWindowReport, then restarts the game where it was, as for a new render size). The report's frames are
// rendered by the session's own GPU renderer, which the game would otherwise be using, so a worker thread would
// not let the game go on; it would only keep the window repainting. Each report frame costs about what a game frame
// at the same size costs (plus reading back the HDR image and the primary-ray diagnostics), so presenting the
// progress view after every frame keeps the window as responsive as the game itself was, and nothing else competes
// for lavapipe's CPU threads meanwhile. The game clock drops the time the save took (limits::kMaxCatchUpTicks), as for any
// stall: the game does not jump ahead.
#include "report_window.h"

#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>

#include <cstdio>
#include <filesystem>
#include <functional>

#include "base/clock.h"
#include "base/limits.h"
#include "base/text.h"
#include "tools/cli.h"
#include "tools/play/play.h"
#include "tools/report/report.h"

namespace rad::cli {

report::Device reportDevice(const render_gpu::DeviceInfo& d) {
  report::Device r;
  r.name = d.name;
  r.type = d.type;
  r.driver = d.driverName;
  r.driverInfo = d.driverInfo;
  r.vulkan = d.apiVersion;
  r.driverVersion = d.driverVersion;
  r.uuid = d.uuid;
  r.vendorId = d.vendorId;
  r.deviceId = d.deviceId;
  r.floatControlsKnown = d.floatControlsKnown;
  r.denormPreserveFloat32 = d.denormPreserveFloat32;
  r.denormFlushToZeroFloat32 = d.denormFlushToZeroFloat32;
  r.roundingModeRteFloat32 = d.roundingModeRteFloat32;
  r.signedZeroInfNanPreserveFloat32 = d.signedZeroInfNanPreserveFloat32;
  return r;
}

}  // namespace rad::cli

namespace rad::play {

frame::FrameSet windowReportTicks(std::uint32_t tick) {
  frame::FrameSet set;
  for (std::uint32_t k = limits::kWindowReportFrames; k-- > 0;) {
    const std::uint64_t back = std::uint64_t{k} * limits::kWindowReportSpacingTicks;
    if (back <= tick) set.ticks.push_back(tick - static_cast<std::uint32_t>(back));
  }
  return set;
}

std::string windowReportPath(const std::string& dir, std::uint32_t tick) {
  const std::string stamp = formatNow("radiance_report_%Y-%m-%d_%H%M%S");
  const std::string stem = fmt::format("{}/{}_tick{}", dir, stamp, tick);
  std::string path = stem + ".rreport";
  for (int n = 2; std::filesystem::exists(path); ++n) path = fmt::format("{}_{}.rreport", stem, n);
  return path;
}

namespace {

// "tick 36" or "ticks 872..1052".
std::string tickRange(const frame::FrameSet& frames) {
  if (frames.ticks.size() == 1) return fmt::format("tick {}", frames.ticks.front());
  return fmt::format("ticks {}..{}", frames.ticks.front(), frames.ticks.back());
}

std::string framesText(std::size_t n) { return counted(n, "frame"); }

// The last game frame with the report's view over it (nothing to draw on without the HUD). ImGui keeps a new
// auto-sized window hidden for its first frame and sizes it from the frame before, so a view whose lines change width
// is presented `times` times.
void showView(Presenter& presenter, const WindowReportJob& job, const std::function<void()>& body, int times = 1) {
  if (!job.hud || job.lastFrame == nullptr || job.lastFrame->empty()) return;
  const auto draw = [&] {
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowBgAlpha(0.9f);
    const ImGuiWindowFlags flags = ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoInputs;
    if (ImGui::Begin("Bug report", nullptr, flags)) body();
    ImGui::End();
  };
  for (int i = 0; i < times; ++i) {
    if (auto s = presenter.present(job.lastFrame->data(), job.frameWidth, job.frameHeight, draw, nullptr, nullptr,
                                   nullptr);
        !s) {
      std::fprintf(stderr, "radiance: play: presenting the bug report's view: %s\n", s.error().message.c_str());
      return;
    }
  }
}

// While the frames render: one step per frame. Its lines are no wider than the bar, so its width stays put.
void showProgress(Presenter& presenter, const WindowReportJob& job, std::size_t done, std::size_t total,
                  std::uint32_t tick, int times = 1) {
  showView(presenter, job, [&] {
    ImGui::Text("saving: %s at %ux%u, %s mode", framesText(total).c_str(), job.options.width, job.options.height,
                std::string(frame::accuracyName(job.options.accuracy)).c_str());
    const std::string bar = done == 0 ? std::string("starting") : fmt::format("{} of {}: tick {}", done, total, tick);
    ImGui::ProgressBar(total ? static_cast<float>(done) / static_cast<float>(total) : 0.0f, ImVec2(320, 0), bar.c_str());
    ImGui::TextDisabled("the game goes on when the file is written");
  }, times);
}

// What came of it, shown until the game's next frame replaces it (at 480p on a software device, many seconds).
void showOutcome(Presenter& presenter, const WindowReportJob& job, const ReportNotice& n) {
  showView(presenter, job, [&] {
    ImGui::TextColored(n.ok ? ImVec4(0.4f, 1.0f, 0.4f, 1.0f) : ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "%s", n.text.c_str());
    ImGui::TextDisabled("the game goes on");
  }, 2);
}

}  // namespace

ReportNotice reportNotSaved(const std::string& why) {
  std::fprintf(stderr, "radiance: play: bug report not saved: %s\n", why.c_str());
  ReportNotice n;
  n.text = "bug report not saved: " + why;
  return n;
}

namespace {

ReportNotice makeReport(Presenter& presenter, render_gpu::GpuRenderer& renderer, const WindowReportJob& job) {
  const std::uint32_t tick = job.trace->meta.ticks;
  if (tick == 0) return reportNotSaved("no tick played yet");
  auto output = cli::makeOutputDirectory(job.dir);
  if (!output) return reportNotSaved(output.error().message);
  const frame::FrameSet frames = windowReportTicks(tick);
  const std::size_t total = frames.ticks.size();
  std::fprintf(stderr, "radiance: play: saving a bug report: %s, %s at %ux%u\n", tickRange(frames).c_str(),
               framesText(total).c_str(), job.options.width, job.options.height);
  showProgress(presenter, job, 0, total, 0, 2);

  // Closing the window or Ctrl-C while it renders abandons the report (nothing written); the session then ends.
  std::atomic<bool> stop{false};
  std::size_t done = 0;
  report::CreateOptions o;
  o.frames = frames;
  o.options = job.options;
  o.backend = "gpu";
  o.device = cli::reportDevice(renderer.device());
  o.note = fmt::format("saved from the play window at tick {}", tick);
  o.traceName = job.traceName;
  o.build = cli::currentBuild();
  o.stop = &stop;
  o.progress = [&](std::uint32_t t, const char*) {
    ++done;
    if (GLFWwindow* w = presenter.window()) {
      glfwPollEvents();
      if (glfwWindowShouldClose(w)) stop = true;
    }
    if (job.interrupted != nullptr && job.interrupted->load()) stop = true;
    showProgress(presenter, job, done, total, t);
  };
  auto made = report::createReport(o, *job.trace, renderer, nullptr);
  if (!made) return reportNotSaved(made.error().message);
  const std::string path = windowReportPath(job.dir, tick);
  const std::vector<std::uint8_t> bytes = report::encodeReport(*made);
  if (auto s = replay::writeFileAtomically(path, bytes); !s) return reportNotSaved(s.error().message);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.requested).count();
  ReportNotice n;
  n.ok = true;
  n.path = path;
  n.text = fmt::format("bug report of {} written to {}", tickRange(frames), path);
  fmt::print("bug report of {} ({} at {}x{}, {} mode) written to {} ({} bytes, {:.1f} s)\n", tickRange(frames),
             framesText(total), job.options.width, job.options.height, frame::accuracyName(job.options.accuracy), path,
             bytes.size(), seconds);
  std::fflush(stdout);  // the line is for whoever watches the log while the game goes on
  return n;
}

}  // namespace

ReportNotice saveWindowReport(Presenter& presenter, render_gpu::GpuRenderer& renderer, const WindowReportJob& job) {
  ReportNotice n = makeReport(presenter, renderer, job);
  showOutcome(presenter, job, n);
  return n;
}

}  // namespace rad::play
