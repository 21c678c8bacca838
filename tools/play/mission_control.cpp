// tools/play/mission_control.cpp — the Mission Control panel, the benchmark's dialog, progress and results views,
// the --ui-layout dump and the panel's config file (mission_control.h).
#include "mission_control.h"

#include <fmt/format.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include <unistd.h>

#include "base/limits.h"
#include "base/text.h"
#include "tools/cli.h"

namespace rad::play {

// ---- The benchmark's settings ------------------------------------------------------------------------------------

namespace {
std::string effectsOf(const BenchChoice& c) { return std::string(frame::effectsName(frame::savingsFor(c.effectsAll))); }
}  // namespace

Result<bench::Settings> benchSettings(const BenchChoice& c) {
  const bool custom = c.preset == "custom";
  auto s = bench::presetSettings(custom ? "default" : c.preset);
  if (!s) return s.error();
  s->runs = c.multi ? 4 : 1;
  s->accuracy = frame::Accuracy::Fast;  // as `radiance bench` on the GPU
  s->savings = frame::kNoSavings;
  if (custom) {
    auto size = frame::parseSize(c.size);
    if (!size) return size.error();
    s->width = size->width;
    s->height = size->height;
    s->debris = static_cast<std::uint32_t>(std::max(0, c.debris));
    s->steps = static_cast<std::uint32_t>(std::max(0, c.steps));
    s->frameStep = static_cast<std::uint32_t>(std::max(0, c.frameStep));
    s->savings = frame::savingsFor(c.effectsAll);
  }
  if (auto st = bench::checkSettings(*s); !st) return st.error();
  return s;
}

std::string benchCommandLine(const BenchChoice& c) {
  const bool custom = c.preset == "custom";
  std::string line = fmt::format("radiance bench --preset {}", custom ? "default" : c.preset);
  if (custom) {
    line += fmt::format(" --size {} --debris {} --steps {} --frame-step {} --effects {}", c.size, c.debris, c.steps,
                        c.frameStep, effectsOf(c));
  }
  line += fmt::format(" --runs {}", c.multi ? 4 : 1);
  return line;
}

// ---- Config --------------------------------------------------------------------------------------------------------

std::string defaultConfigPath() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  std::string dir;
  if (xdg != nullptr && xdg[0] == '/') {
    dir = xdg;
  } else if (const char* home = std::getenv("HOME"); home != nullptr && home[0] != '\0') {
    dir = std::string(home) + "/.config";
  } else {
    return "";
  }
  return dir + "/radiance/mission_control.json";
}

namespace {

// nlohmann's messages start with their own id ("[json.exception.parse_error.101] parse error at line 1, ..."): the
// user is told the rest.
std::string whyDamaged(const std::exception& e) {
  const std::string what = e.what();
  const std::size_t end = what.find("] ");
  return what.starts_with("[json.exception.") && end != std::string::npos ? what.substr(end + 2) : what;
}

// `what` of the config at `path` is damaged: the defaults stand in for it, and the file is kept when the state is saved.
void warnDamaged(const std::string& what, const std::string& path, const std::exception& e, const char* defaults) {
  std::fprintf(stderr, "radiance: play: warning: ignoring the damaged %s %s (%s); using %s; it will be kept as "
               "%s.damaged when this session saves its settings\n", what.c_str(), path.c_str(), whyDamaged(e).c_str(),
               defaults, path.c_str());
}

}  // namespace

