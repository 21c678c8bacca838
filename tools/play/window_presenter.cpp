// tools/play/window_presenter.cpp — the GLFW window (X11 or Wayland) and its swapchain; ImGui's GLFW backend feeds
// the HUD, the session polls the keyboard through window().
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>

#include <cstdlib>

#include "vk_presenter.h"

namespace rad::play {
namespace {

class WindowPresenter final : public SwapchainPresenter {
 public:
  explicit WindowPresenter(const PresenterOptions& o) : SwapchainPresenter(o) {}
  ~WindowPresenter() override {
    teardown();
    if (glfwBackend_) ImGui_ImplGlfw_Shutdown();
    destroyImGuiContext();
    if (window_ != nullptr) glfwDestroyWindow(window_);
    if (glfwStarted_) glfwTerminate();
  }

  Status init() {
    if (glfwInit() != GLFW_TRUE) {
      return environmentError("play: no display could be opened (GLFW could not connect to X11 or Wayland); use --headless");
    }
    glfwStarted_ = true;
    if (glfwVulkanSupported() != GLFW_TRUE) return environmentError("play: GLFW finds no Vulkan loader");
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(static_cast<int>(options_.width), static_cast<int>(options_.height),
                               options_.title.c_str(), nullptr, nullptr);
    if (window_ == nullptr) return environmentError("play: the window could not be created");
    std::uint32_t n = 0;
    const char** required = glfwGetRequiredInstanceExtensions(&n);
    if (required == nullptr) return environmentError("play: GLFW names no Vulkan surface extension for this display");
    if (auto s = createInstance(std::vector<const char*>(required, required + n)); !s) return s;
    VK_CHECK(glfwCreateWindowSurface(instance_, window_, nullptr, &surface_));
    if (auto s = createDevice([this](VkPhysicalDevice pd, std::uint32_t f) { return canPresent(pd, f); },
                              {VK_KHR_SWAPCHAIN_EXTENSION_NAME});
        !s) {
      return s;
    }
    if (auto s = createTargets(); !s) return s;
    if (!state_.note.empty()) {
      std::fprintf(stderr, "radiance: play: vsync %s: %s\n", std::string(vsyncName(state_.actual)).c_str(), state_.note.c_str());
    }
    if (options_.hud) {
      ensureImGuiContext();
      // ImGui's callbacks for mouse and text; the session's keyboard replaces the key callback and forwards to it.
      glfwBackend_ = ImGui_ImplGlfw_InitForVulkan(window_, true);
    }
    if (auto s = createCommon(); !s) return s;
    const char* platform = std::getenv("WAYLAND_DISPLAY") != nullptr && std::getenv("DISPLAY") == nullptr ? "Wayland" : "X11";
    description_ = fmt::format("window ({}), {}{}", platform, deviceName_, onRendererDevice_ ? "" : " (not the renderer's device)");
    return success();
  }

  PresenterKind kind() const override { return PresenterKind::Window; }
  GLFWwindow* window() const override { return window_; }
  void nativeSize(std::uint32_t& w, std::uint32_t& h) const override {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    w = static_cast<std::uint32_t>(std::max(fw, 1));
    h = static_cast<std::uint32_t>(std::max(fh, 1));
  }

 protected:
  VkExtent2D wantedExtent() const override {
    std::uint32_t w = 0, h = 0;
    nativeSize(w, h);
    return {w, h};
  }
  bool wantsTargetResize() const override {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    return fw > 0 && fh > 0 && (static_cast<std::uint32_t>(fw) != extent_.width || static_cast<std::uint32_t>(fh) != extent_.height);
  }
  bool minimised() const override {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    return fw == 0 || fh == 0 || glfwGetWindowAttrib(window_, GLFW_ICONIFIED) == GLFW_TRUE;
  }
  void platformNewFrame() override { ImGui_ImplGlfw_NewFrame(); }

 private:
  GLFWwindow* window_ = nullptr;
  bool glfwStarted_ = false;
  bool glfwBackend_ = false;
};

}  // namespace

Result<std::unique_ptr<Presenter>> makeWindowPresenter(const PresenterOptions& options) {
  auto p = std::make_unique<WindowPresenter>(options);
  if (auto s = p->init(); !s) return s.error();
  return std::unique_ptr<Presenter>(std::move(p));
}

}  // namespace rad::play
