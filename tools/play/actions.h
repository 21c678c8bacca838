// tools/play/actions.h — the key map: one table from keys to actions (sim buttons, render settings, window
// actions, watch-mode transport), the F1 overlay drawn from it, and the keyboard that samples it. Held keys (A/D)
// are polled per tick; every other key is taken from press events (never from key repeat), one press per tick.
#pragma once
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "replay/replay.h"

struct GLFWwindow;

namespace rad::play {

enum class Action {
  // Sim buttons (exactly the masks `record` writes).
  Left, Right, Launch, SpawnOne, SpawnDouble, SpawnRgb, Autoplay, ResetLevel, NextLevel, ToggleDebris, ClearDebris,
  CapDown, CapUp,
  // Render settings (timed render events in the trace).
  BrightnessDown, BrightnessUp, GlowDown, GlowUp, StepsDown, StepsUp,
  // The window.
  NativeResolution, KeyMap, CycleVsync, Pause, Quit,
  // Watching a trace.
  StepOne, Back1s, Forward1s, Back10s, Forward10s, First, Last, Slower, Faster,
};

enum class Kind { HeldButton, PressButton, Setting, Window, Watch };

struct Binding {
  int key, altKey;      // GLFW key codes (altKey 0: none)
  const char* keys;     // as the overlay shows them
  Action action;
  Kind kind;
  std::uint16_t button; // sim::Button for the button kinds
  replay::RenderSetting setting;
  float delta;          // for settings
  const char* what;
};

// Live play and watch mode each have their table.
std::span<const Binding> liveBindings();
std::span<const Binding> watchBindings();
const Binding* bindingFor(std::span<const Binding> table, Action a);

// A setting changed by one key press, clamped to its range (brightness and glow 0..10 in steps of 0.1, steps 1..1024).
float stepSetting(replay::RenderSetting setting, float current, float delta);
float settingValue(const replay::RenderSettings& s, replay::RenderSetting setting);
void setSetting(replay::RenderSettings& s, replay::RenderSetting setting, float value);

// The keyboard of a GLFW window: press events queued (for the press kinds), sticky "was down" flags for the held
// kinds so that a tap shorter than a tick still counts once. ImGui's key callback is called too when `imgui`.
class Keyboard {
 public:
  Keyboard(GLFWwindow* window, std::span<const Binding> table, bool imgui);
  ~Keyboard();
  Keyboard(const Keyboard&) = delete;
  Keyboard& operator=(const Keyboard&) = delete;
  // Presses since the last call, oldest first.
  std::vector<Action> takePresses();
  // For one tick: is the held key down now, or was it pressed since the last tick?
  bool heldForTick(Action a);

  void onKey(int key, int action);
  bool forwardsToImGui() const { return imgui_; }

 private:
  GLFWwindow* window_;
  std::span<const Binding> table_;
  bool imgui_;
  std::deque<Action> presses_;
  std::vector<Action> tapped_;
};

}  // namespace rad::play
