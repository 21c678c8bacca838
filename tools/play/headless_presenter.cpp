// tools/play/headless_presenter.cpp — a real swapchain without a display, on VK_EXT_headless_surface, where the
// driver offers it. (Neither Debian 12's Mesa 22.3 lavapipe nor the NVIDIA 580 driver does: there `--headless` uses
// the offscreen ring.) Present modes and their fallback are the swapchain's, as for a window.
#include <fmt/format.h>
#include <imgui.h>

#include <cstring>

#include "vk_presenter.h"

namespace rad::play {

bool headlessSurfaceAvailable() {
  std::uint32_t n = 0;
  if (vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> exts(n);
  if (vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data()) != VK_SUCCESS) return false;
  for (const VkExtensionProperties& e : exts) {
    if (std::strcmp(e.extensionName, VK_EXT_HEADLESS_SURFACE_EXTENSION_NAME) == 0) return true;
  }
  return false;
}

namespace {

class HeadlessSurfacePresenter final : public SwapchainPresenter {
 public:
  explicit HeadlessSurfacePresenter(const PresenterOptions& o) : SwapchainPresenter(o) {}
  ~HeadlessSurfacePresenter() override {
    teardown();
    destroyImGuiContext();
  }

  Status init() {
    if (auto s = createInstance({VK_KHR_SURFACE_EXTENSION_NAME, VK_EXT_HEADLESS_SURFACE_EXTENSION_NAME}); !s) return s;
    auto create = reinterpret_cast<PFN_vkCreateHeadlessSurfaceEXT>(vkGetInstanceProcAddr(instance_, "vkCreateHeadlessSurfaceEXT"));
    if (create == nullptr) return environmentError("play: vkCreateHeadlessSurfaceEXT is missing");
    VkHeadlessSurfaceCreateInfoEXT hi{VK_STRUCTURE_TYPE_HEADLESS_SURFACE_CREATE_INFO_EXT};
    VK_CHECK(create(instance_, &hi, nullptr, &surface_));
    if (auto s = createDevice([this](VkPhysicalDevice pd, std::uint32_t f) { return canPresent(pd, f); },
                              {VK_KHR_SWAPCHAIN_EXTENSION_NAME});
        !s) {
      return s;
    }
    if (auto s = createTargets(); !s) return s;
    if (auto s = createCommon(); !s) return s;
    description_ = fmt::format("VK_EXT_headless_surface swapchain, {}{}", deviceName_,
                               onRendererDevice_ ? "" : " (not the renderer's device)");
    return success();
  }

  PresenterKind kind() const override { return PresenterKind::HeadlessSurface; }
  void nativeSize(std::uint32_t& w, std::uint32_t& h) const override {
    w = options_.width;
    h = options_.height;
  }

 protected:
  VkExtent2D wantedExtent() const override { return {options_.width, options_.height}; }
  void platformNewFrame() override { newFrameWithoutWindow(); }
};

}  // namespace

Result<std::unique_ptr<Presenter>> makeHeadlessSurfacePresenter(const PresenterOptions& options) {
  auto p = std::make_unique<HeadlessSurfacePresenter>(options);
  if (auto s = p->init(); !s) return s.error();
  return std::unique_ptr<Presenter>(std::move(p));
}

bool displayAvailable() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x != nullptr && *x != '\0') || (w != nullptr && *w != '\0');
}

Result<std::unique_ptr<Presenter>> makePresenter(const PresenterOptions& options) {
  switch (options.kind) {
    case PresenterKind::Window: return makeWindowPresenter(options);
    case PresenterKind::HeadlessSurface: return makeHeadlessSurfacePresenter(options);
    case PresenterKind::Ring: return makeRingPresenter(options);
  }
  return badInput("play: unknown presenter");
}

}  // namespace rad::play
