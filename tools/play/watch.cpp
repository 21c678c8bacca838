// tools/play/watch.cpp — watching a trace (`play --trace FILE`): play/pause, one tick at a time, seeking by
// keyframes (replay::stateAt: Home/End, Left/Right 1 s, PgUp/PgDn 10 s), speed 1/2x..8x. Every tick stepped is
// checked against the recorded hash; a desync is shown on the HUD and logged, never hidden.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "session.h"

namespace rad::play {

WatchSource::WatchSource(Presenter& presenter, const SessionOptions& options, const std::atomic<bool>* interrupted)
    : PlaySource(presenter, options, interrupted), trace_(*options.watch) {
  if (presenter.window() != nullptr) keyboard_ = std::make_unique<Keyboard>(presenter.window(), watchBindings(), options.hud);
  state_ = sim::makeInitialState(replay::startOptions(trace_.meta));
}

replay::RenderSettings WatchSource::settings() const { return replay::renderSettingsAt(trace_, state_.game.tick); }

Status WatchSource::seek(std::int64_t tick) {
  const auto target = static_cast<std::uint32_t>(std::clamp<std::int64_t>(tick, 0, trace_.meta.ticks));
  auto s = replay::stateAt(trace_, target);
  if (!s) return s.error();
  state_ = std::move(*s);
  jumpPending_ = true;
  restartSpeedWindow();  // the speed reached is measured anew from the new place
  return success();
}

void WatchSource::restartSpeedWindow() {
  windowStart_ = std::chrono::steady_clock::now();
  windowTicks_ = 0;
  achieved_ = 0.0;
}

void WatchSource::measureSpeed(std::uint32_t stepped) {
  if (paused_) return restartSpeedWindow();
  const auto now = std::chrono::steady_clock::now();
  windowTicks_ += stepped;
  const double seconds = std::chrono::duration<double>(now - windowStart_).count();
  if (seconds < 1.0) return;
  achieved_ = windowTicks_ / seconds / sim::kTicksPerSecond;
  windowStart_ = now;
  windowTicks_ = 0;
}

Result<frame::Advance> WatchSource::advance(const frame::TickHook& onTick) {
  if (jumpPending_) {
    jumpPending_ = false;
    return frame::Advance::Jump;
  }
  std::vector<Command> presses;
  if (!poll(presses) || restart_) return frame::Advance::End;
  if (atQuitTick()) return frame::Advance::End;
  std::uint32_t single = 0;
  const std::int64_t now = state_.game.tick;
  for (const Command& c : presses) {
    Status s = success();
    switch (c.action) {
      case Action::StepOne: paused_ = true; ++single; break;
      case Action::Back1s: s = seek(now - sim::kTicksPerSecond); break;
      case Action::Forward1s: s = seek(now + sim::kTicksPerSecond); break;
      case Action::Back10s: s = seek(now - 10 * sim::kTicksPerSecond); break;
      case Action::Forward10s: s = seek(now + 10 * sim::kTicksPerSecond); break;
      case Action::First: s = seek(0); break;
      case Action::Last: s = seek(trace_.meta.ticks); break;
      case Action::Slower: speed_ = std::max(0.5, speed_ / 2.0); restartSpeedWindow(); break;
      case Action::Faster: speed_ = std::min(8.0, speed_ * 2.0); restartSpeedWindow(); break;
      default: break;
    }
    if (!s) return s.error();
  }
  if (jumpPending_) {
    jumpPending_ = false;
    return frame::Advance::Jump;
  }
  std::uint32_t n = paused_ ? single : ticksDue(sim::kTicksPerSecond * speed_);
  n = std::min(n, trace_.meta.ticks - state_.game.tick);
  n = limitTicks(n);
  measureSpeed(paused_ ? 0 : n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t tick = state_.game.tick;
    const sim::TickReport report = sim::step(state_, trace_.inputs[tick]);
    if (auto s = onTick(state_, report); !s) return s.error();
    if (!desync_ && sim::hashState(state_).whole != trace_.hashes[tick].whole) {
      desync_ = tick + 1;
      std::fprintf(stderr, "radiance: play: DESYNC at tick %u: the replay's state differs from the recorded hash\n",
                   tick + 1);
    }
  }
  // At the end of the trace the clock stops (the window stays until Q).
  if (state_.game.tick == trace_.meta.ticks && !quitAt_) paused_ = true;
  if (state_.game.tick == trace_.meta.ticks && quitAt_ && *quitAt_ > trace_.meta.ticks) quitAt_ = trace_.meta.ticks;
  return frame::Advance::Continue;
}

}  // namespace rad::play
