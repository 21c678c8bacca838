// tools/play/hud.cpp — the HUD's two ImGui windows: statistics (top left) and the key map (F1).
#include "hud.h"

#include <fmt/format.h>
#include <imgui.h>
#include <imgui_internal.h>  // BringWindowToDisplayFront

#include <algorithm>
#include <vector>

namespace rad::play {
namespace {
constexpr double kGraphSeconds = 5.0;
constexpr float kCompactHudBelowHeight = 360.0f;  // display pixels: below, the HUD leaves out its graph and settings
constexpr double kHistorySeconds = 10.0;  // Mission Control's graphs
constexpr double kFpsSeconds = 1.0;
constexpr const char* kStatusWindow = "Radiance";
constexpr const char* kKeysWindow = "Keys";

std::optional<std::array<int, 4>> windowRect(const char* name) {
  const ImGuiWindow* w = ImGui::FindWindowByName(name);
  if (w == nullptr || !w->Active) return std::nullopt;
  return std::array<int, 4>{static_cast<int>(w->Pos.x), static_cast<int>(w->Pos.y), static_cast<int>(w->Size.x),
                            static_cast<int>(w->Size.y)};
}
}  // namespace

std::optional<std::array<int, 4>> Hud::statusRect() { return windowRect(kStatusWindow); }
std::optional<std::array<int, 4>> Hud::keysRect() { return windowRect(kKeysWindow); }

void Hud::addFrame(double gpuMs) {
  const auto now = std::chrono::steady_clock::now();
  samples_.push_back({now, gpuMs});
  while (!samples_.empty() && std::chrono::duration<double>(now - samples_.front().at).count() > kHistorySeconds) {
    samples_.pop_front();
  }
}

std::vector<float> Hud::fpsGraph() const {
  std::vector<float> v;
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    const double dt = std::chrono::duration<double>(samples_[i].at - samples_[i - 1].at).count();
    v.push_back(dt > 0.0 ? static_cast<float>(1.0 / dt) : 0.0f);
  }
  return v;
}

std::vector<float> Hud::gpuGraph() const {
  std::vector<float> v;
  for (const Sample& s : samples_) v.push_back(static_cast<float>(s.gpuMs));
  return v;
}

double Hud::fps() const {
  if (samples_.size() < 2) return 0.0;
  const auto last = samples_.back().at;
  std::size_t n = 0;
  auto first = last;
  for (auto it = samples_.rbegin(); it != samples_.rend(); ++it) {
    if (std::chrono::duration<double>(last - it->at).count() > kFpsSeconds) break;
    first = it->at;
    ++n;
  }
  const double span = std::chrono::duration<double>(last - first).count();
  if (n < 2 || span <= 0.0) {
    // Slower than one frame a second: the last interval.
    const double gap = std::chrono::duration<double>(last - samples_[samples_.size() - 2].at).count();
    return gap > 0.0 ? 1.0 / gap : 0.0;
  }
  return static_cast<double>(n - 1) / span;
}

void Hud::draw(const HudInfo& in, std::span<const Binding> keys, bool showKeys, bool status) const {
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs;
  if (status) drawStatus(in, flags);
  if (showKeys) drawKeys(in, keys);
}

