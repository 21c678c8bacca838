// tools/play/swapchain.cpp — the swapchain that the window and the headless-surface presenters share: present-mode
// choice with fallback (immediate -> mailbox -> fifo; mailbox -> fifo), recreation on a mode change or a resize.
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "base/text.h"
#include "vk_presenter.h"

namespace rad::play {

std::vector<VkPresentModeKHR> offeredModes(VkPhysicalDevice pd, VkSurfaceKHR surface) {
  std::uint32_t n = 0;
  vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface, &n, nullptr);
  std::vector<VkPresentModeKHR> modes(n);
  vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface, &n, modes.data());
  if (const char* only = std::getenv("RADIANCE_PLAY_PRESENT_MODES"); only != nullptr && *only != '\0') {
    std::vector<VkPresentModeKHR> kept;
    std::stringstream list(only);
    std::string name;
    while (std::getline(list, name, ',')) {
      const std::string wanted = lowercase(name);  // "mailbox" or "MAILBOX"
      for (VkPresentModeKHR m : modes) {
        if (lowercase(presentModeName(m)) == wanted) kept.push_back(m);
      }
    }
    if (std::find(kept.begin(), kept.end(), VK_PRESENT_MODE_FIFO_KHR) == kept.end()) kept.push_back(VK_PRESENT_MODE_FIFO_KHR);
    modes = kept;
  }
  return modes;
}

namespace {
VkPresentModeKHR modeOf(Vsync v) {
  switch (v) {
    case Vsync::Off: return VK_PRESENT_MODE_IMMEDIATE_KHR;
    case Vsync::On: return VK_PRESENT_MODE_FIFO_KHR;
    case Vsync::Triple: return VK_PRESENT_MODE_MAILBOX_KHR;
  }
  return VK_PRESENT_MODE_FIFO_KHR;
}
}  // namespace

VkPresentModeKHR chooseMode(Vsync wanted, const std::vector<VkPresentModeKHR>& offered, std::string& note) {
  std::vector<VkPresentModeKHR> chain;
  if (wanted == Vsync::Off) chain = {VK_PRESENT_MODE_IMMEDIATE_KHR, VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_FIFO_KHR};
  if (wanted == Vsync::Triple) chain = {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_FIFO_KHR};
  if (wanted == Vsync::On) chain = {VK_PRESENT_MODE_FIFO_KHR};
  note.clear();
  for (VkPresentModeKHR m : chain) {
    if (std::find(offered.begin(), offered.end(), m) == offered.end()) continue;
    if (m != modeOf(wanted)) {
      note = fmt::format("{} unsupported by this surface, fell back to {}", presentModeName(modeOf(wanted)),
                         presentModeName(m));
    }
    return m;
  }
  return VK_PRESENT_MODE_FIFO_KHR;  // every surface has it
}

bool SwapchainPresenter::canPresent(VkPhysicalDevice pd, std::uint32_t family) const {
  VkBool32 ok = VK_FALSE;
  return vkGetPhysicalDeviceSurfaceSupportKHR(pd, family, surface_, &ok) == VK_SUCCESS && ok == VK_TRUE;
}