McConfig readConfig(const std::string& path) {
  McConfig c;
  if (path.empty() || !std::filesystem::exists(path)) return c;
  nlohmann::json j;
  try {
    std::ifstream in(path);
    j = nlohmann::json::parse(std::string{std::istreambuf_iterator<char>(in), {}});
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
  } catch (const std::exception& e) {
    warnDamaged("Mission Control config", path, e, "the defaults");
    c.damaged = true;
    return c;
  }
  // Each part on its own: a bad value costs its part (the defaults there), not the window or the other settings.
  McConfig r;
  const auto part = [&](const char* name, const std::function<void()>& read) {
    try {
      read();
    } catch (const std::exception& e) {
      warnDamaged(fmt::format("'{}' of the Mission Control config", name), path, e, "its defaults");
      r.damaged = true;
    }
  };
  part("panel", [&] { r.panel = j.value("panel", true); });
  part("window", [&] {
    if (!j.contains("window")) return;
    const auto w = j.at("window").get<std::vector<std::uint32_t>>();
    if (w.size() != 2 || w[0] < 64 || w[1] < 36 || w[0] > 16384 || w[1] > 16384) {
      throw std::runtime_error("not two sides from 64x36 to 16384x16384");
    }
    r.windowWidth = w[0];
    r.windowHeight = w[1];
  });
  part("vsync", [&] {
    if (!j.contains("vsync")) return;
    auto v = parseVsync(j.at("vsync").get<std::string>());
    if (!v) throw std::runtime_error(v.error().message);
    r.vsync = *v;
  });
  part("bench", [&] {
    if (!j.contains("bench")) return;
    const nlohmann::json& b = j.at("bench");
    BenchChoice bench;
    bench.preset = lowercase(b.value("preset", bench.preset));  // a hand-edited "Extreme" picks its button
    bench.size = b.value("size", bench.size);
    bench.debris = b.value("debris", bench.debris);
    bench.steps = b.value("steps", bench.steps);
    bench.frameStep = b.value("frame_step", bench.frameStep);
    const std::string effects = lowercase(b.value("effects", std::string(frame::effectsName(frame::kNoSavings))));
    const std::vector<std::string> names = frame::effectsNames();
    if (std::find(names.begin(), names.end(), effects) == names.end()) throw std::runtime_error("effects " + effects);
    bench.effectsAll = frame::savingsOf(effects) == frame::kNoSavings;
    auto v = parseVsync(b.value("vsync", std::string("off")));
    if (!v) throw std::runtime_error(v.error().message);
    bench.vsync = *v;
    bench.multi = b.value("runs", 1) == 4;
    if (auto s = benchSettings(bench); !s) throw std::runtime_error(s.error().message);
    r.bench = bench;
  });
  return r;
}

Status writeConfig(const std::string& path, const McConfig& c) {
  if (path.empty()) return success();
  nlohmann::json j;
  j["format"] = "radiance-mission-control-1";
  j["panel"] = c.panel;
  if (c.windowWidth && c.windowHeight) j["window"] = {*c.windowWidth, *c.windowHeight};
  if (c.vsync) j["vsync"] = std::string(vsyncName(*c.vsync));
  j["bench"] = {{"preset", c.bench.preset}, {"size", c.bench.size},      {"debris", c.bench.debris},
                {"steps", c.bench.steps}, {"frame_step", c.bench.frameStep},   {"effects", effectsOf(c.bench)},
                {"vsync", std::string(vsyncName(c.bench.vsync))}, {"runs", c.bench.multi ? 4 : 1}};
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (c.damaged && std::filesystem::exists(path, ec)) {
    const std::string aside = path + ".damaged";
    std::filesystem::rename(path, aside, ec);
    if (ec) return environmentError(fmt::format("the damaged Mission Control config {} could not be kept as {} ({}); "
                                                "it was left as it is and the settings were not saved", path, aside,
                                                ec.message()));
    std::fprintf(stderr, "radiance: play: the damaged Mission Control config is kept as %s\n", aside.c_str());
  }
  return cli::writeTextFile(path, j.dump(2) + "\n");
}

// ---- The panel -----------------------------------------------------------------------------------------------------

MissionControl::MissionControl(bool panel, std::string layoutPath, const BenchChoice& bench)
    : panel_(panel), layoutPath_(std::move(layoutPath)), choice_(bench) {
  std::snprintf(sizeText_, sizeof sizeText_, "%s", choice_.size.c_str());
}

