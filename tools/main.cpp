// tools/main.cpp — `radiance <command> [options]`. Exit status: 0 ok, 1 check failed, 2 bad usage or input,
// 3 environment (docs/RULES.md, "Exit statuses").
#include <cstdio>
#include <memory>
#include <utility>
#include <regex>
#include <string>

#include "cli.h"
#include "tools/play/play.h"

namespace rad::cli { void addReportCommand(CLI::App& app, Runner& run); }  // tools/cmd_report.cpp

namespace {

// --help names what an option takes in words, not in CLI11's type names: "--steps N" and "--mode {strict,fast}"
// rather than "--steps UINT:UINT in [1 - 1024]" and "--mode TEXT:{strict,fast}" (each option's text gives the range).
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    static const std::regex kChoices(R"(TEXT:(\{[^}]*\}))");
    static const std::regex kRange(R"(\b(UINT|INT|FLOAT):[A-Z0-9]+( in \[[^\]]*\])?)");  // the text gives the range
    static const std::regex kChecked(R"(\bTEXT:([A-Z]+)\b)");                              // TEXT:FILE: a file
    static const std::regex kNumber(R"(\b(UINT|INT)\b)");
    static const std::regex kReal(R"(\bFLOAT\b)");
    static const std::regex kText(R"(\bTEXT\b)");
    std::string out = std::regex_replace(CLI::Formatter::make_option_opts(opt), kChoices, "$1");
    out = std::regex_replace(out, kRange, "$1");
    out = std::regex_replace(out, kChecked, "$1");
    out = std::regex_replace(out, kNumber, "N");
    out = std::regex_replace(out, kReal, "X");
    return std::regex_replace(out, kText, "VALUE");  // what no name above covers
  }
};

// What a text option takes, by its name, for --help ("--trace FILE"); options not named here read VALUE.
void nameTextOptions(CLI::App& app) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"trace", "FILE"},      {"telemetry", "FILE"}, {"script", "FILE"},         {"record", "FILE"},
      {"screenshot", "FILE"}, {"config", "FILE"},    {"write-reference", "FILE"}, {"html", "FILE"},
      {"json", "FILE"},       {"ui-layout", "FILE"}, {"file", "FILE"},            {"a", "FILE"},
      {"b", "FILE"},          {"output", "PATH"},    {"traces", "DIR"},           {"report-dir", "DIR"},
      {"heatmaps", "DIR"},    {"size", "SIZE"},      {"window", "SIZE"},          {"frames", "TICKS"},
      {"device", "DEVICE"},   {"workgroup", "WxH"},  {"preset", "NAME"},          {"note", "WORDS"},
      {"name", "NAME"},       {"knobs", "LIST"},
      {"mode", "MODE"},       {"vsync", "MODE"},     {"effects", "EFFECTS"},      {"presenter", "KIND"}};
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_name() != "TEXT") continue;  // numbers, flags and choices say what they take already
    const std::string name = opt->get_lnames().empty() ? opt->get_name() : opt->get_lnames().front();
    for (const auto& [option, takes] : kNames) {
      if (name == option) opt->type_name(takes);
    }
  }
  for (CLI::App* sub : app.get_subcommands({})) nameTextOptions(*sub);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rad;
  CLI::App app{"Radiance: a deterministic SDF-raymarching GPU benchmark with a bit-exact CPU reference.\n"
               "Exit status: 0 ok, 1 a check failed, 2 bad usage or input, 3 environment (no device, missing dependency).",
               "radiance"};
  app.require_subcommand(0, 1);
  app.formatter(std::make_shared<HelpFormatter>());  // before the commands: each subcommand takes its parent's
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
  nameTextOptions(app);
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
