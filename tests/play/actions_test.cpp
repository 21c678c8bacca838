// tests/play/actions_test.cpp — walks the action tables (tools/play/actions.h): every key of the live game and of a
// benchmark running in the window has a Mission Control control; every control has a key or says why it has none;
// labels are unique (they are --ui-layout's ids); choices and sliders carry what they choose. Exit status 1 with
// every violation listed. `--controls` prints every control's label, one a line (mission_control_test.sh checks
// each against the layout the window wrote).
#include <cstdio>
#include <cstring>
#include <set>
#include <string>

#include "tools/play/actions.h"

using namespace rad::play;

int main(int argc, char** argv) {
  const bool list = argc == 2 && std::strcmp(argv[1], "--controls") == 0;
  int failures = 0;
  const auto fail = [&](const Binding& b, const char* why) {
    std::fprintf(stderr, "FAIL: action %d ('%s', key '%s', control '%s'): %s\n", static_cast<int>(b.action), b.what,
                 b.keys, b.control ? b.control : "(none)", why);
    ++failures;
  };
  std::set<std::string> labels;
  std::size_t keys = 0, controls = 0, keyless = 0;
  for (const auto table : {liveBindings(), benchBindings()}) {
    for (const Binding& b : table) {
      const bool hasKey = b.key != 0;
      keys += hasKey ? 1 : 0;
      if (hasKey && b.control == nullptr) fail(b, "a key without a Mission Control control");
      if (hasKey && b.noKey != nullptr) fail(b, "has a key and a reason for having none");
      if (!hasKey && b.control == nullptr) fail(b, "neither a key nor a control");
      if (!hasKey && b.control != nullptr && (b.noKey == nullptr || std::strlen(b.noKey) < 10)) {
        fail(b, "a control without a key and without the reason");
      }
      if (!hasKey && b.keys[0] != '\0') fail(b, "shows a key it does not have");
      if (b.control == nullptr) continue;
      ++controls;
      keyless += hasKey ? 0 : 1;
      if (!labels.insert(b.control).second) fail(b, "a control label used twice (the layout's ids must be unique)");
      if (bindingForControl(table, b.control) != &b) fail(b, "bindingForControl does not find this row");
      if (b.kind == Kind::PressButton && b.button == 0) fail(b, "a press button without a sim button");
      if (list) std::printf("%s\n", b.control);
    }
  }
  // The watch table keeps keys only (docs/ARCHITECTURE.md, "Mission Control": watching a trace has no panel), but
  // its keys must not carry controls that would never be drawn.
  for (const Binding& b : watchBindings()) {
    if (b.control != nullptr) fail(b, "a watch-mode control (no panel is drawn while watching)");
  }
  // Every choice value the panel offers is distinct per action.
  std::set<std::pair<int, float>> choices;
  for (const Binding& b : liveBindings()) {
    if (b.kind != Kind::Panel) continue;
    if (!choices.insert({static_cast<int>(b.action), b.delta}).second) fail(b, "the same choice twice");
  }
  if (!list) {
    std::printf("action table: %zu keys, %zu controls (%zu without a key, each with its reason); %d failure(s)\n", keys,
                controls, keyless, failures);
  }
  return failures == 0 ? 0 : 1;
}
