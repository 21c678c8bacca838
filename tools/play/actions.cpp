// tools/play/actions.cpp — the key map (the guide's keyboard reference) and the keyboard that samples it.
#include "actions.h"

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>

#include <algorithm>
#include <cmath>

namespace rad::play {
namespace {

using replay::RenderSetting;
constexpr RenderSetting kNone = RenderSetting::Brightness;

constexpr Binding kLive[] = {
    {GLFW_KEY_A, GLFW_KEY_LEFT, "A", Action::Left, Kind::HeldButton, sim::kLeft, kNone, 0, "move paddle left (held)"},
    {GLFW_KEY_D, GLFW_KEY_RIGHT, "D", Action::Right, Kind::HeldButton, sim::kRight, kNone, 0, "move paddle right (held)"},
    {GLFW_KEY_SPACE, 0, "Space", Action::Launch, Kind::PressButton, sim::kLaunch, kNone, 0, "launch ball"},
    {GLFW_KEY_1, GLFW_KEY_KP_1, "1", Action::SpawnOne, Kind::PressButton, sim::kSpawnOne, kNone, 0, "+1 ball (split the highest)"},
    {GLFW_KEY_2, GLFW_KEY_KP_2, "2", Action::SpawnDouble, Kind::PressButton, sim::kSpawnDouble, kNone, 0, "x2 (duplicate every ball)"},
    {GLFW_KEY_3, GLFW_KEY_KP_3, "3", Action::SpawnRgb, Kind::PressButton, sim::kSpawnRgb, kNone, 0, "RGB split (red, green, blue balls)"},
    {GLFW_KEY_B, 0, "B", Action::Autoplay, Kind::PressButton, sim::kToggleAutoplay, kNone, 0, "autoplay on/off"},
    {GLFW_KEY_R, 0, "R", Action::ResetLevel, Kind::PressButton, sim::kResetLevel, kNone, 0, "reset the level"},
    {GLFW_KEY_L, 0, "L", Action::NextLevel, Kind::PressButton, sim::kNextLevel, kNone, 0, "next level"},
    {GLFW_KEY_MINUS, GLFW_KEY_KP_SUBTRACT, "-", Action::BrightnessDown, Kind::Setting, 0, RenderSetting::Brightness, -0.1f, "brightness -0.1"},
    {GLFW_KEY_EQUAL, GLFW_KEY_KP_ADD, "+ (=)", Action::BrightnessUp, Kind::Setting, 0, RenderSetting::Brightness, 0.1f, "brightness +0.1"},
    {GLFW_KEY_G, 0, "G", Action::GlowDown, Kind::Setting, 0, RenderSetting::Glow, -0.1f, "ball glow -0.1"},
    {GLFW_KEY_H, 0, "H", Action::GlowUp, Kind::Setting, 0, RenderSetting::Glow, 0.1f, "ball glow +0.1"},
    {GLFW_KEY_LEFT_BRACKET, 0, "[", Action::StepsDown, Kind::Setting, 0, RenderSetting::Steps, -8.0f, "ray steps -8 (1..1024)"},
    {GLFW_KEY_RIGHT_BRACKET, 0, "]", Action::StepsUp, Kind::Setting, 0, RenderSetting::Steps, 8.0f, "ray steps +8 (1..1024)"},
    {GLFW_KEY_V, 0, "V", Action::ToggleDebris, Kind::PressButton, sim::kToggleDebris, kNone, 0, "debris on/off"},
    {GLFW_KEY_C, 0, "C", Action::ClearDebris, Kind::PressButton, sim::kClearDebris, kNone, 0, "clear all debris"},
    {GLFW_KEY_N, 0, "N", Action::CapDown, Kind::PressButton, sim::kDebrisCapDown, kNone, 0, "debris cap -32 (8..8192)"},
    {GLFW_KEY_M, 0, "M", Action::CapUp, Kind::PressButton, sim::kDebrisCapUp, kNone, 0, "debris cap +32 (8..8192)"},
    {GLFW_KEY_P, 0, "P", Action::NativeResolution, Kind::Window, 0, kNone, 0, "render at the window's native resolution (and back)"},
    {GLFW_KEY_F1, 0, "F1", Action::KeyMap, Kind::Window, 0, kNone, 0, "this key map"},
    {GLFW_KEY_F2, 0, "F2", Action::CycleVsync, Kind::Window, 0, kNone, 0, "VSync: off -> on -> triple"},
    {GLFW_KEY_ESCAPE, GLFW_KEY_PAUSE, "Esc, Pause", Action::Pause, Kind::Window, 0, kNone, 0, "pause (the sim clock stops)"},
    {GLFW_KEY_Q, 0, "Q", Action::Quit, Kind::Window, 0, kNone, 0, "quit (the trace is written)"},
};

constexpr Binding kWatch[] = {
    {GLFW_KEY_SPACE, GLFW_KEY_ESCAPE, "Space, Esc", Action::Pause, Kind::Window, 0, kNone, 0, "pause / play"},
    {GLFW_KEY_PAUSE, 0, "Pause", Action::Pause, Kind::Window, 0, kNone, 0, "pause / play"},
    {GLFW_KEY_PERIOD, 0, ".", Action::StepOne, Kind::Watch, 0, kNone, 0, "one tick (pauses)"},
    {GLFW_KEY_LEFT, 0, "Left", Action::Back1s, Kind::Watch, 0, kNone, 0, "back 1 s"},
    {GLFW_KEY_RIGHT, 0, "Right", Action::Forward1s, Kind::Watch, 0, kNone, 0, "forward 1 s"},
    {GLFW_KEY_PAGE_UP, 0, "PgUp", Action::Back10s, Kind::Watch, 0, kNone, 0, "back 10 s"},
    {GLFW_KEY_PAGE_DOWN, 0, "PgDn", Action::Forward10s, Kind::Watch, 0, kNone, 0, "forward 10 s"},
    {GLFW_KEY_HOME, 0, "Home", Action::First, Kind::Watch, 0, kNone, 0, "first tick"},
    {GLFW_KEY_END, 0, "End", Action::Last, Kind::Watch, 0, kNone, 0, "last tick"},
    {GLFW_KEY_MINUS, GLFW_KEY_KP_SUBTRACT, "-", Action::Slower, Kind::Watch, 0, kNone, 0, "half speed (down to 1/2x)"},
    {GLFW_KEY_EQUAL, GLFW_KEY_KP_ADD, "+ (=)", Action::Faster, Kind::Watch, 0, kNone, 0, "double speed (up to 8x)"},
    {GLFW_KEY_P, 0, "P", Action::NativeResolution, Kind::Window, 0, kNone, 0, "render at the window's native resolution (and back)"},
    {GLFW_KEY_F1, 0, "F1", Action::KeyMap, Kind::Window, 0, kNone, 0, "this key map"},
    {GLFW_KEY_F2, 0, "F2", Action::CycleVsync, Kind::Window, 0, kNone, 0, "VSync: off -> on -> triple"},
    {GLFW_KEY_Q, 0, "Q", Action::Quit, Kind::Window, 0, kNone, 0, "quit"},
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

Keyboard::~Keyboard() {
  glfwSetKeyCallback(window_, nullptr);
  glfwSetWindowUserPointer(window_, nullptr);
}

void Keyboard::onKey(int key, int action) {
  if (action != GLFW_PRESS) return;  // releases and key repeat are not actions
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
