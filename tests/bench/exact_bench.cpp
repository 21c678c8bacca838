// tests/bench/exact_bench.cpp — ns per call of shade/exact.h's correctly rounded division and square root compiled as
// C++ (the GPU runs the same code as GLSL), next to the CPU's own instructions. Inputs are pregenerated normal floats
// whose quotients stay normal, so the figure is the routine's cost, not the generator's.
#include <benchmark/benchmark.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "shade/exact.h"

namespace {

constexpr std::size_t kInputs = 4096;

std::vector<float> inputs(std::uint64_t seed) {
  std::vector<float> v(kInputs);
  for (float& x : v) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    const auto bits = static_cast<std::uint32_t>(seed >> 32);
    const std::uint32_t e = 64u + (bits >> 23) % 128u;  // [2^-63, 2^64]: every quotient stays normal
    x = std::bit_cast<float>((bits & 0x807FFFFFu) | (e << 23));
  }
  return v;
}

template <typename F>
void run(benchmark::State& state, F f) {
  const std::vector<float> a = inputs(1), b = inputs(2);
  for (auto _ : state) {
    for (std::size_t i = 0; i < kInputs; ++i) benchmark::DoNotOptimize(f(a[i], b[i]));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kInputs));
  state.counters["ns/call"] = benchmark::Counter(static_cast<double>(state.iterations() * kInputs),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ExactDiv(benchmark::State& s) { run(s, [](float x, float y) { return rad::shade::exactDiv(x, y); }); }
void BM_ExactSqrt(benchmark::State& s) { run(s, [](float x, float) { return rad::shade::exactSqrt(std::fabs(x)); }); }
void BM_IeeeDiv(benchmark::State& s) { run(s, [](float x, float y) { return x / y; }); }
void BM_IeeeSqrt(benchmark::State& s) { run(s, [](float x, float) { return std::sqrt(std::fabs(x)); }); }
BENCHMARK(BM_ExactDiv);
BENCHMARK(BM_ExactSqrt);
BENCHMARK(BM_IeeeDiv);
BENCHMARK(BM_IeeeSqrt);

}  // namespace

BENCHMARK_MAIN();
