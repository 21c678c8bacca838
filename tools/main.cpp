// tools/main.cpp — `radiance <command> [options]`. Exit status: 0 ok, 1 check failed, 2 bad usage or input,
// 3 environment (docs/RULES.md, "Exit statuses").
#include <cstdio>
#include <string>

#include "cli.h"
#include "tools/play/play.h"

namespace rad::cli { void addReportCommand(CLI::App& app, Runner& run); }  // tools/cmd_report.cpp

int main(int argc, char** argv) {
  using namespace rad;
  CLI::App app{"Radiance: a deterministic SDF-raymarching GPU benchmark with a bit-exact CPU reference.\n"
               "Exit status: 0 ok, 1 a check failed, 2 bad usage or input, 3 environment (no device, missing dependency).",
               "radiance"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("radiance ") + RADIANCE_VERSION);
  // Parse errors read like every other error: one line, "radiance: ...", with where to look.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    std::string message = e.what();
    if (const auto at = message.find(": At Most 1 required but received"); at != std::string::npos) {
      message = message.substr(0, at) + ": given more than once";
    }
    return "radiance: " + message + " (--help lists the options)\n";
  });
  cli::Runner run;
  cli::addRecordCommand(app, run);
  cli::addTraceCommands(app, run);
  cli::addRenderCommand(app, run);
  cli::addValidateCommand(app, run);
  cli::addDevicesCommand(app, run);
  cli::addBenchCommands(app, run);
  cli::addAccuracyCommand(app, run);
  cli::addPlayCommand(app, run);
  cli::addReportCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : static_cast<int>(Exit::BadInput);
  }
  if (!run) {
    // No command: the command list (what --help prints) on stderr, and bad usage.
    std::fputs(app.help().c_str(), stderr);
    return static_cast<int>(Exit::BadInput);
  }
  return static_cast<int>(run());
}
