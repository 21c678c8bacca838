// tools/play/vk_presenter.cpp — the presenters' shared Vulkan code: instance, device choice by the renderer's UUID,
// the per-frame upload, blit, ImGui pass and screenshot read-back.
#include "vk_presenter.h"

#include "base/text.h"

#include <fmt/format.h>
#include <imgui.h>
#include <backends/imgui_impl_vulkan.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace rad::play {

std::string_view vsyncName(Vsync v) {
  switch (v) {
    case Vsync::Off: return "off";
    case Vsync::On: return "on";
    case Vsync::Triple: return "triple";
  }
  return "?";
}

Result<Vsync> parseVsync(std::string_view text) {
  const std::string name = lowercase(text);  // the config file's "ON" as the command line's
  if (name == "off") return Vsync::Off;
  if (name == "on") return Vsync::On;
  if (name == "triple") return Vsync::Triple;
  return badInput(fmt::format("--vsync: unknown mode '{}' (off, on or triple)", text));
}

std::string_view presenterName(PresenterKind k) {
  switch (k) {
    case PresenterKind::Window: return "window";
    case PresenterKind::HeadlessSurface: return "headless-surface";
    case PresenterKind::Ring: return "ring";
  }
  return "?";
}

std::string presentModeName(VkPresentModeKHR m) {
  switch (m) {
    case VK_PRESENT_MODE_IMMEDIATE_KHR: return "IMMEDIATE";
    case VK_PRESENT_MODE_MAILBOX_KHR: return "MAILBOX";
    case VK_PRESENT_MODE_FIFO_KHR: return "FIFO";
    case VK_PRESENT_MODE_FIFO_RELAXED_KHR: return "FIFO_RELAXED";
    default: return fmt::format("mode {}", static_cast<int>(m));
  }
}

