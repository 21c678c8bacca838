// tools/bench/score.cpp — the score, the outlier rules and the statistics, exactly as docs/RULES.md ("The benchmark") states them.
//
// Everything here is double precision over the telemetry as written to the CSV (shortest round-trip decimal), so
// `radiance score` on a benchmark's own CSV reproduces the benchmark's score to the last bit.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include <fmt/format.h>

#include "bench.h"

namespace rad::bench {

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double position = p * static_cast<double>(values.size() - 1);
  const std::size_t lower = static_cast<std::size_t>(std::floor(position));
  if (lower + 1 >= values.size()) return values.back();
  const double fraction = position - static_cast<double>(lower);
  return values[lower] + fraction * (values[lower + 1] - values[lower]);
}

std::vector<std::uint8_t> findOutliers(std::span<const double> f) {
  const std::size_t n = f.size();
  std::vector<std::uint8_t> flags(n, 0);
  if (n < 3) return flags;
  const std::vector<double> all(f.begin(), f.end());
  const double p10 = percentile(all, 0.10), p90 = percentile(all, 0.90);
  const auto highExtreme = [&](std::size_t i) { return f[i] >= p90; };
  const auto lowExtreme = [&](std::size_t i) { return f[i] <= p10; };

  // Single spikes: interior samples that stand out from both neighbours.
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double nb = (f[i - 1] + f[i + 1]) / 2.0;
    if (highExtreme(i) && f[i] > f[i - 1] && f[i] > f[i + 1] && f[i] > 1.4 * nb) flags[i] |= kHighSpike;
    if (lowExtreme(i) && f[i] < f[i - 1] && f[i] < f[i + 1] && f[i] < 0.6 * nb) flags[i] |= kLowSpike;
  }
  // High bursts of 2 to 4 samples with a neighbour on each side. Low dips are never bursts: sustained low FPS is load.
  for (std::size_t length = 2; length <= 4; ++length) {
    for (std::size_t s = 1; s + length <= n - 1; ++s) {
      bool allHigh = true;
      double sum = 0.0;
      for (std::size_t i = s; i < s + length; ++i) {
        allHigh = allHigh && highExtreme(i);
        sum += f[i];
      }
      const double b = sum / static_cast<double>(length);
      const double before = f[s - 1], after = f[s + length];
      const double c = (before + after) / 2.0;
      if (allHigh && b > before && b > after && b > 1.5 * c) {
        for (std::size_t i = s; i < s + length; ++i) flags[i] |= kHighBurst;
      }
    }
  }
  return flags;
}

std::string outlierReason(std::uint8_t flags) {
  std::string out;
  const auto add = [&](const char* what) { out += out.empty() ? what : std::string(", ") + what; };
  if (flags & kHighSpike) add("high spike");
  if (flags & kLowSpike) add("low spike");
  if (flags & kHighBurst) add("high burst");
  return out;
}

double sampleScore(const Sample& s, std::uint32_t width, std::uint32_t height) {
  const double resolution = std::sqrt(static_cast<double>(width) * static_cast<double>(height));
  const double debris = 1.0 + static_cast<double>(s.debris) / 320.0;
  const double balls = 1.0 + (static_cast<double>(s.balls) - 1.0) / 4.0;
  const double bricks = 1.0 + static_cast<double>(s.bricks) / 80.0;
  return resolution * s.fps * debris * balls * bricks / 64.0;
}

