// tools/play/play.h — `radiance play`: the game in a window. Public interface of `radiance_play`.
//
// The live game renders through the same Vulkan compute path as `render` and `bench` (render_gpu's
// frame::Renderer, fed by a live frame source), presents through one of three presenters (a GLFW window, a
// VK_EXT_headless_surface swapchain, an offscreen ring), draws a Dear ImGui HUD over it, and writes every session
// as a trace that verifies and replays to what was on screen. `--trace FILE` watches a recorded trace instead.
#pragma once
#include "tools/cli.h"

namespace rad::cli {

void addPlayCommand(CLI::App& app, Runner& run);

}  // namespace rad::cli