void MissionControl::handle(const Command& c) {
  switch (c.action) {
    case Action::TogglePanel: panel_ = !panel_; break;
    case Action::OpenBenchDialog:
      dialog_ = true;
      panel_ = true;
      break;
    case Action::CloseBenchDialog:
    case Action::StartBenchmark: dialog_ = false; break;
    case Action::CloseResults: outcome_.reset(); break;
    case Action::OpenReport: {
      if (!outcome_ || outcome_->reportPath.empty()) break;
      bool found = false;
      if (const char* path = std::getenv("PATH")) {
        std::string p = path;
        for (std::size_t a = 0; a <= p.size();) {
          const std::size_t b = std::min(p.find(':', a), p.size());
          if (b > a && ::access((p.substr(a, b - a) + "/xdg-open").c_str(), X_OK) == 0) found = true;
          a = b + 1;
        }
      }
      if (!found) {
        outcome_->openMessage = fmt::format("xdg-open is not installed: open {} in a browser", outcome_->reportPath);
      } else {
        // In the background, so that the game does not wait for a browser: whether one appears is not known here, so
        // the message says what was done and where the file is.
        const std::string cmd = fmt::format("xdg-open {} >/dev/null 2>&1 &", shellQuoted(outcome_->reportPath));
        const int rc = std::system(cmd.c_str());
        outcome_->openMessage = rc == 0 ? fmt::format("asked xdg-open to show it; if no browser appears, open {} by hand",
                                                      outcome_->reportPath)
                                        : fmt::format("xdg-open could not be started ({}): open {} in a browser", rc,
                                                      outcome_->reportPath);
      }
      std::fprintf(stderr, "radiance: play: open report: %s\n", outcome_->openMessage.c_str());
      break;
    }
    default: break;
  }
}

void MissionControl::record(const char* label) {
  const ImVec2 a = ImGui::GetItemRectMin();
  const ImVec2 s = ImGui::GetItemRectSize();
  layout_[label] = {static_cast<int>(a.x), static_cast<int>(a.y), static_cast<int>(s.x), static_cast<int>(s.y)};
}

void MissionControl::recordWindow(const char* label, const std::optional<std::array<int, 4>>& rect) {
  if (rect) {
    layout_[label] = *rect;
  } else {
    layout_.erase(label);
  }
}

bool MissionControl::button(const char* control, const std::function<void(const Command&)>& post, bool selected) {
  const Binding* b = bindingForControl(liveBindings(), control);
  if (b == nullptr) b = bindingForControl(benchBindings(), control);
  if (selected) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
  const bool clicked = ImGui::Button(control);
  if (selected) ImGui::PopStyleColor();
  record(control);
  if (b != nullptr && ImGui::IsItemHovered() && b->keys[0] != '\0') ImGui::SetTooltip("%s  (key %s)", b->what, b->keys);
  if (b != nullptr && ImGui::IsItemHovered() && b->keys[0] == '\0') ImGui::SetTooltip("%s", b->what);
  if (b == nullptr) return clicked;
  // A held row is down while the mouse holds it; every other row acts on the click.
  if (b->kind == Kind::HeldButton ? ImGui::IsItemActive() : clicked) post(commandFor(*b));
  return clicked;
}

namespace {
void sameLine() { ImGui::SameLine(); }
constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                                         ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoCollapse;
}  // namespace

