// tools/cmd_record.cpp — `radiance record`: simulate from a seed (and an optional input script) into a trace.
#include <chrono>
#include <filesystem>

#include "base/text.h"
#include "cli.h"

namespace rad::cli {
namespace {

struct RecordArgs {
  std::uint64_t seed = 1;
  std::uint32_t ticks = 0;
  bool autoplay = false;
  std::string script;
  std::uint32_t level = 1;  // as the game shows it: 1..kLevelCount
  std::uint32_t debrisCap = sim::kDefaultDebrisCap;
  std::uint32_t keyframeInterval = replay::kDefaultKeyframeInterval;
  std::string name;
  std::string output;
};

Exit runRecord(const RecordArgs& a) {
  if (auto s = checkOutputFile(a.output); !s) return report(s.error());
  replay::Metadata meta;
  meta.name = a.name.empty() ? std::filesystem::path(a.output).stem().string() : a.name;
  meta.seed = a.seed;
  meta.ticks = a.ticks;
  meta.autoplay = a.autoplay;
  meta.level = a.level - 1;  // the trace's field counts from 0
  meta.debrisCap = a.debrisCap;
  meta.keyframeInterval = a.keyframeInterval;
  meta.recordedBy = currentBuild();

  replay::Script script;
  if (!a.script.empty()) {
    auto parsed = replay::readScriptFile(a.script, a.ticks);
    if (!parsed) return report(parsed.error());
    script = std::move(*parsed);
  } else {
    script.inputs.assign(a.ticks, sim::Input{});
  }

  const auto start = std::chrono::steady_clock::now();
  const replay::Trace trace = replay::record(meta, script);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const std::vector<std::uint8_t> bytes = replay::encodeTrace(trace);
  if (auto s = replay::writeFileAtomically(a.output, bytes); !s) return report(s.error());
  fmt::print("recorded {}: {} ({:.1f} s of game time) in {:.1f} ms, {}, {} bytes; final hash {}\n", a.output,
             counted(a.ticks, "tick"), a.ticks / double(sim::kTicksPerSecond), ms, counted(trace.keyframes.size(), "keyframe"),
             bytes.size(),
             trace.hashes.empty() ? std::string("(no ticks)") : hex(trace.hashes.back().whole));
  return Exit::Ok;
}

}  // namespace

void addRecordCommand(CLI::App& app, Runner& run) {
  auto args = std::make_shared<RecordArgs>();
  CLI::App* cmd = app.add_subcommand("record", "Simulate a run from a seed and inputs and write it as a trace (.rtrace)");
  cmd->footer(exitStatuses());
  cmd->add_option("--seed", args->seed, "RNG seed")->required()->check(seedDigits());
  cmd->add_option("--ticks", args->ticks, "Number of ticks to simulate (60 per second of game time)")
      ->required()
      ->check(CLI::Range(1u, replay::kMaxTicks));
  cmd->add_flag("--autoplay", args->autoplay, "Start with autoplay on (the paddle follows the lowest falling ball)");
  cmd->add_option("--script", args->script, "Input script: one 'TICK ACTION [ARG]' per line, '#' comments.\nActions: " +
                                                replay::scriptActions())
      ->check(CLI::ExistingFile);
  cmd->add_option("--level", args->level, "Starting level, numbered as the game shows it")
      ->check(CLI::Range(1, sim::kLevelCount))
      ->capture_default_str();
  cmd->add_option("--debris-cap", args->debrisCap, "Debris particle cap")
      ->check(CLI::Range(sim::kMinDebrisCap, sim::kMaxDebrisCap))
      ->capture_default_str();
  cmd->add_option("--keyframe-interval", args->keyframeInterval, "Ticks between keyframes (0: none)")
      ->check(CLI::Range(0u, replay::kMaxTicks))
      ->capture_default_str();
  cmd->add_option("--name", args->name, "Name stored in the trace (default: the output file's stem)");
  cmd->add_option("-o,--output", args->output, "Trace file to write")->type_name("FILE")->required();
  cmd->callback([&run, args] { run = [args] { return runRecord(*args); }; });
}

}  // namespace rad::cli
