// render_gpu/vk_check.h — the one helper every Vulkan call goes through. A failing call becomes an Error with exit
// status 3 (environment) that names the call and the VkResult; device loss says so plainly. Public, so that every
// Vulkan host in Radiance (the renderer and the play window's presenters) checks its calls the same way.
#pragma once
#include <vulkan/vulkan.h>

// `VkFooInfo info{VK_STRUCTURE_TYPE_FOO}` (sType set, every other member zero) is the idiom of Vulkan code, not a
// forgotten field; -Wextra would flag each one.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "base/result.h"

namespace rad::render_gpu {

const char* vkResultName(VkResult r);
Error vkError(VkResult r, const char* call);

// ---- Validation (every Vulkan instance in Radiance: the renderer's and the presenters') ----------------------------

// RADIANCE_VK_VALIDATION set to anything but "" or "0" asks for the Khronos validation layer.
bool validationRequested();

// For an instance about to be created: when validation is requested, adds the Khronos layer and VK_EXT_debug_utils to
// the lists and returns true; an error (exit 3) when it is requested but the layer is not installed; false otherwise.
Result<bool> enableValidation(std::vector<const char*>& layers, std::vector<const char*>& extensions);

// Where one instance's validation warnings and errors go: counted (tests assert none) and printed to stderr,
// prefixed "radiance: Vulkan validation (<source>): ".
struct ValidationSink {
  std::atomic<std::uint32_t> messages{0};
  const char* source = "";
};

// A debug messenger on `instance` (created with VK_EXT_debug_utils) that reports warnings and errors to `sink`,
// which must outlive it. Leaves `messenger` null where the loader lacks the entry point.
Status createValidationMessenger(VkInstance instance, ValidationSink& sink, VkDebugUtilsMessengerEXT& messenger);

}  // namespace rad::render_gpu

// For functions returning Status or Result<T>.
#define VK_CHECK(call)                                                  \
  do {                                                                  \
    const VkResult vkCheckResult_ = (call);                             \
    if (vkCheckResult_ != VK_SUCCESS) return ::rad::render_gpu::vkError(vkCheckResult_, #call); \
  } while (0)