void MissionControl::drawLive(const PanelInfo& in, const std::function<void(const Command&)>& post) {
  layout_.clear();
  if (outcome_) drawOutcome(post);
  if (dialog_) drawDialog(post);
  if (!panel_) return;
  const HudInfo& h = in.hud;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x - 8, 8), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  fitNextWindowToDisplay();
  ImGui::SetNextWindowBgAlpha(0.85f);
  if (ImGui::Begin("Mission Control", nullptr, kPanelFlags)) {
    button("Launch Benchmark", post);
    sameLine();
    button("Save bug report", post);
    sameLine();
    ImGui::TextDisabled("Tab hides this panel; F1 lists the keys");
    ImGui::Separator();
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("Resolution");
    sameLine();
    const char* sizes[] = {"480p", "720p", "1080p", "2.5K", "4K"};
    for (int i = 0; i < 5; ++i) {
      const bool sel = !in.native && h.renderWidth == kSizeChoices[i][0] && h.renderHeight == kSizeChoices[i][1];
      button(sizes[i], post, sel);
      sameLine();
    }
    button("native", post, in.native);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("Debris    ");
    sameLine();
    button("no debris", post, !h.debrisOn);
    const int presets[] = {80, 320, 640};
    const char* labels[] = {"80 debris", "320 debris", "640 debris"};
    for (int i = 0; i < 3; ++i) {
      sameLine();
      // A preset lands on the cap lattice's nearest value (320 -> 304 from the start cap 80): shown as chosen within a
      // step of it.
      const int off = std::abs(static_cast<int>(h.debrisCap) - presets[i]);
      button(labels[i], post, h.debrisOn && off < static_cast<int>(sim::kDebrisCapStep));
    }
    ImGui::AlignTextToFramePadding();
    ImGui::Text("  cap %u%s", h.debrisCap, h.debrisOn ? "" : " (off)");
    sameLine();
    button("cap -32", post);
    sameLine();
    button("cap +32", post);
    sameLine();
    button("debris on/off", post);
    sameLine();
    button("clear debris", post);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("VSync     ");
    const Vsync asked = h.present.requested;
    sameLine();
    button("VSync off", post, asked == Vsync::Off);
    sameLine();
    button("VSync on", post, asked == Vsync::On);
    sameLine();
    button("Triple buffer", post, asked == Vsync::Triple);
    sameLine();
    button("cycle VSync", post);
    ImGui::Text("  in use: %s%s%s", std::string(vsyncName(h.present.actual)).c_str(), h.present.note.empty() ? "" : " - ",
                h.present.note.c_str());
    {
      bool autoplay = h.autoplay;
      if (ImGui::Checkbox("autoplay", &autoplay)) post(commandFor(*bindingForControl(liveBindings(), "autoplay")));
      record("autoplay");
    }
    sameLine();
    ImGui::TextUnformatted("  mode");
    sameLine();
    button("fast", post, in.accuracy == frame::Accuracy::Fast);
    sameLine();
    button("strict", post, in.accuracy == frame::Accuracy::Strict);
    sameLine();
    button("effects needed", post, !in.effectsAll);
    sameLine();
    button("effects all", post, in.effectsAll);
    const auto slider = [&](const char* control, const char* minus, const char* plus, float value, float lo, float hi,
                            bool integer) {
      ImGui::SetNextItemWidth(200);
      float v = value;
      int iv = static_cast<int>(value);
      if (integer) {
        ImGui::SliderInt(control, &iv, static_cast<int>(lo), static_cast<int>(hi));
        v = static_cast<float>(iv);
      } else {
        ImGui::SliderFloat(control, &v, lo, hi, "%.1f");
      }
      record(control);
      layout_[control][2] = 200;  // the slider's frame, not its label
      // The value is taken when the slider is let go (one render event per change, at that tick).
      if (ImGui::IsItemActive()) pending_[control] = v;
      if (ImGui::IsItemDeactivatedAfterEdit()) {
        Command c = commandFor(*bindingForControl(liveBindings(), control));
        c.value = pending_[control];
        post(c);
      }
      sameLine();
      button(minus, post);
      sameLine();
      button(plus, post);
    };
    slider("brightness", "brightness -", "brightness +", h.settings.brightness, 0.0f, 10.0f, false);
    slider("ball glow", "glow -", "glow +", h.settings.glow, 0.0f, 10.0f, false);
    slider("ray steps", "steps -", "steps +", static_cast<float>(h.settings.steps), 1.0f, 1024.0f, true);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("Level");
    for (int l = 0; l < 6; ++l) {
      sameLine();
      const std::string label = fmt::format("level {}", l + 1);
      button(bindingForControl(liveBindings(), label)->control, post, h.level == static_cast<std::uint32_t>(l));
    }
    sameLine();
    button("reset", post);
    sameLine();
    button("next level", post);
    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("Balls");
    for (const char* c : {"launch", "+1", "x2", "RGB", "paddle left", "paddle right"}) {
      sameLine();
      button(c, post);
    }
    button("pause", post, h.paused);
    sameLine();
    button("key map", post);
    sameLine();
    button("hide panel", post);
    sameLine();
    button("quit", post);
    ImGui::Separator();
    ImGui::Text("%.1f FPS   GPU %.2f ms   bricks %u  balls %u  debris %u", in.fps, in.gpuMs, h.bricks, h.balls, h.debris);
    // What the HUD's status window says and the panel does not elsewhere (the panel hides that window).
    ImGui::Text("tick %u (%.1f s)   level %u%s", h.tick, h.tick / 60.0, h.level + 1, h.paused ? "   PAUSED" : "");
    sameLine();
    // The trace's file name only: a long path would widen the panel (the HUD, with the panel hidden, shows it whole).
    const std::string traceName = std::filesystem::path(h.traceFile).filename().string();
    ImGui::TextDisabled("  %s%s%s", h.device.c_str(), traceName.empty() ? "" : "   trace ", traceName.c_str());
    const auto graph = [](const char* id, const std::vector<float>& v, const char* what) {
      float top = 1.0f;
      for (float x : v) top = std::max(top, x * 1.2f);
      ImGui::PlotLines(id, v.data(), static_cast<int>(v.size()), 0, fmt::format("{} (top {:.0f})", what, top).c_str(),
                       0.0f, top, ImVec2(240, 40));
    };
    graph("##fps", in.fpsGraph, "FPS, last 10 s");
    sameLine();
    graph("##gpu", in.gpuGraph, "GPU ms, last 10 s");
    bench::Sample s;
    s.fps = in.fps;
    s.bricks = h.bricks;
    s.balls = h.balls;
    s.debris = h.debris;
    const double score = bench::sampleScore(s, h.renderWidth, h.renderHeight);
    ImGui::Text("this moment would score %.0f", score);
    ImGui::TextDisabled("sqrt(%ux%u) x %.1f FPS x (1+%u/320) x (1+(%u-1)/4) x (1+%u/80) / 64", h.renderWidth,
                        h.renderHeight, in.fps, h.debris, h.balls, h.bricks);
    drawReportNotice();
  }
  ImGui::End();
}

