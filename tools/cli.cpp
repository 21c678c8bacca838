// tools/cli.cpp — the plumbing every `radiance` subcommand shares (tools/cli.h): error reports, output folders,
// atomic text files, the Ctrl-C watch and the build description recorded into traces and results.
#include "cli.h"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/utsname.h>

namespace rad::cli {

Exit report(const Error& error) {
  std::fprintf(stderr, "radiance: %s\n", error.message.c_str());
  return error.exit;
}

Status makeOutputDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) return badInput(fmt::format("{}: cannot create output directory", dir));
  return success();
}

Status writeTextFile(const std::string& path, const std::string& text) {
  return replay::writeFileAtomically(path, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

namespace {
std::atomic<bool> gStopRequested{false};
extern "C" void onInterrupt(int) {
  gStopRequested.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process
}
}  // namespace

InterruptWatch::InterruptWatch() {
  gStopRequested.store(false);
  std::signal(SIGINT, onInterrupt);
}
InterruptWatch::~InterruptWatch() { std::signal(SIGINT, SIG_DFL); }
const std::atomic<bool>* InterruptWatch::stop() const { return &gStopRequested; }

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

