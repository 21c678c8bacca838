// tools/play/actions.h — the action table: one table from keys AND Mission Control controls to actions (sim
// buttons, render settings, window actions, the benchmark, watch-mode transport), the F1 overlay drawn from it, and
// the keyboard that samples it. A key press and a click on the control of the same row become the same Command, so
// the panel and the keyboard cannot drift apart (tests/play/actions_test.cpp walks the tables: every key has a
// control, every control a key or the reason it has none). Held keys (A/D) are polled per tick; every other key is
// taken from press events (never from key repeat), one press per tick.
#pragma once
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <string_view>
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
  NativeResolution, KeyMap, CycleVsync, Pause, Quit, SaveReport,
  // Watching a trace.
  StepOne, Back1s, Forward1s, Back10s, Forward10s, First, Last, Slower, Faster,
  // Mission Control: choices and values (the Command's value says which), the panel, the benchmark.
  SetSize, SetLevel, DebrisPreset, SetVsync, SetBrightness, SetGlow, SetSteps, SetMode, SetEffects, TogglePanel,
  OpenBenchDialog, StartBenchmark, CloseBenchDialog, CancelBenchmark, OpenReport, CloseResults,
};

// HeldButton: down while held (key or control); PressButton: one sim button per press; Setting: a render setting
// stepped by `delta` (or set to the Command's value); Window: the window and the session; Watch: transport; Panel:
// a Mission Control choice or value (the Command's value).
enum class Kind { HeldButton, PressButton, Setting, Window, Watch, Panel };

struct Binding {
  int key, altKey;      // GLFW key codes (altKey 0: none)
  const char* keys;     // as the overlay shows them
  Action action;
  Kind kind;
  std::uint16_t button; // sim::Button for the button kinds
  replay::RenderSetting setting;
  float delta;          // settings: one press's step; choices: the value the control chooses
  const char* what;
  const char* control;  // the Mission Control control's label (its id in --ui-layout); nullptr: none
  const char* noKey;    // a control without a key: why it has none
};

// What a key press or a control hands the session: the action and, for choices and sliders, the value.
struct Command {
  Action action;
  float value = 0.0f;
};

// Live play (keys and Mission Control), a benchmark running in the window, and watch mode each have their table.
std::span<const Binding> liveBindings();
std::span<const Binding> benchBindings();
std::span<const Binding> watchBindings();
const Binding* bindingFor(std::span<const Binding> table, Action a);
const Binding* bindingForControl(std::span<const Binding> table, std::string_view control);
// The Command a row gives: its action and its choice value (a slider sets the value itself).
Command commandFor(const Binding& b);

// The panel's choices, indexed by SetSize's value: 480p, 720p, 1080p, 2.5K, 4K.
inline constexpr std::uint32_t kSizeChoices[][2] = {{854, 480}, {1280, 720}, {1920, 1080}, {2560, 1440}, {3840, 2160}};

// A setting changed by one key press, clamped to its range (brightness and glow 0..10 in steps of 0.1, steps 1..1024).
float stepSetting(replay::RenderSetting setting, float current, float delta);
float settingValue(const replay::RenderSettings& s, replay::RenderSetting setting);
void setSetting(replay::RenderSettings& s, replay::RenderSetting setting, float value);

// The keyboard of a GLFW window: press events queued (for the press kinds), sticky "was down" flags for the held
// kinds so that a tap shorter than a tick still counts once. ImGui's key callback is called too when `imgui`.
class Keyboard {
 public:
  Keyboard(GLFWwindow* window, std::span<const Binding> table, bool imgui);
  // A benchmark in the window swaps in its own table (Esc cancels), then the live one back.
  void setTable(std::span<const Binding> table);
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