void MissionControl::drawReportNotice() {
  // A region of fixed height at the bottom, its text wrapped at the panel's width: the notice neither widens the panel
  // (anchored at its right edge, every control would move left under the mouse) nor lengthens it a frame late (an
  // auto-sized window takes its size from the frame before, and at 480p on a software device a frame stays for
  // seconds). A path too long for its lines is cut here; the HUD (with the panel hidden) and stdout show it whole.
  ImGui::Separator();
  const ImVec4 color = !report_ ? ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled)
                       : report_->ok ? ImVec4(0.4f, 1.0f, 0.4f, 1.0f)
                                     : ImVec4(1.0f, 0.4f, 0.3f, 1.0f);
  ImGui::BeginChild("##bug report notice", ImVec2(0.0f, ImGui::GetTextLineHeightWithSpacing() * 3.0f), false,
                    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PushStyleColor(ImGuiCol_Text, color);
  if (report_) {
    ImGui::TextWrapped("%s", report_->text.c_str());
  } else {
    const unsigned seconds = (limits::kWindowReportFrames - 1) * limits::kWindowReportSpacingTicks / limits::kTicksPerSecond;
    ImGui::TextWrapped("Save bug report (F12): this tick and the last %u s as one .rreport file", seconds);
  }
  ImGui::PopStyleColor();
  ImGui::TextDisabled(report_ && report_->ok ? "check it on any machine with `radiance report check` on that file"
                                             : "that `radiance report check` reproduces on any machine");
  ImGui::EndChild();
  // Not a control: in --ui-layout once a report was tried, so that a test knows the panel has shown its notice.
  if (report_) record("bug report notice");
}

