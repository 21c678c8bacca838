// render_gpu/gpu_context.h — a Vulkan instance, the chosen physical device, a logical device with one compute queue,
// and buffer helpers. Internal to render_gpu/.
#pragma once
#include <vulkan/vulkan.h>

#include <atomic>
#include <memory>
#include <string>

#include "render_gpu.h"
#include "vk_check.h"

namespace rad::render_gpu {

// Where a buffer lives: Device (GPU-only data: fastest for the kernels), Host (read back by the CPU: host-visible,
// coherent, cached where the device offers it, persistently mapped) or Upload (written by the CPU every frame and
// read by every invocation of the render kernel: host-visible and coherent, in device-local memory where the device
// has such a type, so that the kernel's reads never cross the bus; persistently mapped).
enum class Memory { Device, Host, Upload };

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // Host and Upload buffers only
};

class GpuContext {
 public:
  static Result<std::unique_ptr<GpuContext>> create(const std::string& deviceSpec);
  ~GpuContext();
  GpuContext(const GpuContext&) = delete;
  GpuContext& operator=(const GpuContext&) = delete;

  // Storage buffers that can also be copied from and to.
  Result<Buffer> createBuffer(VkDeviceSize size, Memory where);
  void destroyBuffer(Buffer& b);

  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t queueFamily = 0;
  DeviceInfo info;
  VkPhysicalDeviceLimits limits{};
  ValidationSink validation{{0}, "renderer"};

 private:
  GpuContext() = default;
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceMemoryProperties memory_{};
};

}  // namespace rad::render_gpu
