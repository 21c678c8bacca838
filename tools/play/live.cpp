// tools/play/live.cpp — the live game as a frame source: per tick, the keyboard's held keys and queued presses
// (one press of a button per tick) plus the --script's input become exactly the button masks `record` writes; the
// sim steps; the GPU sees every tick through onTick. Render-setting keys become timed events at the current tick.
#include <algorithm>

#include "session.h"

namespace rad::play {

LiveSource::LiveSource(Presenter& presenter, const SessionOptions& options, const std::atomic<bool>* interrupted)
    : PlaySource(presenter, options, interrupted) {
  state_ = sim::makeInitialState(options.start);
  if (options.debrisOff) pressed_.push_back(sim::kToggleDebris);
  if (presenter.window() != nullptr) keyboard_ = std::make_unique<Keyboard>(presenter.window(), liveBindings(), options.hud);
}

void LiveSource::changeSetting(replay::RenderSetting setting, float value, std::uint32_t tick) {
  setSetting(settings_, setting, value);
  const replay::RenderEvent e{tick, setting, value};
  // Ordered by tick (stable), as the trace requires.
  auto at = std::upper_bound(events_.begin(), events_.end(), e,
                             [](const replay::RenderEvent& x, const replay::RenderEvent& y) { return x.tick < y.tick; });
  events_.insert(at, e);
}

Result<frame::Advance> LiveSource::advance(const frame::TickHook& onTick) {
  if (jumpPending_) {
    jumpPending_ = false;
    return frame::Advance::Jump;
  }
  std::vector<Command> commands;
  if (!poll(commands) || atQuitTick()) return frame::Advance::End;
  // A restart (a new size, a benchmark, a bug report) ends this render only after the other commands of the same
  // poll are taken: their presses wait in pressed_ and their setting changes land at this tick, as without one.
  takeCommands(commands);
  if (restart_) return frame::Advance::End;
  if (auto s = stepTicks(onTick); !s) return s.error();
  return frame::Advance::Continue;
}

void LiveSource::takeCommands(const std::vector<Command>& commands) {
  const std::span<const Binding> table = liveBindings();
  for (const Command& c : commands) {
    const Binding* b = bindingFor(table, c.action);
    if (b == nullptr) continue;
    if (b->kind == Kind::HeldButton) panelHeld_ = static_cast<std::uint16_t>(panelHeld_ | b->button);
    if (b->kind == Kind::PressButton) pressed_.push_back(b->button);
    if (b->kind == Kind::Setting) {
      const float now = settingValue(settings_, b->setting);
      // A key steps the setting; a slider sets it (clamped and rounded as a key would).
      const bool slider = c.action == Action::SetBrightness || c.action == Action::SetGlow || c.action == Action::SetSteps;
      const float next = slider ? stepSetting(b->setting, c.value, 0.0f) : stepSetting(b->setting, now, b->delta);
      if (next != now) changeSetting(b->setting, next, state_.game.tick);
    }
    if (c.action == Action::SetLevel) {
      // The sim has no "load level N" button: as many next-level presses as it takes (one per tick).
      const auto target = static_cast<std::uint32_t>(std::clamp(static_cast<int>(c.value), 0, sim::kLevelCount - 1));
      for (std::uint32_t l = state_.game.level; l != target; l = (l + 1) % sim::kLevelCount) pressed_.push_back(sim::kNextLevel);
    }
    if (c.action == Action::DebrisPreset) {
      const auto target = static_cast<std::uint32_t>(std::max(0.0f, c.value));
      const bool on = state_.game.debrisEnabled != 0;
      if ((target == 0) == on) pressed_.push_back(sim::kToggleDebris);
      // The cap moves only by the sim's cap buttons (+-32, clamped to 8..8192), which is all a trace records: step
      // while it gets closer, so the cap lands on the value of its lattice nearest the preset (from the default start
      // cap 80: 80 exactly, 320 -> 304, 640 -> 624). The benchmark dialog's debris is exact (the canonical traces are
      // re-simulated with it).
      std::uint32_t cap = state_.game.debrisCap;
      for (int i = 0; target != 0 && i < 512; ++i) {
        const std::uint32_t up = std::min(cap + sim::kDebrisCapStep, sim::kMaxDebrisCap);
        const std::uint32_t down = std::max(cap > sim::kDebrisCapStep ? cap - sim::kDebrisCapStep : 0u, sim::kMinDebrisCap);
        const auto dist = [&](std::uint32_t v) { return v > target ? v - target : target - v; };
        if (dist(up) < dist(cap)) {
          cap = up;
          pressed_.push_back(sim::kDebrisCapUp);
        } else if (dist(down) < dist(cap)) {
          cap = down;
          pressed_.push_back(sim::kDebrisCapDown);
        } else {
          break;
        }
      }
    }
  }
}

Status LiveSource::stepTicks(const frame::TickHook& onTick) {
  const std::uint32_t n = limitTicks(ticksDue(sim::kTicksPerSecond));
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t tick = state_.game.tick;
    sim::Input in;
    if (options_.script && tick < options_.script->inputs.size()) in = options_.script->inputs[tick];
    if (keyboard_) {
      if (keyboard_->heldForTick(Action::Left)) in.buttons |= sim::kLeft;
      if (keyboard_->heldForTick(Action::Right)) in.buttons |= sim::kRight;
    }
    in.buttons |= panelHeld_;
    // Queued presses: each button at most once per tick; a repeat waits for the next tick.
    std::uint16_t taken = 0;
    for (auto it = pressed_.begin(); it != pressed_.end();) {
      if ((taken & *it) == 0) {
        taken |= *it;
        it = pressed_.erase(it);
      } else {
        ++it;
      }
    }
    in.buttons |= taken;
    inputs_.push_back(in);
    panelHeld_ = 0;
    const sim::TickReport report = sim::step(state_, in);
    if (auto s = onTick(state_, report); !s) return s;
    // Script render events take effect from their tick on.
    if (options_.script) {
      const auto& ev = options_.script->events;
      while (nextScriptEvent_ < ev.size() && ev[nextScriptEvent_].tick <= state_.game.tick) {
        changeSetting(ev[nextScriptEvent_].setting, ev[nextScriptEvent_].value, ev[nextScriptEvent_].tick);
        ++nextScriptEvent_;
      }
    }
  }
  return success();
}

}  // namespace rad::play
