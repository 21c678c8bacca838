// tools/cli.cpp — the plumbing every `radiance` subcommand shares (tools/cli.h): error reports, output folders,
// atomic text files, the Ctrl-C watch and the build description recorded into traces and results.
#include "cli.h"

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <csignal>
#include <iterator>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/utsname.h>
#include <unistd.h>

namespace rad::cli {

CLI::Validator oneOf(std::vector<std::string> names) { return CLI::IsMember(std::move(names), CLI::ignore_case); }

CLI::Validator seedDigits() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [at, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || text[0] < '0' || text[0] > '9' || ec != std::errc() || at != end) {
          return fmt::format("'{}' is not a seed: 0 to {} in decimal digits", text, UINT64_MAX);
        }
        return {};
      },
      "UINT64");
}

std::string exitStatuses(std::string_view checkFailed, std::string_view more) {
  std::string out = "Exit status: 0 done";
  if (!checkFailed.empty()) out += fmt::format("; 1 {}", checkFailed);
  out += "; 2 bad usage or input (a message, nothing half-written); 3 the environment (no Vulkan device at all, a "
         "missing dependency, a write that fails midway such as on a full disk).";
  if (!more.empty()) out += fmt::format(" {}", more);
  return out;
}

Exit report(const Error& error) {
  std::fprintf(stderr, "radiance: %s\n", error.message.c_str());
  return error.exit;
}

namespace {

// The folder's absolute, normalised path without a trailing separator ("out/b/" and "out/b" are one folder).
std::filesystem::path folderPath(const std::string& dir) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::absolute(dir, ec).lexically_normal();
  if (!p.has_filename() && p != p.root_path()) p = p.parent_path();
  return p;
}

// The nearest of `p` and its parents that exists (empty if none does): where a file standing in a folder's place shows.
std::filesystem::path nearestExisting(std::filesystem::path p) {
  std::error_code ec;
  for (; !p.empty(); p = p.parent_path()) {
    if (std::filesystem::exists(p, ec)) return p;
    if (p == p.root_path()) break;
  }
  return {};
}

// Whether a file can be made in `dir`: the only test that sees read-only mounts, permissions and quotas alike.
Status takesFiles(const std::filesystem::path& dir, const std::string& shown) {
  const std::filesystem::path probe = dir / fmt::format(".radiance-probe-{}", ::getpid());
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) return badInput(fmt::format("{}: cannot write there: {}", shown, std::strerror(errno)));
  std::fclose(f);
  std::remove(probe.c_str());
  return success();
}

}  // namespace

Result<OutputDirectory> makeOutputDirectory(const std::string& dir) {
  std::error_code ec;
  // The outermost folder of the path that does not exist yet: what creating it makes, and all that is removed again.
  // Above it, the nearest that exists: where a file standing in the way shows.
  const std::filesystem::path folder = folderPath(dir);
  const std::filesystem::path existing = nearestExisting(folder);
  std::filesystem::path firstMissing;
  for (std::filesystem::path p = folder; p != existing && !p.empty(); p = p.parent_path()) {
    firstMissing = p;
    if (p == p.root_path()) break;
  }
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    std::error_code ignored;
    const bool blocked = !existing.empty() && !std::filesystem::is_directory(existing, ignored);
    const std::string why = blocked ? fmt::format("{} is not a folder", existing.string())
                                    : (ec ? ec.message() : "not a folder");
    return badInput(fmt::format("{}: cannot create output directory ({})", dir, why));
  }
  OutputDirectory out(dir, firstMissing.string());
  if (auto s = takesFiles(dir, dir); !s) return s.error();
  return out;
}

OutputDirectory::~OutputDirectory() {
  if (firstCreated_.empty()) return;
  std::error_code ec;
  // Only empty folders go, from the output folder up to the outermost one made: remove() refuses any other.
  const std::filesystem::path top(firstCreated_);
  for (std::filesystem::path p = folderPath(dir_); !p.empty(); p = p.parent_path()) {
    if (!std::filesystem::remove(p, ec) || p == top || p == p.root_path()) break;
  }
}

Status checkNotAFolder(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return badInput(fmt::format("{}: is a folder, not a file name", path));
  return success();
}

