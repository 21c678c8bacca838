// tools/bench/render_with_hooks.h — internal to the bench component, shared by the benchmark and the accuracy sweep:
// one Renderer::render call with the progress display and the stop flag (Ctrl-C) of RunHooks, and the start time.
#pragma once
#include <functional>
#include <string>

#include "bench.h"

namespace rad::bench {

// Renders `frames`, handing every frame to `onFrame`. Returns false when the stop flag ended it early.
Result<bool> renderTimed(frame::Renderer& renderer, const replay::Trace& trace, const frame::FrameSet& frames,
                         const frame::RenderOptions& options, const RunHooks& hooks, const std::string& phase,
                         const std::function<void(const frame::Frame&)>& onFrame);

}  // namespace rad::bench