std::string uuidText(VkPhysicalDevice pd) {
  VkPhysicalDeviceIDProperties id{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ID_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  p2.pNext = &id;
  vkGetPhysicalDeviceProperties2(pd, &p2);
  std::string s;
  for (std::uint8_t b : id.deviceUUID) s += fmt::format("{:02x}", b);
  return s;
}

namespace {

void imageBarrier(VkCommandBuffer c, VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags srcAccess,
                  VkAccessFlags dstAccess, VkPipelineStageFlags srcStage, VkPipelineStageFlags dstStage) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = srcAccess;
  b.dstAccessMask = dstAccess;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(c, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

// ---- Instance and device -------------------------------------------------------------------------------------------

Status VulkanPresenter::createInstance(std::vector<const char*> extensions) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "radiance play";
  app.pEngineName = "radiance";
  app.apiVersion = VK_API_VERSION_1_1;
  std::vector<const char*> layers;
  auto enabled = render_gpu::enableValidation(layers, extensions);
  if (!enabled) return enabled.error();
  const bool validation = *enabled;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  const VkResult r = vkCreateInstance(&info, nullptr, &instance_);
  if (r == VK_ERROR_EXTENSION_NOT_PRESENT) {
    return environmentError("play: the Vulkan loader lacks the surface extensions this presenter needs");
  }
  VK_CHECK(r);
  if (validation) return render_gpu::createValidationMessenger(instance_, validation_, messenger_);
  return success();
}

Status VulkanPresenter::createDevice(const std::function<bool(VkPhysicalDevice, std::uint32_t)>& canPresent,
                                     std::vector<const char*> deviceExtensions) {
  std::uint32_t n = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &n, nullptr));
  std::vector<VkPhysicalDevice> devices(n);
  VK_CHECK(vkEnumeratePhysicalDevices(instance_, &n, devices.data()));
  // A device qualifies with a graphics queue family that can present (ImGui draws with a graphics pipeline).
  auto family = [&](VkPhysicalDevice pd) -> int {
    std::uint32_t nq = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &nq, nullptr);
    std::vector<VkQueueFamilyProperties> families(nq);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &nq, families.data());
    for (std::uint32_t i = 0; i < nq; ++i) {
      if ((families[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) && canPresent(pd, i)) return static_cast<int>(i);
    }
    return -1;
  };
  auto name = [](VkPhysicalDevice pd) {
    VkPhysicalDeviceProperties p{};
    vkGetPhysicalDeviceProperties(pd, &p);
    return std::string(p.deviceName);
  };
  VkPhysicalDevice chosen = VK_NULL_HANDLE;
  std::string rendererName;
  for (VkPhysicalDevice pd : devices) {
    if (uuidText(pd) != options_.rendererUuid) continue;
    rendererName = name(pd);
    if (family(pd) >= 0) chosen = pd;
  }
  onRendererDevice_ = chosen != VK_NULL_HANDLE;
  if (chosen == VK_NULL_HANDLE) {
    for (VkPhysicalDevice pd : devices) {
      if (family(pd) >= 0) {
        chosen = pd;
        break;
      }
    }
    if (chosen == VK_NULL_HANDLE) {
      return environmentError(fmt::format("play: no Vulkan device can present to the {} surface{}",
                                          presenterName(options_.kind),
                                          options_.kind == PresenterKind::Window ? " (try --headless)" : ""));
    }
    std::fprintf(stderr, "radiance: play: %s cannot present to the %s surface; presenting on %s (frames cross host "
                 "memory either way)\n", rendererName.empty() ? "the renderer's device" : rendererName.c_str(),
                 std::string(presenterName(options_.kind)).c_str(), name(chosen).c_str());
  }
  physical_ = chosen;
  deviceName_ = name(chosen);
  family_ = static_cast<std::uint32_t>(family(chosen));
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  q.queueFamilyIndex = family_;
  q.queueCount = 1;
  q.pQueuePriorities = &priority;
  VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  di.queueCreateInfoCount = 1;
  di.pQueueCreateInfos = &q;
  di.enabledExtensionCount = static_cast<std::uint32_t>(deviceExtensions.size());
  di.ppEnabledExtensionNames = deviceExtensions.data();
  VK_CHECK(vkCreateDevice(physical_, &di, nullptr, &device_));
  vkGetDeviceQueue(device_, family_, 0, &queue_);
  VkCommandPoolCreateInfo pi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pi.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pi.queueFamilyIndex = family_;
  VK_CHECK(vkCreateCommandPool(device_, &pi, nullptr, &pool_));
  return success();
}

Result<std::uint32_t> VulkanPresenter::memoryType(std::uint32_t bits, VkMemoryPropertyFlags flags) const {
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if ((bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & flags) == flags) return i;
  }
  return environmentError("play: no suitable Vulkan memory type");
}