Status checkOutputFile(const std::string& path) {
  std::error_code ec;
  if (path.empty()) return badInput("an output file name is empty");
  if (auto s = checkNotAFolder(path); !s) return s;
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  if (!std::filesystem::is_directory(parent, ec)) {
    // A file where a folder of the path should be is not a missing folder: named as what it is.
    const std::filesystem::path existing = nearestExisting(parent);
    if (!existing.empty() && !std::filesystem::is_directory(existing, ec)) {
      return badInput(fmt::format("{}: {} is not a folder", path, existing.string()));
    }
    return badInput(fmt::format("{}: folder {} does not exist", path, parent.string()));
  }
  return takesFiles(parent, path);
}

Status writeTextFile(const std::string& path, const std::string& text) {
  return replay::writeFileAtomically(path, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

namespace {
std::atomic<bool> gStopRequested{false};
std::atomic<int> gStopSignal{0};
std::atomic<std::int64_t> gFirstInterruptNs{0};
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

std::int64_t monotonicNs() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe, unlike std::chrono's clocks by the letter
  return std::int64_t{t.tv_sec} * 1000000000 + t.tv_nsec;
}

// The first SIGINT, SIGTERM or SIGHUP asks the command to stop after its frame, so that `timeout`, a closed terminal
// or a service manager keep what a session made, as Ctrl-C does. A second one ends the process at once, removing the
// temporary file being written if any; but not one within half a second of the first, because `timeout -s INT` (and
// a shell's job control) signal the process and then its process group, which delivers one Ctrl-C twice.
extern "C" void onInterrupt(int signal) {
  const std::int64_t now = monotonicNs();
  if (!gStopRequested.load()) {
    gFirstInterruptNs.store(now);
    gStopSignal.store(signal);
    gStopRequested.store(true);
    return;
  }
  if (now - gFirstInterruptNs.load() < 500000000) return;
  if (const char* temporary = replay::temporaryFileInProgress()) ::unlink(temporary);
  ::_exit(128 + signal);
}

// What each signal did before the watch, restored after it. SIGHUP or SIGTERM inherited as ignored (`nohup`,
// `trap '' HUP`) stays ignored: whoever started the command asked for that. SIGINT is watched whatever it was: a
// shell starts a script's background jobs with SIGINT ignored, and `kill -INT` is how scripts stop such a job.
struct sigaction gPrevious[std::size(kStopSignals)];
bool gWatched[std::size(kStopSignals)];
}  // namespace

InterruptWatch::InterruptWatch() {
  gStopRequested.store(false);
  gStopSignal.store(0);
  for (std::size_t i = 0; i < std::size(kStopSignals); ++i) {
    struct sigaction before {};
    ::sigaction(kStopSignals[i], nullptr, &before);
    gWatched[i] = kStopSignals[i] == SIGINT || before.sa_handler != SIG_IGN;
    if (!gWatched[i]) continue;
    struct sigaction watch {};
    watch.sa_handler = onInterrupt;
    sigemptyset(&watch.sa_mask);
    watch.sa_flags = SA_RESTART;  // as std::signal gives on glibc: a read in progress goes on
    ::sigaction(kStopSignals[i], &watch, &gPrevious[i]);
  }
}
InterruptWatch::~InterruptWatch() {
  for (std::size_t i = 0; i < std::size(kStopSignals); ++i) {
    if (gWatched[i]) ::sigaction(kStopSignals[i], &gPrevious[i], nullptr);
  }
}
const std::atomic<bool>* InterruptWatch::stop() const { return &gStopRequested; }
std::string_view InterruptWatch::reason() const {
  switch (gStopSignal.load()) {
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "Ctrl-C";
  }
}

namespace {

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0 || line.rfind("Model", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return "unknown CPU";
}

}  // namespace

replay::BuildInfo currentBuild() {
  replay::BuildInfo b;
  b.version = RADIANCE_VERSION;
#if defined(__clang__)
  b.compiler = fmt::format("clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  b.compiler = fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#else
  b.compiler = "unknown";
#endif
  b.flags = RADIANCE_BUILD_FLAGS;
  b.buildType = RADIANCE_BUILD_TYPE;
  struct utsname u {};
  const std::string os = ::uname(&u) == 0 ? fmt::format("{} {} {}", u.sysname, u.release, u.machine) : "unknown OS";
  b.machine = fmt::format("{}; {}", cpuModel(), os);
  return b;
}

}  // namespace rad::cli

