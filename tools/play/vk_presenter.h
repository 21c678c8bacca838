// tools/play/vk_presenter.h — what the three presenters share (internal to tools/play/): their own Vulkan instance
// and device on the renderer's physical device, the upload of a frame's display bytes, the letterboxed blit, the
// ImGui pass, the read-back for screenshots; and the swapchain that the window and the headless surface both use.
// A target is the image a frame ends in: a swapchain image or one of the ring's images.
#pragma once
#include <vulkan/vulkan.h>

#include <array>
#include <atomic>
#include <chrono>
#include <string>
#include <vector>

#include "presenter.h"
#include "render_gpu/vk_check.h"

namespace rad::play {

std::string uuidText(VkPhysicalDevice pd);
std::string presentModeName(VkPresentModeKHR m);

class VulkanPresenter : public Presenter {
 public:
  ~VulkanPresenter() override;
  Status present(const std::uint8_t* rgb, std::uint32_t width, std::uint32_t height, const std::function<void()>& hud,
                 std::vector<std::uint8_t>* screenshot, std::uint32_t* shotWidth, std::uint32_t* shotHeight) override;
  void setVsync(Vsync v) override {
    if (v != state_.requested) {
      state_.requested = v;
      targetStale_ = true;
    }
  }
  PresentState state() const override { return state_; }
  PresentTimes lastTimes() const override { return times_; }
  std::string describe() const override { return description_; }
  std::uint32_t validationMessages() const override { return validation_.messages.load(); }

 protected:
  struct Target {
    VkImage image = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    VkSemaphore rendered = VK_NULL_HANDLE;  // swapchain: presentation waits on it
    VkDeviceMemory memory = VK_NULL_HANDLE;  // ring: owned image memory
    VkFence lastUse = VK_NULL_HANDLE;        // ring: the submission that last wrote it (not owned)
  };

  explicit VulkanPresenter(const PresenterOptions& options) : options_(options) { state_.requested = options.vsync; }

  // Instance with these extensions (validation layer and debug messenger on RADIANCE_VK_VALIDATION=1).
  Status createInstance(std::vector<const char*> extensions);
  // Chooses the physical device: the renderer's (by UUID) when `canPresent` says it can present, else the first that
  // can; then a device with a graphics queue that can present, and `deviceExtensions`.
  Status createDevice(const std::function<bool(VkPhysicalDevice, std::uint32_t family)>& canPresent,
                      std::vector<const char*> deviceExtensions);
  // After the first target exists (its format known): render pass, ImGui, frame contexts.
  Status createCommon();

  // Target operations.
  virtual Status createTargets() = 0;    // fills targets_, format_, extent_, state_.actual/note
  virtual void destroyTargets() = 0;
  // The next target to draw into; `acquired` is signalled when it may be written (swapchain) or left unsignalled
  // (ring: returns with `waitAcquired` false). VK_ERROR_OUT_OF_DATE_KHR: recreate.
  virtual VkResult acquire(VkSemaphore acquired, std::uint32_t& index, bool& waitAcquired) = 0;
  virtual VkResult presentTarget(std::uint32_t index, bool signalled) = 0;
  virtual VkImageLayout finalLayout() const = 0;
  virtual void platformNewFrame() = 0;    // ImGui platform backend (GLFW), or newFrameWithoutWindow
  // A presenter with no window: ImGui's display is the target's size and its frame time the host clock's.
  void newFrameWithoutWindow();
  virtual bool wantsTargetResize() const { return false; }  // the window's framebuffer changed size
  virtual bool minimised() const { return false; }
  // Everything the target kind owns (views, swapchain or ring images), before the device goes.
  virtual void releaseTargets() = 0;
  // Destroys everything in order (targets, device, surface, messenger, instance); each final class's destructor
  // calls it first, while its own members (the GLFW window) still exist. Idempotent.
  void teardown();
  static void ensureImGuiContext();
  static void destroyImGuiContext();

  Status createTargetViews(VkFormat format);  // image views and framebuffers for targets_' images
  void destroyTargetViews();
  Status recreateTargets();

  PresenterOptions options_;
  PresentState state_;
  PresentTimes times_;
  std::string description_;
  std::chrono::steady_clock::time_point lastNewFrame_ = std::chrono::steady_clock::now();  // newFrameWithoutWindow
  render_gpu::ValidationSink validation_{{0}, "presenter"};

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  std::uint32_t family_ = 0;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memory_{};
  std::string deviceName_;
  bool onRendererDevice_ = true;

  VkFormat format_ = VK_FORMAT_B8G8R8A8_UNORM;
  VkExtent2D extent_{0, 0};
  std::vector<Target> targets_;
  bool targetStale_ = false;
  bool readbackSupported_ = true;

  Result<std::uint32_t> memoryType(std::uint32_t bits, VkMemoryPropertyFlags flags) const;

 private:
  struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
    VkDeviceSize size = 0;
  };
  struct FrameContext {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkSemaphore acquired = VK_NULL_HANDLE;
    Buffer staging;
  };
  Status ensureBuffer(Buffer& b, VkDeviceSize size);
  void destroyBuffer(Buffer& b);
  Status ensureSourceImage(std::uint32_t w, std::uint32_t h);
  Status initImGui();

  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkDescriptorPool descriptors_ = VK_NULL_HANDLE;
  VkRenderPass renderPass_ = VK_NULL_HANDLE;
  bool imgui_ = false;
  std::array<FrameContext, 2> frames_{};
  std::uint64_t frameNumber_ = 0;
  Buffer readback_;
  // The render-size image a scaled frame is blitted from.
  VkImage source_ = VK_NULL_HANDLE;
  VkDeviceMemory sourceMemory_ = VK_NULL_HANDLE;
  std::uint32_t sourceW_ = 0, sourceH_ = 0;
  std::chrono::steady_clock::time_point lastFrame_ = std::chrono::steady_clock::now();
};

// The swapchain of a surface (a window's, or a headless surface's).
class SwapchainPresenter : public VulkanPresenter {
 protected:
  using VulkanPresenter::VulkanPresenter;
  virtual VkExtent2D wantedExtent() const = 0;
  Status createTargets() override;
  void destroyTargets() override;
  VkResult acquire(VkSemaphore acquired, std::uint32_t& index, bool& waitAcquired) override;
  VkResult presentTarget(std::uint32_t index, bool signalled) override;
  VkImageLayout finalLayout() const override { return VK_IMAGE_LAYOUT_PRESENT_SRC_KHR; }
  void releaseTargets() override;
  bool canPresent(VkPhysicalDevice pd, std::uint32_t family) const;

  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
};

// The present modes the surface offers, or the subset named by RADIANCE_PLAY_PRESENT_MODES (a test hook that plays
// a surface lacking modes: "fifo", "fifo,mailbox", ...).
std::vector<VkPresentModeKHR> offeredModes(VkPhysicalDevice pd, VkSurfaceKHR surface);
// immediate -> mailbox -> fifo; mailbox -> fifo; fifo always exists.
VkPresentModeKHR chooseMode(Vsync wanted, const std::vector<VkPresentModeKHR>& offered, std::string& note);

Result<std::unique_ptr<Presenter>> makeWindowPresenter(const PresenterOptions& options);
Result<std::unique_ptr<Presenter>> makeHeadlessSurfacePresenter(const PresenterOptions& options);
Result<std::unique_ptr<Presenter>> makeRingPresenter(const PresenterOptions& options);

}  // namespace rad::play
