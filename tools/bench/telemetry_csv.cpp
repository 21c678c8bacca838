// tools/bench/telemetry_csv.cpp — the telemetry CSV: written by `bench`, read by `score`.
//
// Plain comma-separated values, one header line, no quoting. Numbers are written in shortest round-trip form so a
// file re-scores to exactly the benchmark's own numbers.
#include <charconv>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "bench.h"
#include "base/text.h"

namespace rad::bench {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t comma = line.find(',');
    out.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return out;
    line.remove_prefix(comma + 1);
  }
}

std::optional<double> parseNumber(std::string_view s) {
  double v = 0.0;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc{} || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

struct Columns {
  int time = -1, fps = -1, bricks = -1, debris = -1, balls = -1, run = -1, gpuMs = -1, frames = -1;
  std::size_t count = 0;
};

Result<Columns> readHeader(std::string_view line) {
  Columns c;
  const std::vector<std::string_view> names = splitFields(line);
  c.count = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    int* slot = names[i] == "time_s" ? &c.time : names[i] == "fps" ? &c.fps : names[i] == "bricks" ? &c.bricks
              : names[i] == "debris" ? &c.debris : names[i] == "balls" ? &c.balls : names[i] == "run" ? &c.run
              : names[i] == "gpu_ms" ? &c.gpuMs : names[i] == "frames" ? &c.frames : nullptr;
    if (slot == nullptr) continue;
    if (*slot >= 0) return badInput(fmt::format("telemetry CSV line 1: column '{}' appears twice", names[i]));
    *slot = static_cast<int>(i);
  }
  std::string missing;
  const std::pair<const char*, int> required[] = {{"time_s", c.time}, {"fps", c.fps}, {"bricks", c.bricks},
                                                  {"debris", c.debris}, {"balls", c.balls}};
  for (const auto& [name, index] : required) {
    if (index < 0) missing += missing.empty() ? name : std::string(", ") + name;
  }
  if (!missing.empty()) {
    return badInput(fmt::format("telemetry CSV line 1: missing column(s) {} (the header needs at least "
                                "time_s,fps,bricks,debris,balls)", missing));
  }
  return c;
}

}  // namespace

Result<std::vector<Sample>> parseTelemetryCsv(std::string_view text) {
  std::vector<Sample> samples;
  std::optional<Columns> columns;
  std::size_t lineNumber = 0;
  text = withoutByteOrderMark(text);  // as a spreadsheet saving "CSV UTF-8" writes it
  while (!text.empty()) {
    const std::size_t newline = text.find('\n');
    const std::string_view line = trim(text.substr(0, newline));
    text.remove_prefix(newline == std::string_view::npos ? text.size() : newline + 1);
    ++lineNumber;
    if (line.empty()) continue;
    if (!columns) {
      auto header = readHeader(line);
      if (!header) return header.error();
      columns = *header;
      continue;
    }
    const std::vector<std::string_view> fields = splitFields(line);
    if (fields.size() != columns->count) {
      return badInput(fmt::format("telemetry CSV line {}: {} fields where the header has {}", lineNumber, fields.size(),
                                  columns->count));
    }
    Sample s;
    const auto number = [&](int column, const char* name, bool integer, double& out) -> Status {
      const auto v = parseNumber(fields[static_cast<std::size_t>(column)]);
      if (!v || *v < 0.0 || (integer && (*v != std::floor(*v) || *v > 4.0e9))) {
        return badInput(fmt::format("telemetry CSV line {}: {} must be a {} number, not '{}'", lineNumber, name,
                                    integer ? "non-negative whole" : "non-negative finite",
                                    fields[static_cast<std::size_t>(column)]));
      }
      out = *v;
      return success();
    };
    double bricks = 0, debris = 0, balls = 0, run = 1, frames = 0;
    for (auto [column, name, integer, out] : {std::tuple{columns->time, "time_s", false, &s.timeS},
                                              std::tuple{columns->fps, "fps", false, &s.fps},
                                              std::tuple{columns->bricks, "bricks", true, &bricks},
                                              std::tuple{columns->debris, "debris", true, &debris},
                                              std::tuple{columns->balls, "balls", true, &balls},
                                              std::tuple{columns->run, "run", true, &run},
                                              std::tuple{columns->gpuMs, "gpu_ms", false, &s.gpuMs},
                                              std::tuple{columns->frames, "frames", true, &frames}}) {
      if (column < 0) continue;
      if (auto st = number(column, name, integer, *out); !st) return st.error();
    }
    if (s.fps > limits::kMaxTelemetryFps) {
      return badInput(fmt::format("telemetry CSV line {}: fps {} is beyond any frame rate (at most {:g})", lineNumber,
                                  fields[static_cast<std::size_t>(columns->fps)], limits::kMaxTelemetryFps));
    }
    // The scene counts feed the score's factors: a count no game can reach would score anything at all.
    for (auto [value, name, most] : {std::tuple{bricks, "bricks", sim::kBrickSlots * 1.0},
                                     std::tuple{balls, "balls", sim::kMaxBalls * 1.0},
                                     std::tuple{debris, "debris", limits::kMaxDebrisCap * 1.0}}) {
      if (value > most) {
        return badInput(fmt::format("telemetry CSV line {}: {} {} is more than a game holds (at most {:g})", lineNumber,
                                    name, value, most));
      }
    }
    // Samples are in the order measured: within a run, trace time only moves on.
    if (!samples.empty() && samples.back().run == static_cast<std::uint32_t>(run) && s.timeS < samples.back().timeS) {
      return badInput(fmt::format("telemetry CSV line {}: time_s {} goes back (the run's previous sample is at {})",
                                  lineNumber, s.timeS, samples.back().timeS));
    }
    s.bricks = static_cast<std::uint32_t>(bricks);
    s.debris = static_cast<std::uint32_t>(debris);
    s.balls = static_cast<std::uint32_t>(balls);
    s.run = static_cast<std::uint32_t>(run);
    s.frames = static_cast<std::uint32_t>(frames);
    samples.push_back(s);
  }
  if (!columns) return badInput("telemetry CSV is empty: expected a header with time_s,fps,bricks,debris,balls");
  if (samples.empty()) return badInput("telemetry CSV has a header but no samples");
  return samples;
}

std::string formatTelemetryCsv(std::span<const Sample> samples, std::span<const std::uint8_t> flags) {
  std::string out = "run,time_s,fps,gpu_ms,bricks,debris,balls,frames,outlier\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    out += fmt::format("{},{},{},{},{},{},{},{},{}\n", s.run, s.timeS, s.fps, s.gpuMs, s.bricks, s.debris, s.balls,
                       s.frames, i < flags.size() ? flags[i] : 0);
  }
  return out;
}

}  // namespace rad::bench