Status VulkanPresenter::ensureBuffer(Buffer& b, VkDeviceSize size) {
  if (b.size >= size) return success();
  destroyBuffer(b);
  VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bi.size = size;
  bi.usage = VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  VK_CHECK(vkCreateBuffer(device_, &bi, nullptr, &b.buffer));
  VkMemoryRequirements req{};
  vkGetBufferMemoryRequirements(device_, b.buffer, &req);
  auto type = memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  if (!type) return type.error();
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = *type;
  VK_CHECK(vkAllocateMemory(device_, &ai, nullptr, &b.memory));
  VK_CHECK(vkBindBufferMemory(device_, b.buffer, b.memory, 0));
  VK_CHECK(vkMapMemory(device_, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
  b.size = size;
  return success();
}

void VulkanPresenter::destroyBuffer(Buffer& b) {
  if (b.buffer != VK_NULL_HANDLE) vkDestroyBuffer(device_, b.buffer, nullptr);
  if (b.memory != VK_NULL_HANDLE) vkFreeMemory(device_, b.memory, nullptr);
  b = Buffer{};
}

Status VulkanPresenter::ensureSourceImage(std::uint32_t w, std::uint32_t h) {
  if (w == sourceW_ && h == sourceH_ && source_ != VK_NULL_HANDLE) return success();
  vkDeviceWaitIdle(device_);
  if (source_ != VK_NULL_HANDLE) vkDestroyImage(device_, source_, nullptr);
  if (sourceMemory_ != VK_NULL_HANDLE) vkFreeMemory(device_, sourceMemory_, nullptr);
  source_ = VK_NULL_HANDLE;
  sourceMemory_ = VK_NULL_HANDLE;
  VkImageCreateInfo ii{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ii.imageType = VK_IMAGE_TYPE_2D;
  ii.format = format_;
  ii.extent = {w, h, 1};
  ii.mipLevels = 1;
  ii.arrayLayers = 1;
  ii.samples = VK_SAMPLE_COUNT_1_BIT;
  ii.tiling = VK_IMAGE_TILING_OPTIMAL;
  ii.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  VK_CHECK(vkCreateImage(device_, &ii, nullptr, &source_));
  VkMemoryRequirements req{};
  vkGetImageMemoryRequirements(device_, source_, &req);
  auto type = memoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (!type) return type.error();
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = *type;
  VK_CHECK(vkAllocateMemory(device_, &ai, nullptr, &sourceMemory_));
  VK_CHECK(vkBindImageMemory(device_, source_, sourceMemory_, 0));
  sourceW_ = w;
  sourceH_ = h;
  return success();
}

// ---- Targets -------------------------------------------------------------------------------------------------------

Status VulkanPresenter::createTargetViews(VkFormat format) {
  format_ = format;
  if (renderPass_ == VK_NULL_HANDLE) {
    // The HUD pass draws over the blitted frame (load) and leaves the image ready for the read-back copy.
    VkAttachmentDescription a{};
    a.format = format;
    a.samples = VK_SAMPLE_COUNT_1_BIT;
    a.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    a.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    a.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    a.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    a.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sp{};
    sp.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sp.colorAttachmentCount = 1;
    sp.pColorAttachments = &ref;
    VkSubpassDependency deps[2] = {};
    deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    deps[0].dstSubpass = 0;
    deps[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[0].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].srcSubpass = 0;
    deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 1;
    rp.pAttachments = &a;
    rp.subpassCount = 1;
    rp.pSubpasses = &sp;
    rp.dependencyCount = 2;
    rp.pDependencies = deps;
    VK_CHECK(vkCreateRenderPass(device_, &rp, nullptr, &renderPass_));
  }
  for (Target& t : targets_) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = t.image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(device_, &vi, nullptr, &t.view));
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = renderPass_;
    fi.attachmentCount = 1;
    fi.pAttachments = &t.view;
    fi.width = extent_.width;
    fi.height = extent_.height;
    fi.layers = 1;
    VK_CHECK(vkCreateFramebuffer(device_, &fi, nullptr, &t.framebuffer));
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VK_CHECK(vkCreateSemaphore(device_, &si, nullptr, &t.rendered));
  }
  state_.targetWidth = extent_.width;
  state_.targetHeight = extent_.height;
  state_.images = static_cast<std::uint32_t>(targets_.size());
  return success();
}

void VulkanPresenter::destroyTargetViews() {
  for (Target& t : targets_) {
    if (t.framebuffer != VK_NULL_HANDLE) vkDestroyFramebuffer(device_, t.framebuffer, nullptr);
    if (t.view != VK_NULL_HANDLE) vkDestroyImageView(device_, t.view, nullptr);
    if (t.rendered != VK_NULL_HANDLE) vkDestroySemaphore(device_, t.rendered, nullptr);
    t.framebuffer = VK_NULL_HANDLE;
    t.view = VK_NULL_HANDLE;
    t.rendered = VK_NULL_HANDLE;
  }
}

Status VulkanPresenter::recreateTargets() {
  vkDeviceWaitIdle(device_);
  const Vsync before = state_.actual;
  const std::string noteBefore = state_.note;
  destroyTargets();
  if (auto s = createTargets(); !s) return s;
  targetStale_ = false;
  if (state_.actual != before || state_.note != noteBefore) {
    std::fprintf(stderr, "radiance: play: vsync %s%s%s\n", std::string(vsyncName(state_.actual)).c_str(),
                 state_.note.empty() ? "" : ": ", state_.note.c_str());
  }
  return success();
}

// ---- Common resources ----------------------------------------------------------------------------------------------

Status VulkanPresenter::createCommon() {
  for (FrameContext& f : frames_) {
    VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ca.commandPool = pool_;
    ca.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ca.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(device_, &ca, &f.cmd));
    VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    VK_CHECK(vkCreateFence(device_, &fi, nullptr, &f.fence));
    VkSemaphoreCreateInfo si{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VK_CHECK(vkCreateSemaphore(device_, &si, nullptr, &f.acquired));
  }
  if (options_.hud) return initImGui();
  return success();
}

void VulkanPresenter::ensureImGuiContext() {
  if (ImGui::GetCurrentContext() != nullptr) return;
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini next to the user's files
  ImGui::StyleColorsDark();
}

void VulkanPresenter::newFrameWithoutWindow() {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(extent_.width), static_cast<float>(extent_.height));
  const auto now = std::chrono::steady_clock::now();
  io.DeltaTime = std::max(1e-4f, std::chrono::duration<float>(now - lastNewFrame_).count());
  lastNewFrame_ = now;
}

