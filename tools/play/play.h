// tools/play/play.h — `radiance play`: the game in a window. Public interface of `radiance_play`.
//
// The live game renders through the same Vulkan compute path as `render` and `bench` (render_gpu's
// frame::Renderer, fed by a live frame source), presents through one of three presenters (a GLFW window, a
// VK_EXT_headless_surface swapchain, an offscreen ring), draws a Dear ImGui HUD and the Mission Control panel over
// it, and writes every session as a trace that verifies and replays to what was on screen. `--trace FILE` watches a
// recorded trace instead. Mission Control's "Launch Benchmark" runs bench::runBenchmark, the engine `radiance bench`
// runs, with the helpers below; F12 ("Save bug report") runs report::createReport, the engine of `radiance report
// create`.
#pragma once
#include <memory>
#include <string>

#include "frame/frame.h"
#include "render_gpu/render_gpu.h"
#include "tools/bench/bench.h"
#include "tools/cli.h"
#include "tools/report/report.h"

namespace rad::cli {

void addPlayCommand(CLI::App& app, Runner& run);

// ---- The benchmark's two front ends share these ---------------------------------------------------------------------
// Defined by the `radiance` executable (tools/cmd_bench.cpp, the CLI front end): the CPU reference lives in
// render_cpu, which the play component may not depend on, so the executable that links both provides it.

// The CPU reference the benchmark verifies against.
std::unique_ptr<frame::Renderer> makeBenchReference();
// What the result says about the machine: the GPU's name, driver and Vulkan version (nullptr: the CPU back end).
bench::Environment benchEnvironment(const render_gpu::DeviceInfo* gpu);
void setBenchEnvironment(bench::BenchResult& r, const bench::Environment& env);
// `--traces`: "traces" falls back to the source tree's traces/ when the current directory has none.
std::string benchTracesDir(const std::string& requested);
// The three result files (JSON, telemetry CSV, HTML report) in `dir`, each written atomically.
Status writeBenchResults(const bench::BenchResult& r, const std::string& dir, std::string& reportPath);
// The one-screen summary on stdout.
void printBenchSummary(const bench::BenchResult& r, const std::string& reportPath);

// ---- Bug reports: `radiance report create` and the window's F12 share this --------------------------------------
// Defined here (tools/play/report_window.cpp): the play component is the one that sees both render_gpu and report.

// The GPU's description as a report records it (what `radiance devices` prints).
report::Device reportDevice(const render_gpu::DeviceInfo& device);

}  // namespace rad::cli
