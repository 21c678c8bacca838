// tools/play/actions.cpp — the key map (the guide's keyboard reference) and the keyboard that samples it.
#include "actions.h"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "base/limits.h"

namespace rad::play {
namespace {

// F12's line in the key map says "the last 3 s": what the report window keeps (base/limits.h).
static_assert((limits::kWindowReportFrames - 1) * limits::kWindowReportSpacingTicks == 3 * 60);

using replay::RenderSetting;
constexpr RenderSetting kNone = RenderSetting::Brightness;

// Why a control has no key.
constexpr const char* kChoice = "one of several values: the guide's key map has no key per value";
constexpr const char* kChoiceF2 = "one of three values: F2 cycles them (its control: cycle VSync)";
constexpr const char* kValue = "a slider's value: the keys step it (-/+, G/H, [/])";
constexpr const char* kLevel = "a level by number: L steps to the next level, R resets the level";
constexpr const char* kDialog = "a button of the benchmark's dialog or results: the guide's key map has no key for it";

// Columns: key, alternative key, keys as shown, action, kind, sim button, setting, step or choice value, what it
// does, the Mission Control control's label, and (for a control without a key) why it has none.
constexpr Binding kLive[] = {
    {GLFW_KEY_A, GLFW_KEY_LEFT, "A", Action::Left, Kind::HeldButton, sim::kLeft, kNone, 0, "move paddle left (held)", "paddle left", nullptr},
    {GLFW_KEY_D, GLFW_KEY_RIGHT, "D", Action::Right, Kind::HeldButton, sim::kRight, kNone, 0, "move paddle right (held)", "paddle right", nullptr},
    {GLFW_KEY_SPACE, 0, "Space", Action::Launch, Kind::PressButton, sim::kLaunch, kNone, 0, "launch ball", "launch", nullptr},
    {GLFW_KEY_1, GLFW_KEY_KP_1, "1", Action::SpawnOne, Kind::PressButton, sim::kSpawnOne, kNone, 0, "+1 ball (split the highest)", "+1", nullptr},
    {GLFW_KEY_2, GLFW_KEY_KP_2, "2", Action::SpawnDouble, Kind::PressButton, sim::kSpawnDouble, kNone, 0, "x2 (duplicate every ball)", "x2", nullptr},
    {GLFW_KEY_3, GLFW_KEY_KP_3, "3", Action::SpawnRgb, Kind::PressButton, sim::kSpawnRgb, kNone, 0, "RGB split (red, green, blue balls)", "RGB", nullptr},
    {GLFW_KEY_B, 0, "B", Action::Autoplay, Kind::PressButton, sim::kToggleAutoplay, kNone, 0, "autoplay on/off", "autoplay", nullptr},
    {GLFW_KEY_R, 0, "R", Action::ResetLevel, Kind::PressButton, sim::kResetLevel, kNone, 0, "reset the level", "reset", nullptr},
    {GLFW_KEY_L, 0, "L", Action::NextLevel, Kind::PressButton, sim::kNextLevel, kNone, 0, "next level", "next level", nullptr},
    {GLFW_KEY_MINUS, GLFW_KEY_KP_SUBTRACT, "-", Action::BrightnessDown, Kind::Setting, 0, RenderSetting::Brightness, -0.1f, "brightness -0.1", "brightness -", nullptr},
    {GLFW_KEY_EQUAL, GLFW_KEY_KP_ADD, "+ (=)", Action::BrightnessUp, Kind::Setting, 0, RenderSetting::Brightness, 0.1f, "brightness +0.1", "brightness +", nullptr},
    {GLFW_KEY_G, 0, "G", Action::GlowDown, Kind::Setting, 0, RenderSetting::Glow, -0.1f, "ball glow -0.1", "glow -", nullptr},
    {GLFW_KEY_H, 0, "H", Action::GlowUp, Kind::Setting, 0, RenderSetting::Glow, 0.1f, "ball glow +0.1", "glow +", nullptr},
    {GLFW_KEY_LEFT_BRACKET, 0, "[", Action::StepsDown, Kind::Setting, 0, RenderSetting::Steps, -8.0f, "ray steps -8 (1..1024)", "steps -", nullptr},
    {GLFW_KEY_RIGHT_BRACKET, 0, "]", Action::StepsUp, Kind::Setting, 0, RenderSetting::Steps, 8.0f, "ray steps +8 (1..1024)", "steps +", nullptr},
    {GLFW_KEY_V, 0, "V", Action::ToggleDebris, Kind::PressButton, sim::kToggleDebris, kNone, 0, "debris on/off", "debris on/off", nullptr},
    {GLFW_KEY_C, 0, "C", Action::ClearDebris, Kind::PressButton, sim::kClearDebris, kNone, 0, "clear all debris", "clear debris", nullptr},
    {GLFW_KEY_N, 0, "N", Action::CapDown, Kind::PressButton, sim::kDebrisCapDown, kNone, 0, "debris cap -32 (8..8192)", "cap -32", nullptr},
    {GLFW_KEY_M, 0, "M", Action::CapUp, Kind::PressButton, sim::kDebrisCapUp, kNone, 0, "debris cap +32 (8..8192)", "cap +32", nullptr},
    {GLFW_KEY_P, 0, "P", Action::NativeResolution, Kind::Window, 0, kNone, 0, "render at the window's native resolution (and back)", "native", nullptr},
    {GLFW_KEY_F1, 0, "F1", Action::KeyMap, Kind::Window, 0, kNone, 0, "this key map", "key map", nullptr},
    {GLFW_KEY_F2, 0, "F2", Action::CycleVsync, Kind::Window, 0, kNone, 0, "VSync: off -> on -> triple", "cycle VSync", nullptr},
    {GLFW_KEY_TAB, 0, "Tab", Action::TogglePanel, Kind::Window, 0, kNone, 0, "Mission Control panel on/off", "hide panel", nullptr},
    {GLFW_KEY_ESCAPE, GLFW_KEY_PAUSE, "Esc, Pause", Action::Pause, Kind::Window, 0, kNone, 0, "pause (the sim clock stops)", "pause", nullptr},
    {GLFW_KEY_Q, 0, "Q", Action::Quit, Kind::Window, 0, kNone, 0, "quit (the trace is written)", "quit", nullptr},
    {GLFW_KEY_F12, 0, "F12", Action::SaveReport, Kind::Window, 0, kNone, 0, "save a bug report (.rreport) of this tick and the last 3 s", "Save bug report", nullptr},
    // Mission Control only: choices among several values, and values, that the guide's key map has no key for.
    {0, 0, "", Action::SetSize, Kind::Panel, 0, kNone, 0, "render at 480p", "480p", kChoice},
    {0, 0, "", Action::SetSize, Kind::Panel, 0, kNone, 1, "render at 720p", "720p", kChoice},
    {0, 0, "", Action::SetSize, Kind::Panel, 0, kNone, 2, "render at 1080p", "1080p", kChoice},
    {0, 0, "", Action::SetSize, Kind::Panel, 0, kNone, 3, "render at 2.5K", "2.5K", kChoice},
    {0, 0, "", Action::SetSize, Kind::Panel, 0, kNone, 4, "render at 4K", "4K", kChoice},
    {0, 0, "", Action::DebrisPreset, Kind::Panel, 0, kNone, 0, "no debris", "no debris", kChoice},
    {0, 0, "", Action::DebrisPreset, Kind::Panel, 0, kNone, 80, "debris on, cap 80", "80 debris", kChoice},
    {0, 0, "", Action::DebrisPreset, Kind::Panel, 0, kNone, 320, "debris on, cap near 320 (the cap moves by 32)", "320 debris", kChoice},
    {0, 0, "", Action::DebrisPreset, Kind::Panel, 0, kNone, 640, "debris on, cap near 640 (the cap moves by 32)", "640 debris", kChoice},
    {0, 0, "", Action::SetVsync, Kind::Panel, 0, kNone, 0, "VSync off (IMMEDIATE)", "VSync off", kChoiceF2},
    {0, 0, "", Action::SetVsync, Kind::Panel, 0, kNone, 1, "VSync on (FIFO)", "VSync on", kChoiceF2},
    {0, 0, "", Action::SetVsync, Kind::Panel, 0, kNone, 2, "triple buffer (MAILBOX)", "Triple buffer", kChoiceF2},
    {0, 0, "", Action::SetBrightness, Kind::Setting, 0, RenderSetting::Brightness, 0, "brightness 0..10", "brightness", kValue},
    {0, 0, "", Action::SetGlow, Kind::Setting, 0, RenderSetting::Glow, 0, "ball glow 0..10", "ball glow", kValue},
    {0, 0, "", Action::SetSteps, Kind::Setting, 0, RenderSetting::Steps, 0, "ray steps 1..1024", "ray steps", kValue},
    {0, 0, "", Action::SetLevel, Kind::Panel, 0, kNone, 0, "level 1", "level 1", kLevel},
    {0, 0, "", Action::SetLevel, Kind::Panel, 0, kNone, 1, "level 2", "level 2", kLevel},
    {0, 0, "", Action::SetLevel, Kind::Panel, 0, kNone, 2, "level 3", "level 3", kLevel},
    {0, 0, "", Action::SetLevel, Kind::Panel, 0, kNone, 3, "level 4", "level 4", kLevel},
    {0, 0, "", Action::SetLevel, Kind::Panel, 0, kNone, 4, "level 5", "level 5", kLevel},
    {0, 0, "", Action::SetLevel, Kind::Panel, 0, kNone, 5, "level 6", "level 6", kLevel},
    {0, 0, "", Action::SetMode, Kind::Panel, 0, kNone, 0, "fast mode (native GPU arithmetic)", "fast", kChoice},
    {0, 0, "", Action::SetMode, Kind::Panel, 0, kNone, 1, "strict mode (bit-identical to the CPU reference)", "strict", kChoice},
    {0, 0, "", Action::SetEffects, Kind::Panel, 0, kNone, 0, "effects: only the needed work", "effects needed", kChoice},
    {0, 0, "", Action::SetEffects, Kind::Panel, 0, kNone, 1, "effects: all (the reference workload)", "effects all", kChoice},
    {0, 0, "", Action::OpenBenchDialog, Kind::Window, 0, kNone, 0, "the benchmark's configuration dialog", "Launch Benchmark", kDialog},
    {0, 0, "", Action::StartBenchmark, Kind::Window, 0, kNone, 0, "run the benchmark with the dialog's settings", "Start", kDialog},
    {0, 0, "", Action::CloseBenchDialog, Kind::Window, 0, kNone, 0, "close the dialog", "Close dialog", kDialog},
    {0, 0, "", Action::OpenReport, Kind::Window, 0, kNone, 0, "open the HTML report (xdg-open)", "Open report", kDialog},
    {0, 0, "", Action::CloseResults, Kind::Window, 0, kNone, 0, "close the benchmark's results", "Close results", kDialog},
};

// A benchmark running in the window: the keyboard is this table until it ends.
constexpr Binding kBench[] = {
    {GLFW_KEY_ESCAPE, 0, "Esc", Action::CancelBenchmark, Kind::Window, 0, kNone, 0, "cancel the benchmark (files kept, marked incomplete)", "Cancel (Esc)", nullptr},
    // Q quits wherever the window is; here it must first stop the measurement, whose files are kept as Esc keeps them.
    {GLFW_KEY_Q, 0, "Q", Action::Quit, Kind::Window, 0, kNone, 0, "cancel the benchmark and quit (files kept, marked incomplete; the trace is written)", "Cancel and quit (Q)", nullptr},
};

constexpr Binding kWatch[] = {
    {GLFW_KEY_SPACE, GLFW_KEY_ESCAPE, "Space, Esc", Action::Pause, Kind::Window, 0, kNone, 0, "pause / play", nullptr, nullptr},
    {GLFW_KEY_PAUSE, 0, "Pause", Action::Pause, Kind::Window, 0, kNone, 0, "pause / play", nullptr, nullptr},
    {GLFW_KEY_PERIOD, 0, ".", Action::StepOne, Kind::Watch, 0, kNone, 0, "one tick (pauses)", nullptr, nullptr},
    {GLFW_KEY_LEFT, 0, "Left", Action::Back1s, Kind::Watch, 0, kNone, 0, "back 1 s", nullptr, nullptr},
    {GLFW_KEY_RIGHT, 0, "Right", Action::Forward1s, Kind::Watch, 0, kNone, 0, "forward 1 s", nullptr, nullptr},
    {GLFW_KEY_PAGE_UP, 0, "PgUp", Action::Back10s, Kind::Watch, 0, kNone, 0, "back 10 s", nullptr, nullptr},
    {GLFW_KEY_PAGE_DOWN, 0, "PgDn", Action::Forward10s, Kind::Watch, 0, kNone, 0, "forward 10 s", nullptr, nullptr},
    {GLFW_KEY_HOME, 0, "Home", Action::First, Kind::Watch, 0, kNone, 0, "first tick", nullptr, nullptr},
    {GLFW_KEY_END, 0, "End", Action::Last, Kind::Watch, 0, kNone, 0, "last tick", nullptr, nullptr},
    {GLFW_KEY_MINUS, GLFW_KEY_KP_SUBTRACT, "-", Action::Slower, Kind::Watch, 0, kNone, 0, "half speed (down to 1/2x)", nullptr, nullptr},
    {GLFW_KEY_EQUAL, GLFW_KEY_KP_ADD, "+ (=)", Action::Faster, Kind::Watch, 0, kNone, 0, "double speed (up to 8x)", nullptr, nullptr},
    {GLFW_KEY_P, 0, "P", Action::NativeResolution, Kind::Window, 0, kNone, 0, "render at the window's native resolution (and back)", nullptr, nullptr},
    {GLFW_KEY_F1, 0, "F1", Action::KeyMap, Kind::Window, 0, kNone, 0, "this key map", nullptr, nullptr},
    {GLFW_KEY_F2, 0, "F2", Action::CycleVsync, Kind::Window, 0, kNone, 0, "VSync: off -> on -> triple", nullptr, nullptr},
    {GLFW_KEY_Q, 0, "Q", Action::Quit, Kind::Window, 0, kNone, 0, "quit", nullptr, nullptr},
};

void onGlfwKey(GLFWwindow* window, int key, int scancode, int action, int mods) {
  auto* k = static_cast<Keyboard*>(glfwGetWindowUserPointer(window));
  if (k != nullptr) k->onKey(key, action);
  if (k != nullptr && k->forwardsToImGui()) {
    ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
  }
}

}  // namespace

std::span<const Binding> liveBindings() { return kLive; }
std::span<const Binding> watchBindings() { return kWatch; }
std::span<const Binding> benchBindings() { return kBench; }

const Binding* bindingForControl(std::span<const Binding> table, std::string_view control) {
  for (const Binding& b : table) {
    if (b.control != nullptr && control == b.control) return &b;
  }
  return nullptr;
}

Command commandFor(const Binding& b) { return {b.action, b.delta}; }

const Binding* bindingFor(std::span<const Binding> table, Action a) {
  for (const Binding& b : table) {
    if (b.action == a) return &b;
  }
  return nullptr;
}

float settingValue(const replay::RenderSettings& s, RenderSetting setting) {
  switch (setting) {
    case RenderSetting::Brightness: return s.brightness;
    case RenderSetting::Glow: return s.glow;
    case RenderSetting::Steps: return static_cast<float>(s.steps);
  }
  return 0.0f;
}

void setSetting(replay::RenderSettings& s, RenderSetting setting, float value) {
  switch (setting) {
    case RenderSetting::Brightness: s.brightness = value; break;
    case RenderSetting::Glow: s.glow = value; break;
    case RenderSetting::Steps: s.steps = static_cast<std::uint32_t>(value); break;
  }
}

float stepSetting(RenderSetting setting, float current, float delta) {
  if (setting == RenderSetting::Steps) return std::clamp(std::round(current + delta), 1.0f, 1024.0f);
  // Tenths, so that ten presses of +0.1 give exactly the value a script would write (1.0 + 0.1 * 10 drifts).
  const float tenths = std::round(current * 10.0f) + std::round(delta * 10.0f);
  return std::clamp(tenths / 10.0f, 0.0f, 10.0f);
}

Keyboard::Keyboard(GLFWwindow* window, std::span<const Binding> table, bool imgui)
    : window_(window), table_(table), imgui_(imgui) {
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, onGlfwKey);
}