Status SwapchainPresenter::createTargets() {
  VkSurfaceCapabilitiesKHR caps{};
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps));
  std::uint32_t nf = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &nf, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(nf);
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &nf, formats.data()));
  // UNORM, so the sRGB bytes the renderer wrote are shown as they are (an _SRGB format would encode them again).
  VkSurfaceFormatKHR chosen{VK_FORMAT_UNDEFINED, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR};
  for (VkFormat want : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM}) {
    for (const VkSurfaceFormatKHR& f : formats) {
      if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR && chosen.format == VK_FORMAT_UNDEFINED) chosen = f;
    }
  }
  if (chosen.format == VK_FORMAT_UNDEFINED) {
    return environmentError("play: the surface offers neither B8G8R8A8_UNORM nor R8G8B8A8_UNORM");
  }
  if (format_ != chosen.format && !targets_.empty()) return environmentError("play: the surface format changed");
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == 0xFFFFFFFFu) {
    extent = wantedExtent();
    extent.width = std::clamp(extent.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(extent.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  if (extent.width == 0 || extent.height == 0) extent = {1, 1};
  const std::vector<VkPresentModeKHR> offered = offeredModes(physical_, surface_);
  std::string note;
  const VkPresentModeKHR mode = chooseMode(state_.requested, offered, note);
  state_.actual = mode == VK_PRESENT_MODE_IMMEDIATE_KHR ? Vsync::Off
                  : mode == VK_PRESENT_MODE_MAILBOX_KHR ? Vsync::Triple
                                                        : Vsync::On;
  state_.note = note;
  std::uint32_t images = std::max(caps.minImageCount, mode == VK_PRESENT_MODE_MAILBOX_KHR ? 3u : 2u);
  if (caps.maxImageCount != 0) images = std::min(images, caps.maxImageCount);
  VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  if ((caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT) == 0) {
    return environmentError("play: the surface's images cannot be written by transfers (no TRANSFER_DST usage)");
  }
  readbackSupported_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
  if (readbackSupported_) usage |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  VkSwapchainCreateInfoKHR sc{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  sc.surface = surface_;
  sc.minImageCount = images;
  sc.imageFormat = chosen.format;
  sc.imageColorSpace = chosen.colorSpace;
  sc.imageExtent = extent;
  sc.imageArrayLayers = 1;
  sc.imageUsage = usage;
  sc.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  sc.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR) ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                                                                                         : caps.currentTransform;
  sc.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  if ((caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR) == 0) {
    for (VkCompositeAlphaFlagBitsKHR a : {VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR, VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR,
                                          VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR}) {
      if (caps.supportedCompositeAlpha & a) {
        sc.compositeAlpha = a;
        break;
      }
    }
  }
  sc.presentMode = mode;
  sc.clipped = VK_TRUE;
  sc.oldSwapchain = swapchain_;
  VkSwapchainKHR fresh = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSwapchainKHR(device_, &sc, nullptr, &fresh));
  if (swapchain_ != VK_NULL_HANDLE) vkDestroySwapchainKHR(device_, swapchain_, nullptr);
  swapchain_ = fresh;
  extent_ = extent;
  std::uint32_t n = 0;
  VK_CHECK(vkGetSwapchainImagesKHR(device_, swapchain_, &n, nullptr));
  std::vector<VkImage> imgs(n);
  VK_CHECK(vkGetSwapchainImagesKHR(device_, swapchain_, &n, imgs.data()));
  targets_.assign(n, Target{});
  for (std::uint32_t i = 0; i < n; ++i) targets_[i].image = imgs[i];
  return createTargetViews(chosen.format);
}

void SwapchainPresenter::destroyTargets() {
  destroyTargetViews();
  targets_.clear();
  // The swapchain itself is kept as oldSwapchain for the next one, and destroyed then.
}

VkResult SwapchainPresenter::acquire(VkSemaphore acquired, std::uint32_t& index, bool& waitAcquired) {
  waitAcquired = true;
  return vkAcquireNextImageKHR(device_, swapchain_, UINT64_MAX, acquired, VK_NULL_HANDLE, &index);
}

VkResult SwapchainPresenter::presentTarget(std::uint32_t index, bool) {
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &targets_[index].rendered;
  pi.swapchainCount = 1;
  pi.pSwapchains = &swapchain_;
  pi.pImageIndices = &index;
  return vkQueuePresentKHR(queue_, &pi);
}

void SwapchainPresenter::releaseTargets() {
  destroyTargetViews();
  targets_.clear();
  if (swapchain_ != VK_NULL_HANDLE) vkDestroySwapchainKHR(device_, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
}

}  // namespace rad::play
