// tools/play/presenter.h — where the play window's frames go: one small interface, three implementations.
//
//   window ........... a GLFW window (X11 or Wayland) and its swapchain
//   headless-surface . a swapchain on VK_EXT_headless_surface, where the driver offers it
//   ring ............. an offscreen ring of images, acquire and present emulated with fences: works on every device
//
// Each presenter owns its own Vulkan instance and device, on the renderer's physical device where that device can
// present (matched by UUID). A frame's display bytes (sRGB RGB8, from the renderer's readback) are copied unchanged
// into a B8G8R8A8_UNORM image, blitted 1:1 (or scaled, letterboxed) into the target image, the HUD is drawn over it
// with Dear ImGui, and the target is presented; a screenshot reads the target back exactly as presented.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"

struct GLFWwindow;

namespace rad::play {

enum class Vsync { Off, On, Triple };  // IMMEDIATE, FIFO, MAILBOX
std::string_view vsyncName(Vsync v);
Result<Vsync> parseVsync(std::string_view text);

enum class PresenterKind { Window, HeadlessSurface, Ring };
std::string_view presenterName(PresenterKind k);

struct PresenterOptions {
  PresenterKind kind = PresenterKind::Window;
  std::uint32_t width = 854, height = 480;  // the window (or target image) size
  Vsync vsync = Vsync::Off;
  std::string rendererUuid;  // the physical device the renderer runs on (32 hex digits)
  std::string title = "Radiance";
  bool hud = true;
};

// What a presenter reports about its swapchain (or emulation) for the HUD and the log.
struct PresentState {
  Vsync requested = Vsync::Off;
  Vsync actual = Vsync::Off;
  std::string note;  // fallback or emulation, empty when the requested mode runs as asked
  std::uint32_t targetWidth = 0, targetHeight = 0;
  std::uint32_t images = 0;
};

struct PresentTimes {
  double uploadMs = 0.0;   // host: RGB8 -> BGRA8 staging copy
  double recordMs = 0.0;   // host: acquire, HUD, command recording and submission
  double waitMs = 0.0;     // host: waiting for a free image (fence)
};

class Presenter {
 public:
  virtual ~Presenter() = default;
  virtual std::string describe() const = 0;  // "window (X11), llvmpipe ..."
  virtual PresenterKind kind() const = 0;
  // Presents `rgb` (width*height*3 sRGB bytes, row-major from the top-left). `hud` runs between ImGui::NewFrame and
  // ImGui::Render (it may be empty). With `screenshot`, the presented image is read back as RGB8 (the target's size).
  virtual Status present(const std::uint8_t* rgb, std::uint32_t width, std::uint32_t height,
                         const std::function<void()>& hud, std::vector<std::uint8_t>* screenshot,
                         std::uint32_t* shotWidth, std::uint32_t* shotHeight) = 0;
  // Takes effect at the next present (the swapchain is recreated).
  virtual void setVsync(Vsync v) = 0;
  virtual PresentState state() const = 0;
  virtual PresentTimes lastTimes() const = 0;
  // The window, for keyboard input (nullptr without one).
  virtual GLFWwindow* window() const { return nullptr; }
  // The size the target would have at native resolution (the window's framebuffer).
  virtual void nativeSize(std::uint32_t& w, std::uint32_t& h) const = 0;
  virtual std::uint32_t validationMessages() const = 0;
};

// Is a display there at all (DISPLAY or WAYLAND_DISPLAY set)?
bool displayAvailable();
// Does the Vulkan loader offer VK_EXT_headless_surface?
bool headlessSurfaceAvailable();

Result<std::unique_ptr<Presenter>> makePresenter(const PresenterOptions& options);

}  // namespace rad::play