void Keyboard::setTable(std::span<const Binding> table) {
  table_ = table;
  presses_.clear();
  tapped_.clear();
}

Keyboard::~Keyboard() {
  glfwSetKeyCallback(window_, nullptr);
  glfwSetWindowUserPointer(window_, nullptr);
}

void Keyboard::onKey(int key, int action) {
  if (action != GLFW_PRESS || key <= 0) return;  // releases and key repeat are not actions
  if (imgui_ && ImGui::GetCurrentContext() != nullptr && ImGui::GetIO().WantTextInput) return;  // typing in a field
  for (const Binding& b : table_) {
    if (b.key != key && (b.altKey == 0 || b.altKey != key)) continue;
    if (b.kind == Kind::HeldButton) {
      tapped_.push_back(b.action);
    } else {
      presses_.push_back(b.action);
    }
    return;
  }
}

std::vector<Action> Keyboard::takePresses() {
  std::vector<Action> out(presses_.begin(), presses_.end());
  presses_.clear();
  return out;
}

bool Keyboard::heldForTick(Action a) {
  const Binding* b = bindingFor(table_, a);
  if (b == nullptr) return false;
  bool down = glfwGetKey(window_, b->key) == GLFW_PRESS || (b->altKey != 0 && glfwGetKey(window_, b->altKey) == GLFW_PRESS);
  auto it = std::find(tapped_.begin(), tapped_.end(), a);
  if (it != tapped_.end()) {
    tapped_.erase(it);
    down = true;
  }
  return down;
}

}  // namespace rad::play