namespace {

double mean(std::span<const double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// Mean of the slowest `share` of the values, at least one of them.
double lowAverage(std::vector<double> fps, double share) {
  if (fps.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(fps.begin(), fps.end());
  const std::size_t count = std::max<std::size_t>(1, static_cast<std::size_t>(static_cast<double>(fps.size()) * share));
  return mean(std::span<const double>(fps.data(), count));
}

Stats statsOf(std::span<const Sample* const> samples, std::span<const std::uint8_t> flags, std::uint32_t width,
              std::uint32_t height) {
  Stats st;
  st.samples = samples.size();
  std::vector<double> fps, kept, keptScores, gpu;
  std::array<std::vector<double>, frame::kPassCount> passes;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    fps.push_back(samples[i]->fps);
    gpu.push_back(samples[i]->gpuMs);
    for (std::size_t k = 0; k < frame::kPassCount; ++k) passes[k].push_back(samples[i]->passMs[k]);
    if (flags[i] != 0) {
      ++st.outliers;
      continue;
    }
    kept.push_back(samples[i]->fps);
    keptScores.push_back(sampleScore(*samples[i], width, height));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  st.score = keptScores.empty() ? 0.0 : mean(keptScores);
  st.avgFps = mean(fps);
  st.medianFps = percentile(fps, 0.5);
  st.minFps = fps.empty() ? nan : *std::min_element(fps.begin(), fps.end());
  st.maxFps = fps.empty() ? nan : *std::max_element(fps.begin(), fps.end());
  st.cleanedAvgFps = mean(kept);
  st.cleanedMinFps = kept.empty() ? nan : *std::min_element(kept.begin(), kept.end());
  st.cleanedMaxFps = kept.empty() ? nan : *std::max_element(kept.begin(), kept.end());
  st.low1Fps = lowAverage(fps, 0.01);
  st.low01Fps = lowAverage(fps, 0.001);
  st.gpuMsP50 = percentile(gpu, 0.50);
  st.gpuMsP95 = percentile(gpu, 0.95);
  st.gpuMsP99 = percentile(gpu, 0.99);
  for (std::size_t k = 0; k < frame::kPassCount; ++k) st.passMsP50[k] = percentile(passes[k], 0.50);
  return st;
}

}  // namespace

Scored scoreSamples(std::span<const Sample> samples, std::uint32_t width, std::uint32_t height) {
  Scored out;
  out.flags.assign(samples.size(), 0);
  // Each run's sample indices, runs in order of first appearance.
  std::vector<std::uint32_t> order;
  std::map<std::uint32_t, std::vector<std::size_t>> rows;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    auto [it, inserted] = rows.try_emplace(samples[i].run);
    if (inserted) order.push_back(samples[i].run);
    it->second.push_back(i);
  }
  std::vector<const Sample*> all;
  std::vector<std::uint8_t> allFlags;
  for (std::uint32_t run : order) {
    const std::vector<std::size_t>& idx = rows[run];
    std::vector<double> fps;
    std::vector<const Sample*> mine;
    for (std::size_t i : idx) {
      fps.push_back(samples[i].fps);
      mine.push_back(&samples[i]);
    }
    const std::vector<std::uint8_t> flags = findOutliers(fps);
    for (std::size_t k = 0; k < idx.size(); ++k) out.flags[idx[k]] = flags[k];
    Stats st = statsOf(mine, flags, width, height);
    st.run = run;
    out.runs.push_back(st);
    all.insert(all.end(), mine.begin(), mine.end());
    allFlags.insert(allFlags.end(), flags.begin(), flags.end());
  }
  out.overall = statsOf(all, allFlags, width, height);
  if (!out.runs.empty()) {
    double worst = out.runs.front().avgFps, best = worst;
    bool falling = out.runs.size() >= 2;
    for (std::size_t r = 0; r < out.runs.size(); ++r) {
      worst = std::min(worst, out.runs[r].avgFps);
      best = std::max(best, out.runs[r].avgFps);
      if (r > 0 && !(out.runs[r].avgFps < out.runs[r - 1].avgFps)) falling = false;
    }
    out.stability = best > 0.0 ? worst / best : 1.0;
    out.fallingRunOverRun = falling && out.runs.back().avgFps < 0.97 * out.runs.front().avgFps;
  }
  out.manyOutliers = out.overall.samples > 0 &&
                     static_cast<double>(out.overall.outliers) > 0.10 * static_cast<double>(out.overall.samples);
  return out;
}

}  // namespace rad::bench