void Hud::drawStatus(const HudInfo& in, int flags) const {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.6f);
  if (ImGui::Begin(kStatusWindow, nullptr, flags)) {
    ImGui::Text("%.1f FPS   GPU %.2f ms", fps(), gpuMs());
    std::vector<float> ms;
    ms.reserve(samples_.size());
    const auto newest = samples_.empty() ? std::chrono::steady_clock::now() : samples_.back().at;
    for (const Sample& s : samples_) {
      if (std::chrono::duration<double>(newest - s.at).count() <= kGraphSeconds) ms.push_back(static_cast<float>(s.gpuMs));
    }
    const float top = ms.empty() ? 1.0f : std::max(1.0f, *std::max_element(ms.begin(), ms.end()) * 1.2f);
    // In a small window the HUD keeps what a player needs (the game, the trace's sync, the keys) and leaves the graph
    // and the settings, which Mission Control shows, out: the window takes no input, so it could not scroll.
    const bool compact = ImGui::GetIO().DisplaySize.y < kCompactHudBelowHeight;
    if (!compact) {
      ImGui::TextDisabled("GPU ms, last %.0f s (top %.1f)", kGraphSeconds, static_cast<double>(top));
      ImGui::PlotLines("##gpu", ms.data(), static_cast<int>(ms.size()), 0, nullptr, 0.0f, top, ImVec2(220, 36));
    }
    // PAUSED shares the tick's line: a line more would be cut off for a frame, since an auto-sized window takes the
    // size of the frame before's content (a second at lavapipe's frame rates).
    ImGui::Text("tick %u (%.1f s)", in.tick, in.tick / 60.0);
    if (in.paused) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.2f, 1.0f), " PAUSED");
    }
    if (in.watching) {
      // Each frame steps at most a few ticks per 1x of speed: a frame rate too low for the speed caps it, and the
      // HUD says what it reaches rather than what was asked.
      if (in.achievedSpeed > 0.0 && in.achievedSpeed < 0.9 * in.speed) {
        ImGui::Text("watching: %u / %u ticks, %gx (%.1fx reached: the frame rate caps it)", in.tick, in.lastTick,
                    in.speed, in.achievedSpeed);
      } else {
        ImGui::Text("watching: %u / %u ticks, %gx", in.tick, in.lastTick, in.speed);
      }
      ImGui::Text("final hash %s", in.finalHash.c_str());
      if (in.desyncTick) {
        ImGui::TextColored(ImVec4(1.0f, 0.25f, 0.25f, 1.0f), "DESYNC at tick %u: the replay differs from the recording",
                           *in.desyncTick);
      } else {
        ImGui::TextColored(ImVec4(0.4f, 1.0f, 0.4f, 1.0f), "in sync with the recording");
      }
    }
    ImGui::Text("bricks %u  balls %u  debris %u/%u%s", in.bricks, in.balls, in.debris, in.debrisCap,
                in.debrisOn ? "" : " (off)");
    ImGui::Text("level %u  autoplay %s", in.level + 1, in.autoplay ? "on" : "off");
    if (!compact) {
      ImGui::Text("brightness %.1f  glow %.1f  steps %u", in.settings.brightness, in.settings.glow, in.settings.steps);
      ImGui::Text("render %ux%u %s, effects %s", in.renderWidth, in.renderHeight, in.mode.c_str(), in.effects.c_str());
    }
    ImGui::Text("vsync %s", std::string(vsyncName(in.present.actual)).c_str());
    if (!in.present.note.empty()) {
      const bool fallback = in.present.actual != in.present.requested;
      ImGui::TextColored(fallback ? ImVec4(1.0f, 0.6f, 0.2f, 1.0f) : ImVec4(0.7f, 0.7f, 0.7f, 1.0f), "  %s%s",
                         fallback ? fmt::format("asked {}: ", vsyncName(in.present.requested)).c_str() : "",
                         in.present.note.c_str());
    }
    if (!compact) ImGui::Text("%s", in.device.c_str());
    if (!in.traceFile.empty()) ImGui::Text("trace %s", in.traceFile.c_str());
    if (!in.notice.empty()) {
      ImGui::TextColored(in.noticeOk ? ImVec4(0.4f, 1.0f, 0.4f, 1.0f) : ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "%s",
                         in.notice.c_str());
    }
    ImGui::TextDisabled(in.watching ? "F1: keys" : "F1: keys   Tab: Mission Control   F12: bug report");
  }
  ImGui::End();
}

void fitNextWindowToDisplay() {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowSizeConstraints(ImVec2(0.0f, 0.0f), ImVec2(std::max(display.x - 16.0f, 64.0f),
                                                                 std::max(display.y - 16.0f, 64.0f)));
}

void Hud::drawKeys(const HudInfo& in, std::span<const Binding> keys) const {
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(size.x - 8, 8), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  // A small window cuts the table: it scrolls then, so it takes the mouse (unlike the status window), which also keeps
  // the mouse from reaching the panel's controls and graph tooltips hidden under it.
  fitNextWindowToDisplay();
  // Nearly opaque: the key map is opened to be read, and it may lie over Mission Control's panel.
  ImGui::SetNextWindowBgAlpha(0.96f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  if (ImGui::Begin(kKeysWindow, nullptr, flags)) {
    // In front of the panel however it was last clicked, without taking the keyboard focus (which would take it from
    // the benchmark dialog's text field).
    ImGui::BringWindowToDisplayFront(ImGui::GetCurrentWindow());
    ImGui::TextUnformatted(in.watching ? "Watching a trace" : "Keys");
    ImGui::Separator();
    if (ImGui::BeginTable("keys", 2)) {
      for (const Binding& b : keys) {
        if (b.key == 0) continue;  // a Mission Control control without a key
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(b.keys);
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(b.what);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace rad::play
