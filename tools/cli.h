// tools/cli.h — shared plumbing of the `radiance` subcommands.
#pragma once
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "replay/replay.h"
#include "base/result.h"

namespace rad::cli {

// A subcommand registers its options on the app and, when chosen, sets `run`.
using Runner = std::function<Exit()>;

void addRecordCommand(CLI::App& app, Runner& run);
void addTraceCommands(CLI::App& app, Runner& run);
void addRenderCommand(CLI::App& app, Runner& run);
void addDevicesCommand(CLI::App& app, Runner& run);
void addKernelsCommand(CLI::App& app, Runner& run);
void addValidateCommand(CLI::App& app, Runner& run);
void addBenchCommands(CLI::App& app, Runner& run);
void addAccuracyCommand(CLI::App& app, Runner& run);

// For a 64-bit seed: CLI11 would read "-1" into an unsigned option as 2^64 - 1 and clamp a number that overflows, so
// a seed must be plain decimal digits that fit in 64 bits.
CLI::Validator seedDigits();

// One of a fixed set of names, in any case ("FAST" is fast): the option then holds the name as the set spells it.
CLI::Validator oneOf(std::vector<std::string> names);

// Prints "radiance: <message>" on stderr and returns the error's exit status.
Exit report(const Error& error);
// The end of a command's --help: its exit statuses (docs/RULES.md, "Exit statuses"). `checkFailed`: what exit 1 means
// for it, empty where no check can fail; `more`: what the command adds to them.
std::string exitStatuses(std::string_view checkFailed = {}, std::string_view more = {});

// Where bench, render, accuracy and validate --heatmaps write when not given -o: a folder in the current directory.
inline constexpr const char* kDefaultOutputRoot = "radiance-results";

// A command's output folder. The folders it had to create are removed again when it goes out of scope with nothing
// written into them: a command that fails before its first file (no device, a bad trace) leaves nothing behind.
class OutputDirectory {
 public:
  OutputDirectory(std::string dir, std::string firstCreated) : dir_(std::move(dir)), firstCreated_(std::move(firstCreated)) {}
  OutputDirectory(OutputDirectory&& o) noexcept : dir_(std::move(o.dir_)), firstCreated_(std::exchange(o.firstCreated_, {})) {}
  OutputDirectory& operator=(OutputDirectory&&) = delete;
  ~OutputDirectory();

 private:
  std::string dir_;
  std::string firstCreated_;  // the outermost folder this made ("" when the folder existed)
};

// Creates `dir` (and its parents) for a command's output and proves that it takes a file (one made and removed), so
// that a read-only or foreign folder is refused before the work rather than after it; exit status 2 when it cannot.
// Hold the result while the command works (see OutputDirectory).
Result<OutputDirectory> makeOutputDirectory(const std::string& dir);
// The same proof for one output file named by an option (--write-reference, --record, record -o, report create -o):
// its folder exists and takes a file, and the path is no folder. Exit status 2 otherwise.
Status checkOutputFile(const std::string& path);
// The part of that proof a file inside a proved output folder still needs: no folder stands where it goes.
Status checkNotAFolder(const std::string& path);
// Writes text atomically (temporary file, then rename): nothing half-written.
Status writeTextFile(const std::string& path, const std::string& text);

// Ctrl-C while one lives: the first SIGINT (or SIGTERM, or SIGHUP) sets stop() (the command finishes its frame and
// keeps what it has), a second (half a second later or more: one Ctrl-C can arrive twice) ends the process with
// status 128 + the signal (130 for SIGINT) and removes the temporary file being written.
class InterruptWatch {
 public:
  InterruptWatch();
  ~InterruptWatch();
  InterruptWatch(const InterruptWatch&) = delete;
  InterruptWatch& operator=(const InterruptWatch&) = delete;
  const std::atomic<bool>* stop() const;
  std::string_view reason() const;  // what asked to stop, for messages: "Ctrl-C", "SIGTERM" or "SIGHUP"
};

// The build that is running, recorded into every trace.
replay::BuildInfo currentBuild();

// "0x" + 16 hex digits: how hashes are printed everywhere.
inline std::string hex(std::uint64_t v) { return fmt::format("{:#018x}", v); }

}  // namespace rad::cli
