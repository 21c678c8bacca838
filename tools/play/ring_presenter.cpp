// tools/play/ring_presenter.cpp — the offscreen ring: three device images in turn, "acquire" waits for the fence of
// the submission that last wrote the image, "present" hands it back. No display at all, so it runs on every device
// (`--headless` where the driver has no VK_EXT_headless_surface: lavapipe, the NVIDIA 580 driver). VSync is
// emulated: on (FIFO) paces presents to 60 Hz on the host clock; off and triple never wait.
#include <fmt/format.h>
#include <imgui.h>

#include <thread>

#include "vk_presenter.h"

namespace rad::play {
namespace {

constexpr std::uint32_t kRingImages = 3;
constexpr double kEmulatedRefreshHz = 60.0;

class RingPresenter final : public VulkanPresenter {
 public:
  explicit RingPresenter(const PresenterOptions& o) : VulkanPresenter(o) {}
  ~RingPresenter() override {
    teardown();
    destroyImGuiContext();
  }

  Status init() {
    if (auto s = createInstance({}); !s) return s;
    if (auto s = createDevice([](VkPhysicalDevice, std::uint32_t) { return true; }, {}); !s) return s;
    if (auto s = createTargets(); !s) return s;
    if (auto s = createCommon(); !s) return s;
    description_ = fmt::format("offscreen ring of {} images, {}{}", kRingImages, deviceName_,
                               onRendererDevice_ ? "" : " (not the renderer's device)");
    return success();
  }

  PresenterKind kind() const override { return PresenterKind::Ring; }
  void nativeSize(std::uint32_t& w, std::uint32_t& h) const override {
    w = options_.width;
    h = options_.height;
  }

 protected:
  Status createTargets() override {
    extent_ = {options_.width, options_.height};
    format_ = VK_FORMAT_B8G8R8A8_UNORM;
    if (targets_.empty()) {
      targets_.assign(kRingImages, Target{});
      for (Target& t : targets_) {
        VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
        ii.imageType = VK_IMAGE_TYPE_2D;
        ii.format = format_;
        ii.extent = {extent_.width, extent_.height, 1};
        ii.mipLevels = 1;
        ii.arrayLayers = 1;
        ii.samples = VK_SAMPLE_COUNT_1_BIT;
        ii.tiling = VK_IMAGE_TILING_OPTIMAL;
        ii.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        VK_CHECK(vkCreateImage(device_, &ii, nullptr, &t.image));
        VkMemoryRequirements req{};
        vkGetImageMemoryRequirements(device_, t.image, &req);
        auto type = memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        if (!type) return type.error();
        VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = *type;
        VK_CHECK(vkAllocateMemory(device_, &ai, nullptr, &t.memory));
        VK_CHECK(vkBindImageMemory(device_, t.image, t.memory, 0));
      }
      if (auto s = createTargetViews(format_); !s) return s;
    }
    state_.actual = state_.requested;
    state_.note = state_.requested == Vsync::On ? "emulated: FIFO paced to 60 Hz on the host clock (offscreen ring)"
                                                : "emulated (offscreen ring: no display to wait for)";
    return success();
  }
  void destroyTargets() override {}  // a vsync change keeps the images
  void releaseTargets() override {
    destroyTargetViews();
    for (Target& t : targets_) {
      if (t.image != VK_NULL_HANDLE) vkDestroyImage(device_, t.image, nullptr);
      if (t.memory != VK_NULL_HANDLE) vkFreeMemory(device_, t.memory, nullptr);
    }
    targets_.clear();
  }
  VkResult acquire(VkSemaphore, std::uint32_t& index, bool& waitAcquired) override {
    waitAcquired = false;
    index = next_;
    next_ = (next_ + 1) % kRingImages;
    // The image's previous submission (its fence may since have been reset and reused for a newer frame, which
    // finishes later still: waiting on it is conservative, never too early).
    Target& t = targets_[index];
    if (t.lastUse != VK_NULL_HANDLE && vkGetFenceStatus(device_, t.lastUse) == VK_NOT_READY) {
      return vkWaitForFences(device_, 1, &t.lastUse, VK_TRUE, UINT64_MAX);
    }
    return VK_SUCCESS;
  }
  VkResult presentTarget(std::uint32_t, bool) override {
    if (state_.actual == Vsync::On) {
      using clock = std::chrono::steady_clock;
      const auto period = std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / kEmulatedRefreshHz));
      const auto now = clock::now();
      if (nextVblank_ < now) nextVblank_ = now;
      std::this_thread::sleep_until(nextVblank_);
      nextVblank_ += period;
    }
    return VK_SUCCESS;
  }
  VkImageLayout finalLayout() const override { return VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL; }
  void platformNewFrame() override { newFrameWithoutWindow(); }

 private:
  std::uint32_t next_ = 0;
  std::chrono::steady_clock::time_point nextVblank_{};
};

}  // namespace

Result<std::unique_ptr<Presenter>> makeRingPresenter(const PresenterOptions& options) {
  auto p = std::make_unique<RingPresenter>(options);
  if (auto s = p->init(); !s) return s.error();
  return std::unique_ptr<Presenter>(std::move(p));
}

}  // namespace rad::play
