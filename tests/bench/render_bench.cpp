// tests/bench/render_bench.cpp — the CPU reference's speed: three fixed frames of bench_1 (ticks 600, 1200, 1800) at
// 480p with the trace's 80-debris cap and 72 steps, on 1 and 2 threads. Prints ms/frame, rays/s and scene-SDF
// evaluations/s. RADIANCE_BENCH_SIZE=WxH overrides the size for a quicker look.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>

#include "render_cpu/render_cpu.h"

namespace {

using namespace rad;

void BM_CpuFrames(benchmark::State& bs) {
  auto trace = replay::readTraceFile(std::string(RADIANCE_TRACES_DIR) + "/bench_1.rtrace");
  if (!trace) {
    bs.SkipWithError(trace.error().message.c_str());
    return;
  }
  frame::RenderOptions options;
  const char* size = std::getenv("RADIANCE_BENCH_SIZE");
  auto parsed = frame::parseSize(size ? size : "480p");
  if (!parsed) {
    bs.SkipWithError(parsed.error().message.c_str());
    return;
  }
  options.width = parsed->width;
  options.height = parsed->height;
  options.steps = 72;
  options.threads = static_cast<unsigned>(bs.range(0));
  std::vector<frame::PackedScene> scenes;
  for (std::uint32_t tick : {600u, 1200u, 1800u}) {
    auto state = replay::stateAt(*trace, tick);
    scenes.push_back(frame::packScene(*state, replay::renderSettingsAt(*trace, tick), options));
  }
  std::uint64_t rays = 0, evals = 0, frames = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : bs) {
    for (const frame::PackedScene& scene : scenes) {
      const render_cpu::CpuFrame f = render_cpu::renderScene(scene, options);
      rays += f.frame.rays;
      evals += f.frame.evals;
      ++frames;
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  bs.counters["ms/frame"] = ms / static_cast<double>(frames);
  bs.counters["rays/s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  bs.counters["sdf_evals/s"] = benchmark::Counter(static_cast<double>(evals), benchmark::Counter::kIsRate);
  bs.counters["debris"] = scenes.front().counts.debris;
}
BENCHMARK(BM_CpuFrames)->Arg(1)->Arg(2)->ArgName("threads")->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
