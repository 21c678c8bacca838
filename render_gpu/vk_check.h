// render_gpu/vk_check.h — the one helper every Vulkan call goes through. A failing call becomes an Error with exit
// status 3 (environment) that names the call and the VkResult; device loss says so plainly. Public, so that every
// Vulkan host in Radiance (the renderer and the play window's presenters) checks its calls the same way.
#pragma once
#include <vulkan/vulkan.h>

// `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}` (sType set, every other member zero) is the idiom of Vulkan code, not a
// forgotten field; -Wextra would flag each one.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include <string>

#include "base/result.h"

namespace rad::render_gpu {

const char* vkResultName(VkResult r);
Error vkError(VkResult r, const char* call);

}  // namespace rad::render_gpu

// For functions returning Status or Result<T>.
#define VK_CHECK(call)                                                  \
  do {                                                                  \
    const VkResult vkCheckResult_ = (call);                             \
    if (vkCheckResult_ != VK_SUCCESS) return ::rad::render_gpu::vkError(vkCheckResult_, #call); \
  } while (0)
