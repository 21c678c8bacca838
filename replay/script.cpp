// replay/script.cpp — input scripts: one `TICK ACTION [ARG]` per line, '#' starts a comment.
//
//   120 launch            press a button during tick 120
//   300 left 30           hold left for 30 ticks (300..329)
//   600 split             +1 ball; also: double, rgb, reset, next-level, autoplay, debris, clear-debris, cap-up, cap-down
//   900 steps 128         render setting from the state after tick 900 on; also: brightness V, glow V
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "base/text.h"
#include "replay.h"

namespace rad::replay {
namespace {

struct ButtonAction {
  const char* name;
  sim::Button button;
  bool takesDuration;
};
constexpr ButtonAction kButtonActions[] = {
    {"left", sim::kLeft, true},
    {"right", sim::kRight, true},
    {"launch", sim::kLaunch, false},
    {"split", sim::kSpawnOne, false},
    {"double", sim::kSpawnDouble, false},
    {"rgb", sim::kSpawnRgb, false},
    {"reset", sim::kResetLevel, false},
    {"next-level", sim::kNextLevel, false},
    {"autoplay", sim::kToggleAutoplay, false},
    {"debris", sim::kToggleDebris, false},
    {"clear-debris", sim::kClearDebris, false},
    {"cap-up", sim::kDebrisCapUp, false},
    {"cap-down", sim::kDebrisCapDown, false},
};
constexpr RenderSetting kSettingActions[] = {RenderSetting::Brightness, RenderSetting::Glow, RenderSetting::Steps};

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

template <typename T>
bool parseNumber(std::string_view s, T& out) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

std::string scriptActions() {
  std::string s;
  for (const ButtonAction& a : kButtonActions) s += fmt::format("{}{}{}", s.empty() ? "" : ", ", a.name, a.takesDuration ? " [TICKS]" : "");
  for (RenderSetting r : kSettingActions) s += fmt::format(", {} VALUE", renderSettingName(r));
  return s;
}

Result<Script> parseScript(std::string_view text, std::string_view name, std::uint32_t ticks) {
  Script script;
  script.inputs.assign(ticks, sim::Input{});
  std::size_t lineNo = 0;
  text = withoutByteOrderMark(text);
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++lineNo;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const auto w = words(line);
    if (w.empty()) continue;
    auto fail = [&](const std::string& why) { return badInput(fmt::format("{}:{}: {}", name, lineNo, why)); };

    std::uint32_t tick = 0;
    if (!parseNumber(w[0], tick)) return fail(fmt::format("bad tick '{}': expected a whole number", printable(w[0])));
    if (tick >= ticks) return fail(fmt::format("tick {} is past the end of the run ({} ticks)", tick, ticks));
    if (w.size() < 2) return fail("missing action after the tick");
    if (w.size() > 3) return fail(fmt::format("too many words: expected TICK ACTION [ARG]"));
    const std::string_view action = w[1];

    bool known = false;
    for (const ButtonAction& a : kButtonActions) {
      if (action != a.name) continue;
      known = true;
      std::uint32_t duration = 1;
      if (w.size() == 3) {
        if (!a.takesDuration) return fail(fmt::format("'{}' takes no argument", printable(action)));
        if (!parseNumber(w[2], duration) || duration == 0) return fail(fmt::format("bad duration '{}'", printable(w[2])));
      }
      if (duration > ticks - tick) return fail(fmt::format("'{}' for {} ticks runs past the end of the run", action, duration));
      for (std::uint32_t t = tick; t < tick + duration; ++t) script.inputs[t].buttons |= a.button;
    }
    for (RenderSetting setting : kSettingActions) {
      if (action != renderSettingName(setting)) continue;
      known = true;
      float value = 0.0f;
      if (w.size() != 3 || !parseNumber(w[2], value)) return fail(fmt::format("'{}' needs a number", action));
      if (auto why = checkRenderSetting(setting, value)) return fail(*why);
      RenderEvent e{tick, setting, value};
      // Keep events ordered by tick whatever order the lines come in (stable for equal ticks).
      auto at = std::upper_bound(script.events.begin(), script.events.end(), e,
                                 [](const RenderEvent& x, const RenderEvent& y) { return x.tick < y.tick; });
      script.events.insert(at, e);
    }
    if (!known) return fail(fmt::format("unknown action '{}' (known: {})", printable(action), scriptActions()));
  }
  return script;
}

Result<Script> readScriptFile(const std::string& path, std::uint32_t ticks) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return badInput(fmt::format("{}: cannot open script", path));
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().size() > (4u << 20u)) return badInput(fmt::format("{}: script larger than 4 MiB", path));
  return parseScript(text.str(), path, ticks);
}

}  // namespace rad::replay
