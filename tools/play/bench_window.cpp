// tools/play/bench_window.cpp — the benchmark run from the window: the same engine as `radiance bench`
// (bench::runBenchmark with the CLI's reference renderer, environment, result writers and summary, from
// tools/play/play.h), the window as its second front end.
//
// What is measured does not change: the protocol runs on its own thread with images off (nothing read back, as in the
// CLI), and the window thread only polls input and presents the last live frame with the progress view over it, at
// 4 Hz — so the measured frames are never presented and VSync cannot cap them. The presenting still costs the
// machine a little (on lavapipe, CPU time beside the renderer's): docs/ARCHITECTURE.md ("Mission Control").
#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "mission_control.h"
#include "tools/play/play.h"

namespace rad::play {

BenchOutcome runWindowBenchmark(Presenter& presenter, frame::Renderer& renderer, const render_gpu::DeviceInfo& device,
                                Keyboard* keyboard, MissionControl& mc, const BenchChoice& choice,
                                const std::string& tracesDir, const std::string& outputDir,
                                const std::vector<std::uint8_t>& lastFrame, std::uint32_t frameWidth,
                                std::uint32_t frameHeight, const std::atomic<bool>* interrupted) {
  BenchOutcome out;
  out.command = benchCommandLine(choice);
  auto settings = benchSettings(choice);
  if (!settings) {
    out.error = settings.error().message;
    return out;
  }
  auto output = cli::makeOutputDirectory(outputDir);
  if (!output) {
    out.error = output.error().message;
    return out;
  }
  std::fprintf(stderr, "radiance: play: benchmark from the window (the same as `%s`)\n", out.command.c_str());
  const Vsync before = presenter.state().requested;
  presenter.setVsync(choice.vsync);
  if (choice.vsync != Vsync::Off) {
    out.vsyncNote = fmt::format("VSync {} while it ran: the measured frames are not presented, so it capped nothing",
                                vsyncName(choice.vsync));
  }
  const bench::Environment env = cli::benchEnvironment(&device);
  std::unique_ptr<frame::Renderer> reference = cli::makeBenchReference();

  std::mutex m;
  BenchProgress view;
  view.width = settings->width;
  view.height = settings->height;
  view.frameStep = settings->frameStep;
  view.runs = settings->runs;
  std::atomic<bool> stop{false}, done{false};
  bool quit = false;  // Q: after the files are written, the session ends as if the window were closed
  Result<bench::BenchResult> result = Error{Exit::CheckFailed, "not run"};
  std::thread worker([&] {
    bench::RunHooks hooks{[&](const bench::Progress& p) {
                            std::lock_guard<std::mutex> lock(m);
                            view.progress = p;
                          },
                          &stop};
    result = bench::runBenchmark(*settings, tracesDir, renderer, *reference, hooks, [&](const bench::Sample& s) {
      std::lock_guard<std::mutex> lock(m);
      view.sample = s;
    });
    done = true;
  });

  if (keyboard != nullptr) keyboard->setTable(benchBindings());
  std::vector<Command> posted;
  const auto post = [&](const Command& c) { posted.push_back(c); };
  while (!done) {
    if (GLFWwindow* w = presenter.window()) {
      glfwPollEvents();
      if (glfwWindowShouldClose(w)) stop = true;
    }
    if (interrupted != nullptr && interrupted->load()) stop = true;
    if (keyboard != nullptr) {
      for (Action a : keyboard->takePresses()) posted.push_back({a});
    }
    for (const Command& c : posted) {
      if (c.action == Action::CancelBenchmark) stop = true;
      if (c.action == Action::Quit) stop = quit = true;
    }
    posted.clear();
    BenchProgress shown;
    {
      std::lock_guard<std::mutex> lock(m);
      shown = view;
    }
    shown.cancelling = stop;
    const auto draw = [&] { mc.drawBenchmark(shown, post); };
    if (auto s = presenter.present(lastFrame.data(), frameWidth, frameHeight, draw, nullptr, nullptr, nullptr); !s) {
      std::fprintf(stderr, "radiance: play: presenting during the benchmark: %s\n", s.error().message.c_str());
    }
    mc.endFrame();
    for (int i = 0; i < 25 && !done; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  worker.join();
  if (keyboard != nullptr) keyboard->setTable(liveBindings());
  if (GLFWwindow* w = presenter.window(); quit && w != nullptr) glfwSetWindowShouldClose(w, GLFW_TRUE);
  presenter.setVsync(before);
  if (!result) {
    out.error = result.error().message;
    std::fprintf(stderr, "radiance: play: benchmark: %s\n", out.error.c_str());
    return out;
  }
  cli::setBenchEnvironment(*result, env);
  const Status written = cli::writeBenchResults(*result, outputDir, out.reportPath);
  cli::printBenchSummary(*result, out.reportPath);
  std::fflush(stdout);
  if (!written) {
    out.error = written.error().message;
    return out;
  }
  out.result = std::move(*result);
  return out;
}

}  // namespace rad::play