void MissionControl::drawDialog(const std::function<void(const Command&)>& post) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(8, display.y - 8), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  fitNextWindowToDisplay();
  if (!ImGui::Begin("Launch Benchmark##dialog", nullptr, kPanelFlags)) {
    ImGui::End();
    return;
  }
  // `shown` is what the user reads; `control` the name --ui-layout gives it (unique in the dialog, where several
  // rows offer "all" or "off"). ImGui shows the part before "##" and identifies the button by the whole.
  const auto radio = [&](const std::string& shown, bool active, const std::string& control = {}) {
    const std::string& name = control.empty() ? shown : control;
    const bool clicked = ImGui::RadioButton(control.empty() ? shown.c_str() : (shown + "##" + control).c_str(), active);
    record(name.c_str());
    return clicked;
  };
  ImGui::TextUnformatted("Quick presets");
  struct P { const char* label; const char* name; const char* what; };
  const P presets[] = {{"Default", "default", "480p, 80 debris"}, {"RTX 5090", "rtx5090", "720p, 80 debris"},
                       {"Extreme", "extreme", "1080p, 640 debris, every 6th tick"}, {"custom", "custom", ""}};
  for (const P& p : presets) {
    if (radio(p.label, choice_.preset == p.name)) choice_.preset = p.name;
    if (p.what[0] != '\0') {
      sameLine();
      ImGui::TextDisabled("%s", p.what);
    }
  }
  if (choice_.preset == "custom") {
    ImGui::Separator();
    ImGui::TextUnformatted("Resolution");
    for (const char* s : {"480p", "720p", "1080p", "2.5k", "4k"}) {
      sameLine();
      if (radio(s, choice_.size == s, fmt::format("dialog {}", s))) {
        choice_.size = s;
        std::snprintf(sizeText_, sizeof sizeText_, "%s", s);
      }
    }
    ImGui::SetNextItemWidth(120);
    if (ImGui::InputText("custom size (WxH)", sizeText_, sizeof sizeText_, ImGuiInputTextFlags_AutoSelectAll)) {
      choice_.size = sizeText_;
    }
    record("custom size (WxH)");
    layout_["custom size (WxH)"][2] = 120;  // the field, not its label
    ImGui::TextUnformatted("Debris");
    for (int d : {0, 80, 320, 640}) {
      sameLine();
      if (radio(std::to_string(d), choice_.debris == d, fmt::format("dialog debris {}", d))) choice_.debris = d;
    }
    ImGui::SetNextItemWidth(200);
    ImGui::SliderInt("steps##dialog", &choice_.steps, 1, 1024);
    record("dialog steps");
    ImGui::TextUnformatted("Render");
    for (int k : {1, 2, 3, 6}) {
      sameLine();
      if (radio(fmt::format("frame step {}", k), choice_.frameStep == k)) choice_.frameStep = k;
    }
    if (radio("effects all", choice_.effectsAll, "dialog effects all")) choice_.effectsAll = true;
    sameLine();
    if (radio("effects needed", !choice_.effectsAll, "dialog effects needed")) choice_.effectsAll = false;
  }
  ImGui::Separator();
  ImGui::TextUnformatted("VSync while it runs");
  for (Vsync v : {Vsync::Off, Vsync::On, Vsync::Triple}) {
    sameLine();
    if (radio(std::string(vsyncName(v)), choice_.vsync == v, fmt::format("dialog VSync {}", vsyncName(v)))) {
      choice_.vsync = v;
    }
  }
  if (radio("single run (40 s)", !choice_.multi)) choice_.multi = false;
  sameLine();
  if (radio("multi-run (4 x 40 s)", choice_.multi)) choice_.multi = true;
  auto settings = benchSettings(choice_);
  if (settings) {
    ImGui::Text("%ux%u, %u debris, %u steps, effects %s, %u run%s", settings->width, settings->height, settings->debris,
                settings->steps, std::string(frame::effectsName(settings->savings)).c_str(), settings->runs,
                settings->runs == 1 ? "" : "s");
    ImGui::TextDisabled("= %s", benchCommandLine(choice_).c_str());
    button("Start", post);
  } else {
    ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "%s", settings.error().message.c_str());
  }
  sameLine();
  button("Close dialog", post);
  ImGui::End();
}

void MissionControl::drawBenchmark(const BenchProgress& p, const std::function<void(const Command&)>& post) {
  layout_.clear();
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  fitNextWindowToDisplay();
  ImGui::SetNextWindowBgAlpha(0.9f);
  if (ImGui::Begin("Benchmark running", nullptr, kPanelFlags)) {
    const bench::Progress& g = p.progress;
    ImGui::Text("%s   (%ux%u, %u run%s)", g.phase.empty() ? "starting" : g.phase.c_str(), p.width, p.height, p.runs,
                p.runs == 1 ? "" : "s");
    const float share = g.frames ? static_cast<float>(g.frame) / static_cast<float>(g.frames) : 0.0f;
    ImGui::ProgressBar(share, ImVec2(360, 0));
    const std::uint32_t left = g.frames > g.frame ? g.frames - g.frame : 0;
    const double traceLeft = left * p.frameStep / 60.0;
    ImGui::Text("%.1f s of trace left in this phase (about %.0f s at %.1f FPS)", traceLeft,
                g.fpsSoFar > 0 ? left / g.fpsSoFar : 0.0, g.fpsSoFar);
    if (p.sample) {
      ImGui::Text("last sample: %.1f FPS, %s, %s, %u debris: scores %.0f", p.sample->fps,
                  counted(p.sample->bricks, "brick").c_str(), counted(p.sample->balls, "ball").c_str(), p.sample->debris,
                  bench::sampleScore(*p.sample, p.width, p.height));
    } else {
      ImGui::TextDisabled("no sample yet (warm-up)");
    }
    ImGui::TextDisabled("measured frames are not read back or shown (as in `radiance bench`)");
    // Every other key (F12 included) waits for the end: said, so that a key that does nothing is not a mystery; the
    // two that work are the buttons below.
    ImGui::TextDisabled("the other keys work again when it ends");
    if (p.cancelling) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.2f, 1.0f), "cancelling after this frame...");
    button("Cancel (Esc)", post);
    ImGui::SameLine();
    button("Cancel and quit (Q)", post);
  }
  ImGui::End();
}