void VulkanPresenter::destroyImGuiContext() {
  if (ImGui::GetCurrentContext() != nullptr) ImGui::DestroyContext();
}

Status VulkanPresenter::initImGui() {
  ensureImGuiContext();
  VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}};
  VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dp.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  dp.maxSets = 16;
  dp.poolSizeCount = 1;
  dp.pPoolSizes = sizes;
  VK_CHECK(vkCreateDescriptorPool(device_, &dp, nullptr, &descriptors_));
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = instance_;
  info.PhysicalDevice = physical_;
  info.Device = device_;
  info.QueueFamily = family_;
  info.Queue = queue_;
  info.DescriptorPool = descriptors_;
  info.MinImageCount = 2;
  // ImGui keeps one vertex/index buffer set per "image" and reuses them round robin; the presenter waits for the
  // frame two presents back before recording, so three sets are never in use when rewritten.
  info.ImageCount = 3;
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  if (!ImGui_ImplVulkan_Init(&info, renderPass_)) return environmentError("play: ImGui's Vulkan backend failed to start");
  imgui_ = true;
  // Fonts: one submission, waited for.
  FrameContext& f = frames_[0];
  VK_CHECK(vkResetCommandBuffer(f.cmd, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(f.cmd, &bi));
  ImGui_ImplVulkan_CreateFontsTexture(f.cmd);
  VK_CHECK(vkEndCommandBuffer(f.cmd));
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &f.cmd;
  VK_CHECK(vkQueueSubmit(queue_, 1, &si, VK_NULL_HANDLE));
  VK_CHECK(vkQueueWaitIdle(queue_));
  ImGui_ImplVulkan_DestroyFontUploadObjects();
  return success();
}

VulkanPresenter::~VulkanPresenter() = default;  // the final class's destructor ran teardown()

