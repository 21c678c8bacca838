// tools/main.cpp — `radiance <command> [options]`. Exit status: 0 ok, 1 check failed, 2 bad usage or input,
// 3 environment (docs/RULES.md, "Exit statuses").
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "cli.h"
#include "tools/play/play.h"

namespace rad::cli { void addReportCommand(CLI::App& app, Runner& run); }  // tools/cmd_report.cpp

namespace {

// --help names what an option takes in words, not in CLI11's type names: "--steps N" and "--mode {strict,fast}"
// rather than "--steps UINT:UINT in [1 - 1024]" and "--mode TEXT:{strict,fast}". A range stays, as "(1..1024)",
// unless the option's own text gives it already.
std::string typeInWords(const std::string& type, const std::string& description) {
  static const std::regex kChoices(R"(TEXT:(\{[^}]*\}))");
  static const std::regex kRange(R"((?:UINT|INT|FLOAT):(?:UINT|INT|FLOAT) in \[(\S+) - (\S+)\])");
  static const std::regex kChecked(R"((?:TEXT|UINT|INT):([A-Z]+)[0-9]*)");  // TEXT:FILE, UINT:UINT64
  std::smatch m;
  if (std::regex_match(type, m, kChoices)) return m[1];
  if (std::regex_match(type, m, kRange)) {
    const std::string range = m[1].str() + ".." + m[2].str();
    const std::string word = type.rfind("FLOAT", 0) == 0 ? "NUMBER" : "N";
    return description.find(range) == std::string::npos ? word + " (" + range + ")" : word;
  }
  if (std::regex_match(type, m, kChecked)) return m[1] == "UINT" || m[1] == "INT" ? "N" : m[1].str();
  if (type == "UINT" || type == "INT") return "N";
  if (type == "FLOAT") return "NUMBER";
  if (type == "TEXT") return "VALUE";  // a text option that nameTextOptions does not name
  return type;
}

class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    std::string out = CLI::Formatter::make_option_opts(opt);
    const std::string type = opt->get_type_name();
    const std::size_t at = type.empty() ? std::string::npos : out.find(type);
    if (at != std::string::npos) out.replace(at, type.size(), typeInWords(type, opt->get_description()));
    return out;
  }
};

// What a text option takes, by its name, for --help ("--trace FILE"). Options whose meaning differs by command (-o is
// a folder for most, a file for record and report create) set their own type name where they are declared.
void nameTextOptions(CLI::App& app) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"trace", "FILE"},      {"telemetry", "FILE"},     {"record", "FILE"},          {"config", "FILE"},
      {"write-reference", "FILE"}, {"html", "FILE"},     {"json", "FILE"},            {"ui-layout", "FILE"},
      {"file", "FILE"},       {"a", "FILE"},             {"b", "FILE"},               {"screenshot", "TICK:FILE"},
      {"output", "DIR"},      {"traces", "DIR"},         {"report-dir", "DIR"},       {"heatmaps", "DIR"},
      {"size", "SIZE"},       {"window", "SIZE"},        {"frames", "TICKS"},         {"device", "DEVICE"},
      {"workgroup", "WxH"},   {"preset", "NAME"},        {"note", "WORDS"},           {"name", "NAME"},
      {"knobs", "LIST"}};
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_name() != "TEXT") continue;  // numbers, flags, choices and named ones say what they take
    const std::string name = opt->get_lnames().empty() ? opt->get_name() : opt->get_lnames().front();
    for (const auto& [option, takes] : kNames) {
      if (name == option) {
        opt->type_name(takes);
        break;
      }
    }
  }
  for (CLI::App* sub : app.get_subcommands({})) nameTextOptions(*sub);
}

// A whole number outside the option's integer type is refused as typed, before CLI11 converts it: its conversion
// saturates (99999999999999999999 becomes 2^63 - 1), and a message would quote that instead. Decimal or 0x hex, as
// CLI11 reads them; other text is left to CLI11's own conversion, which refuses it.
CLI::Validator wholeNumberInRange(bool isSigned) {
  return CLI::Validator(
      [isSigned](std::string& text) -> std::string {
        std::string_view digits = text;
        const bool negative = digits.starts_with('-');
        if (negative || digits.starts_with('+')) digits.remove_prefix(1);
        int base = 10;
        if (digits.starts_with("0x") || digits.starts_with("0X")) {
          digits.remove_prefix(2);
          base = 16;
        }
        std::uint64_t magnitude = 0;
        const auto [stop, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), magnitude, base);
        if (digits.empty() || stop != digits.data() + digits.size()) return {};
        const std::uint64_t limit = isSigned ? (negative ? std::uint64_t{1} << 63 : INT64_MAX) : UINT64_MAX;
        if (ec == std::errc::result_out_of_range || magnitude > limit) return text + " is out of range";
        return {};
      },
      "", "a whole number in range");
}

void refuseNumbersOutOfRange(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    if (type.rfind("INT", 0) == 0) opt->check(wholeNumberInRange(true));
    if (type.rfind("UINT", 0) == 0) opt->check(wholeNumberInRange(false));
  }
  for (CLI::App* sub : app.get_subcommands({})) refuseNumbersOutOfRange(*sub);
}

// The commands an app offers, for a message: "info, verify, dump, diff".
std::string commandNames(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

// "radiance trace" and "radiance trace foo" name what was missing or wrong and what would do, rather than CLI11's "A
// subcommand is required". The command that needed one is the deepest that parsed and offers commands of its own.
std::string commandMessage(const CLI::App& app, const CLI::Error& e) {
  const CLI::App* at = &app;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : at->get_subcommands({})) {
      if (sub->parsed() && !sub->get_subcommands({}).empty()) {
        at = sub;
        deeper = true;
        break;
      }
    }
  }
  if (at->get_subcommands({}).empty()) return {};
  for (const CLI::App* sub : at->get_subcommands({})) {
    if (sub->parsed()) return {};  // the command was found: the error is about its options
  }
  const std::string path = at == &app ? "radiance" : "radiance " + at->get_name();
  const std::vector<std::string> given = at->remaining();
  if (given.empty() && e.get_name() != "ExtrasError") {
    return fmt::format("{}: needs a command: {} ({} --help says what each does)\n", path, commandNames(*at), path);
  }
  const std::string word = given.empty() ? "" : given.front();
  const std::string what = word.rfind('-', 0) == 0 ? fmt::format("'{}' is not an option of {}", word, path)
                                                    : fmt::format("'{}' is not a {} command", word,
                                                                  at == &app ? "radiance" : at->get_name());
  return fmt::format("{}: {}; the commands are {} ({} --help says what each does)\n", path, what, commandNames(*at),
                     path);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rad;
  CLI::App app{"Radiance: a deterministic SDF-raymarching GPU benchmark with a bit-exact CPU reference.", "radiance"};
  app.footer(cli::exitStatuses("a check failed (each command's --help says which)"));
  app.require_subcommand(0, 1);
  app.formatter(std::make_shared<HelpFormatter>());  // before the commands: each subcommand takes its parent's
  app.set_version_flag("--version", std::string("radiance ") + RADIANCE_VERSION);
  // Parse errors read like every other error: one line, "radiance: ...", with where to look.
  app.failure_message([](const CLI::App* failed, const CLI::Error& e) {
    if (std::string named = commandMessage(*failed, e); !named.empty()) return named;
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
  cli::addKernelsCommand(app, run);
  cli::addBenchCommands(app, run);
  cli::addAccuracyCommand(app, run);
  cli::addPlayCommand(app, run);
  cli::addReportCommand(app, run);
  refuseNumbersOutOfRange(app);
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
