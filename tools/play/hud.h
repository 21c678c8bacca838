// tools/play/hud.h — the heads-up display (Dear ImGui): FPS, GPU frame time with a graph of the last seconds, the
// game's counts, VSync mode and fallback, render size and mode, tick and trace; in watch mode the trace's position,
// speed, final hash and any desync; the F1 key map, drawn from the action table.
#pragma once
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "actions.h"
#include "presenter.h"

namespace rad::play {

// How long the HUD shows the last bug report's line (Mission Control keeps it under its button).
inline constexpr std::chrono::seconds kNoticeTime{20};

struct HudInfo {
  std::uint32_t tick = 0;
  std::uint32_t bricks = 0, balls = 0, debris = 0, debrisCap = 0, level = 0;
  bool autoplay = false, debrisOn = true;
  replay::RenderSettings settings;
  std::uint32_t renderWidth = 0, renderHeight = 0;
  std::string mode, effects, device, traceFile;
  PresentState present;
  bool paused = false;
  // Watch mode.
  bool watching = false;
  std::uint32_t lastTick = 0;
  double speed = 1.0;
  double achievedSpeed = 0.0;  // what the last second reached; 0: not known
  std::string finalHash;
  std::optional<std::uint32_t> desyncTick;
  // The last bug report (F12): where it went, or why it was not saved; empty once kNoticeTime has passed.
  std::string notice;
  bool noticeOk = false;
};

// Before ImGui::Begin: the window sized to its contents but never past the display's edges (8 px margins), so that in
// a small window it scrolls instead of running off screen. Mission Control's panels and the key map use it.
void fitNextWindowToDisplay();

class Hud {
 public:
  // One presented frame: its GPU time (timestamps).
  void addFrame(double gpuMs);
  double fps() const;
  double gpuMs() const { return samples_.empty() ? 0.0 : samples_.back().gpuMs; }
  // Per frame over the last 10 s (Mission Control's graphs): FPS (from the interval to the frame before), GPU ms.
  std::vector<float> fpsGraph() const;
  std::vector<float> gpuGraph() const;
  // Between ImGui::NewFrame and ImGui::Render.
  // The status window (top left) unless `status` is false (Mission Control shows the same then), and the keys
  // window (top right) when showKeys.
  void draw(const HudInfo& info, std::span<const Binding> keys, bool showKeys, bool status = true) const;
  // After draw, before ImGui::Render: the status window's and the key map's rectangles ({x, y, w, h} in window pixels)
  // for --ui-layout; nullopt for a window not drawn this frame.
  static std::optional<std::array<int, 4>> statusRect();
  static std::optional<std::array<int, 4>> keysRect();

 private:
  struct Sample {
    std::chrono::steady_clock::time_point at;
    double gpuMs;
  };
  std::deque<Sample> samples_;  // the last few seconds
  void drawStatus(const HudInfo& info, int flags) const;
  void drawKeys(const HudInfo& info, std::span<const Binding> keys) const;
};

}  // namespace rad::play