void VulkanPresenter::teardown() {
  if (device_ != VK_NULL_HANDLE) {
    vkDeviceWaitIdle(device_);
    releaseTargets();
    if (imgui_) ImGui_ImplVulkan_Shutdown();
    imgui_ = false;
    for (FrameContext& f : frames_) {
      if (f.fence != VK_NULL_HANDLE) vkDestroyFence(device_, f.fence, nullptr);
      if (f.acquired != VK_NULL_HANDLE) vkDestroySemaphore(device_, f.acquired, nullptr);
      if (f.cmd != VK_NULL_HANDLE) vkFreeCommandBuffers(device_, pool_, 1, &f.cmd);
      destroyBuffer(f.staging);
      f = FrameContext{};
    }
    destroyBuffer(readback_);
    if (source_ != VK_NULL_HANDLE) vkDestroyImage(device_, source_, nullptr);
    if (sourceMemory_ != VK_NULL_HANDLE) vkFreeMemory(device_, sourceMemory_, nullptr);
    if (renderPass_ != VK_NULL_HANDLE) vkDestroyRenderPass(device_, renderPass_, nullptr);
    if (descriptors_ != VK_NULL_HANDLE) vkDestroyDescriptorPool(device_, descriptors_, nullptr);
    if (pool_ != VK_NULL_HANDLE) vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
  }
  if (instance_ != VK_NULL_HANDLE) {
    if (surface_ != VK_NULL_HANDLE) vkDestroySurfaceKHR(instance_, surface_, nullptr);
    surface_ = VK_NULL_HANDLE;
    if (messenger_ != VK_NULL_HANDLE) {
      auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
      if (destroy != nullptr) destroy(instance_, messenger_, nullptr);
    }
    vkDestroyInstance(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
  }
}

// ---- Present -------------------------------------------------------------------------------------------------------

Status VulkanPresenter::present(const std::uint8_t* rgb, std::uint32_t width, std::uint32_t height,
                                const std::function<void()>& hud, std::vector<std::uint8_t>* screenshot,
                                std::uint32_t* shotWidth, std::uint32_t* shotHeight) {
  const auto start = std::chrono::steady_clock::now();
  times_ = PresentTimes{};
  if (minimised()) {
    // Nothing to present to; the HUD still needs its frame so ImGui's state moves on.
    return success();
  }
  if (targetStale_ || wantsTargetResize()) {
    if (auto s = recreateTargets(); !s) return s;
  }
  FrameContext& f = frames_[frameNumber_ % frames_.size()];
  const auto waitStart = std::chrono::steady_clock::now();
  VK_CHECK(vkWaitForFences(device_, 1, &f.fence, VK_TRUE, UINT64_MAX));
  times_.waitMs = msSince(waitStart);

  // Upload: the display bytes unchanged, in the target format's byte order (B,G,R,A or R,G,B,A), alpha opaque.
  const auto uploadStart = std::chrono::steady_clock::now();
  const VkDeviceSize pixels = VkDeviceSize{width} * height;
  if (auto s = ensureBuffer(f.staging, pixels * 4); !s) return s;
  const bool bgra = format_ == VK_FORMAT_B8G8R8A8_UNORM;
  auto* out = static_cast<std::uint8_t*>(f.staging.mapped);
  for (VkDeviceSize i = 0; i < pixels; ++i) {
    out[4 * i + 0] = rgb[3 * i + (bgra ? 2 : 0)];
    out[4 * i + 1] = rgb[3 * i + 1];
    out[4 * i + 2] = rgb[3 * i + (bgra ? 0 : 2)];
    out[4 * i + 3] = 255;
  }
  times_.uploadMs = msSince(uploadStart);
  const bool exact = width == extent_.width && height == extent_.height;
  if (!exact) {
    if (auto s = ensureSourceImage(width, height); !s) return s;
  }

  std::uint32_t index = 0;
  bool waitAcquired = false;
  VkResult r = acquire(f.acquired, index, waitAcquired);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    if (auto s = recreateTargets(); !s) return s;
    r = acquire(f.acquired, index, waitAcquired);
  }
  if (r != VK_SUCCESS && r != VK_SUBOPTIMAL_KHR) return render_gpu::vkError(r, "acquire");
  if (r == VK_SUBOPTIMAL_KHR) targetStale_ = true;
  Target& t = targets_[index];

  if (imgui_) {
    platformNewFrame();
    ImGui_ImplVulkan_NewFrame();
    ImGui::NewFrame();
    if (hud) hud();
    ImGui::Render();
  }

  VK_CHECK(vkResetFences(device_, 1, &f.fence));
  VK_CHECK(vkResetCommandBuffer(f.cmd, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(f.cmd, &bi));
  VkCommandBuffer c = f.cmd;
  const VkPipelineStageFlags transfer = VK_PIPELINE_STAGE_TRANSFER_BIT;
  imageBarrier(c, t.image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
               VK_ACCESS_TRANSFER_WRITE_BIT, transfer, transfer);
  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {width, height, 1};
  if (exact) {
    // 1:1: the bytes go straight into the target: no filter, no conversion.
    vkCmdCopyBufferToImage(c, f.staging.buffer, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  } else {
    imageBarrier(c, source_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                 VK_ACCESS_TRANSFER_WRITE_BIT, transfer, transfer);
    vkCmdCopyBufferToImage(c, f.staging.buffer, source_, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    imageBarrier(c, source_, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, transfer, transfer);
    VkClearColorValue black{};
    black.float32[3] = 1.0f;
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(c, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &range);
    imageBarrier(c, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                 VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, transfer, transfer);
    // Letterboxed: the largest rectangle of the frame's aspect that fits. An integer scale uses nearest (crisp
    // pixels), any other scale bilinear.
    const double scale = std::min(double(extent_.width) / width, double(extent_.height) / height);
    const auto dw = static_cast<std::int32_t>(width * scale + 0.5), dh = static_cast<std::int32_t>(height * scale + 0.5);
    const std::int32_t x0 = (static_cast<std::int32_t>(extent_.width) - dw) / 2;
    const std::int32_t y0 = (static_cast<std::int32_t>(extent_.height) - dh) / 2;
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {static_cast<std::int32_t>(width), static_cast<std::int32_t>(height), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[0] = {x0, y0, 0};
    blit.dstOffsets[1] = {x0 + dw, y0 + dh, 1};
    const bool integer = scale == static_cast<double>(static_cast<int>(scale));
    vkCmdBlitImage(c, source_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                   &blit, integer ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);
  }
  if (imgui_) {
    imageBarrier(c, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                 VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                 transfer, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT);
    VkRenderPassBeginInfo rb{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rb.renderPass = renderPass_;
    rb.framebuffer = t.framebuffer;
    rb.renderArea = {{0, 0}, extent_};
    vkCmdBeginRenderPass(c, &rb, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), c);
    vkCmdEndRenderPass(c);  // -> TRANSFER_SRC_OPTIMAL
  } else {
    imageBarrier(c, t.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                 VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, transfer, transfer);
  }
  const bool shoot = screenshot != nullptr && readbackSupported_;
  if (shoot) {
    if (auto s = ensureBuffer(readback_, VkDeviceSize{extent_.width} * extent_.height * 4); !s) return s;
    VkBufferImageCopy back{};
    back.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    back.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyImageToBuffer(c, t.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.buffer, 1, &back);
  }
  if (finalLayout() != VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL) {
    imageBarrier(c, t.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, finalLayout(),
                 VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, 0,
                 transfer | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
  }
  VK_CHECK(vkEndCommandBuffer(c));
  const VkPipelineStageFlags waitStage = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.waitSemaphoreCount = waitAcquired ? 1 : 0;
  si.pWaitSemaphores = &f.acquired;
  si.pWaitDstStageMask = &waitStage;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &c;
  si.signalSemaphoreCount = waitAcquired ? 1 : 0;
  si.pSignalSemaphores = &t.rendered;
  VK_CHECK(vkQueueSubmit(queue_, 1, &si, f.fence));
  t.lastUse = f.fence;
  ++frameNumber_;
  r = presentTarget(index, waitAcquired);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) {
    targetStale_ = true;
  } else if (r != VK_SUCCESS) {
    return render_gpu::vkError(r, "vkQueuePresentKHR");
  }
  times_.recordMs = msSince(start) - times_.uploadMs - times_.waitMs;

  if (screenshot != nullptr) {
    if (!shoot) return environmentError("play: this surface's images cannot be read back (no TRANSFER_SRC usage)");
    VK_CHECK(vkWaitForFences(device_, 1, &f.fence, VK_TRUE, UINT64_MAX));
    const std::size_t n = std::size_t{extent_.width} * extent_.height;
    screenshot->resize(n * 3);
    const auto* in = static_cast<const std::uint8_t*>(readback_.mapped);
    for (std::size_t i = 0; i < n; ++i) {
      (*screenshot)[3 * i + 0] = in[4 * i + (bgra ? 2 : 0)];
      (*screenshot)[3 * i + 1] = in[4 * i + 1];
      (*screenshot)[3 * i + 2] = in[4 * i + (bgra ? 0 : 2)];
    }
    *shotWidth = extent_.width;
    *shotHeight = extent_.height;
  }
  return success();
}

}  // namespace rad::play