void MissionControl::drawOutcome(const std::function<void(const Command&)>& post) {
  const BenchOutcome& o = *outcome_;
  const bench::BenchResult& r = o.result;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(8, display.y - 8), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  fitNextWindowToDisplay();
  ImGui::SetNextWindowBgAlpha(0.9f);
  if (ImGui::Begin("Benchmark result", nullptr, kPanelFlags)) {
    if (!o.error.empty()) {
      ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "the benchmark failed: %s", o.error.c_str());
    } else {
      const bench::Settings& s = r.settings;
      ImGui::Text("SCORE %.0f%s", r.scored.overall.score, r.complete ? "" : "  (INCOMPLETE: cancelled)");
      ImGui::Text("preset %s: %ux%u, %u debris, %u steps, %s, effects %s, %.1f s", bench::presetLabel(s).c_str(), s.width, s.height,
                  s.debris, s.steps, std::string(frame::accuracyName(s.accuracy)).c_str(),
                  std::string(frame::effectsName(s.savings)).c_str(), r.wallSeconds);
      if (ImGui::BeginTable("runs", 7, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
        for (const char* h : {"run", "samples", "score", "avg FPS", "median", "1% low", "outliers"}) {
          ImGui::TableSetupColumn(h);
        }
        ImGui::TableHeadersRow();
        const auto row = [](const bench::Stats& st, const std::string& label) {
          ImGui::TableNextRow();
          ImGui::TableSetColumnIndex(0);
          ImGui::TextUnformatted(label.c_str());
          ImGui::TableSetColumnIndex(1);
          ImGui::Text("%zu", st.samples);
          ImGui::TableSetColumnIndex(2);
          ImGui::Text("%.0f", st.score);
          ImGui::TableSetColumnIndex(3);
          ImGui::Text("%.2f", st.avgFps);
          ImGui::TableSetColumnIndex(4);
          ImGui::Text("%.2f", st.medianFps);
          ImGui::TableSetColumnIndex(5);
          ImGui::Text("%.2f", st.low1Fps);
          ImGui::TableSetColumnIndex(6);
          ImGui::Text("%zu", st.outliers);
        };
        for (const bench::Stats& st : r.scored.runs) {
          const std::string trace = st.run >= 1 && st.run <= r.traces.size() ? r.traces[st.run - 1].name : "";
          row(st, fmt::format("{} {}", st.run, trace));
        }
        row(r.scored.overall, "overall");
        ImGui::EndTable();
      }
      if (r.verifications.empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.2f, 1.0f), "not verified: no verification frame ran");
      } else if (r.verified()) {
        ImGui::TextColored(ImVec4(0.4f, 1.0f, 0.4f, 1.0f), "verified: %zu strict frames bit-identical to the CPU reference",
                           r.verifications.size());
      } else {
        for (const bench::Verification& v : r.verifications) {
          if (!v.identical()) {
            ImGui::TextColored(ImVec4(1.0f, 0.3f, 0.3f, 1.0f), "run %u tick %u DIFFERS from the CPU reference", v.run,
                               v.tick);
          }
        }
      }
      if (!o.vsyncNote.empty()) ImGui::TextDisabled("%s", o.vsyncNote.c_str());
      ImGui::Text("report: %s", o.reportPath.c_str());
      button("Open report", post);
      if (!o.openMessage.empty()) {  // wrapped: it names the report's path, which may be long
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        ImGui::TextWrapped("%s", o.openMessage.c_str());
        ImGui::PopStyleColor();
      }
      ImGui::TextDisabled("= %s", o.command.c_str());
    }
    button("Close results", post);
  }
  ImGui::End();
}

void MissionControl::endFrame() {
  if (layoutPath_.empty() || layout_ == written_) return;
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [label, r] : layout_) j[label] = {r[0], r[1], r[2], r[3]};
  if (auto s = cli::writeTextFile(layoutPath_, j.dump(1) + "\n"); !s) {
    std::fprintf(stderr, "radiance: play: --ui-layout: %s\n", s.error().message.c_str());
  }
  written_ = layout_;
}

}  // namespace rad::play
