// tests/bench/sim_bench.cpp — how fast the deterministic core runs, on one core:
//   BM_Tick/N            simulated ticks per second with N active debris particles (80, 640, 8192)
//   BM_VerifyTrace       re-simulating and checking a canonical 40 s trace (bench_1)
//   BM_TraceSize         bytes of a 40 s trace with and without keyframes (counters, not time)
#include <benchmark/benchmark.h>

#include "replay/replay.h"

namespace {

using namespace rad;

sim::State stateWithDebris(int count) {
  // The cap equals the count, so destroyed bricks add no particles and N stays N for the whole run.
  const auto cap = static_cast<std::uint32_t>(count < 8 ? 8 : count);
  sim::State s = sim::makeInitialState({.seed = 1, .level = 0, .debrisCap = cap, .autoplay = true});
  for (int i = 0; i < count; ++i) {
    const float f = static_cast<float>(i);
    sim::Particle p;
    // Spread over the arena, moving: a realistic mix of flying, bouncing and resting particles.
    p.pos = {-18.0f + static_cast<float>(i % 37), -10.0f + static_cast<float>(i % 23), 0.0f, 1.0f};
    p.vel = {0.01f * static_cast<float>(i % 7) - 0.03f, 0.05f, 0.002f * static_cast<float>(i % 5), 0.1f};
    p.color = {1.0f, 0.5f, 0.25f, f * 0.01f};
    s.debris.push_back(p);
  }
  return s;
}

void BM_Tick(benchmark::State& bs) {
  sim::State s = stateWithDebris(static_cast<int>(bs.range(0)));
  for (auto _ : bs) {
    sim::step(s, sim::Input{});
    benchmark::DoNotOptimize(sim::hashState(s).whole);
  }
  bs.counters["ticks/s"] = benchmark::Counter(static_cast<double>(bs.iterations()), benchmark::Counter::kIsRate);
  bs.counters["debris"] = static_cast<double>(sim::debrisCount(s));
}
BENCHMARK(BM_Tick)->Arg(80)->Arg(640)->Arg(8192)->Unit(benchmark::kMicrosecond);

void BM_VerifyTrace(benchmark::State& bs) {
  auto t = replay::readTraceFile(std::string(RADIANCE_TRACES_DIR) + "/bench_1.rtrace");
  if (!t) {
    bs.SkipWithError(t.error().message.c_str());
    return;
  }
  for (auto _ : bs) {
    auto r = replay::verify(*t);
    benchmark::DoNotOptimize(r.ok());
  }
  bs.counters["ticks"] = t->meta.ticks;
}
BENCHMARK(BM_VerifyTrace)->Unit(benchmark::kMillisecond);

void BM_TraceSize(benchmark::State& bs) {
  auto t = replay::readTraceFile(std::string(RADIANCE_TRACES_DIR) + "/bench_1.rtrace");
  if (!t) {
    bs.SkipWithError(t.error().message.c_str());
    return;
  }
  replay::Metadata m = t->meta;
  m.keyframeInterval = static_cast<std::uint32_t>(bs.range(0));
  std::size_t bytes = 0;
  for (auto _ : bs) bytes = replay::encodeTrace(replay::record(m, replay::Script{t->inputs, t->events})).size();
  bs.counters["bytes"] = static_cast<double>(bytes);
  bs.counters["keyframe_interval"] = static_cast<double>(m.keyframeInterval);
}
BENCHMARK(BM_TraceSize)->Arg(0)->Arg(600)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
