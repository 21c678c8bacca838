// render_gpu/gpu_context.cpp — instance and device setup, device listing and choice, buffers.
//
//   Instance ......... Vulkan 1.1; the Khronos validation layer and a debug messenger when RADIANCE_VK_VALIDATION=1
//   Devices .......... properties, driver and float controls for `radiance devices`
//   Choice ........... --device by index, UUID or name; otherwise a real GPU first, lavapipe (CPU) last
//   Buffers .......... storage buffers: device-local, host-visible for readback, or uploads (device-local where mapped)
#include "gpu_context.h"

#include "base/text.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace rad::render_gpu {

const char* vkResultName(VkResult r) {
  switch (r) {
    case VK_SUCCESS: return "VK_SUCCESS";
    case VK_NOT_READY: return "VK_NOT_READY";
    case VK_TIMEOUT: return "VK_TIMEOUT";
    case VK_INCOMPLETE: return "VK_INCOMPLETE";
    case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
    case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
    case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
    case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
    case VK_ERROR_MEMORY_MAP_FAILED: return "VK_ERROR_MEMORY_MAP_FAILED";
    case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
    case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
    case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
    case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
    case VK_ERROR_TOO_MANY_OBJECTS: return "VK_ERROR_TOO_MANY_OBJECTS";
    case VK_ERROR_FORMAT_NOT_SUPPORTED: return "VK_ERROR_FORMAT_NOT_SUPPORTED";
    case VK_ERROR_OUT_OF_POOL_MEMORY: return "VK_ERROR_OUT_OF_POOL_MEMORY";
    default: return "VK_ERROR_UNKNOWN";
  }
}

Error vkError(VkResult r, const char* call) {
  if (r == VK_ERROR_DEVICE_LOST) {
    return environmentError(fmt::format("the GPU was lost (VK_ERROR_DEVICE_LOST) in {}: the driver reset it, perhaps "
                                        "a watchdog; try a smaller --size or fewer --steps", call));
  }
  return environmentError(fmt::format("Vulkan call failed: {} returned {}", call, vkResultName(r)));
}

bool validationRequested() {
  const char* v = std::getenv("RADIANCE_VK_VALIDATION");
  return v != nullptr && std::strcmp(v, "0") != 0 && *v != '\0';
}

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    auto* sink = static_cast<ValidationSink*>(user);
    sink->messages.fetch_add(1);
    std::fprintf(stderr, "radiance: Vulkan validation (%s): %s\n", sink->source, data->pMessage);
  }
  return VK_FALSE;
}

}  // namespace

Result<bool> enableValidation(std::vector<const char*>& layers, std::vector<const char*>& extensions) {
  if (!validationRequested()) return false;
  std::uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> available(n);
  vkEnumerateInstanceLayerProperties(&n, available.data());
  const bool present = std::any_of(available.begin(), available.end(), [](const VkLayerProperties& l) {
    return std::strcmp(l.layerName, "VK_LAYER_KHRONOS_validation") == 0;
  });
  if (!present) {
    return environmentError("RADIANCE_VK_VALIDATION is set but VK_LAYER_KHRONOS_validation is not installed "
                            "(Debian: vulkan-validationlayers)");
  }
  layers.push_back("VK_LAYER_KHRONOS_validation");
  extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  return true;
}

Status createValidationMessenger(VkInstance instance, ValidationSink& sink, VkDebugUtilsMessengerEXT& messenger) {
  VkDebugUtilsMessengerCreateInfoEXT m{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  m.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  m.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                  VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  m.pfnUserCallback = onValidationMessage;
  m.pUserData = &sink;
  auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
  if (create != nullptr) VK_CHECK(create(instance, &m, nullptr, &messenger));
  return success();
}

namespace {

// ---- Instance ----------------------------------------------------------------------------------------------------


constexpr std::uint32_t kInstanceApiVersion = VK_API_VERSION_1_1;

struct InstanceSetup {
  VkInstance instance = VK_NULL_HANDLE;
  bool validation = false;
};

Result<InstanceSetup> createInstance() {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "radiance";
  app.applicationVersion = VK_MAKE_VERSION(0, 1, 0);
  app.pEngineName = "radiance";
  app.apiVersion = kInstanceApiVersion;
  std::vector<const char*> layers, extensions;
  InstanceSetup setup;
  auto validation = enableValidation(layers, extensions);
  if (!validation) return validation.error();
  setup.validation = *validation;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  const VkResult r = vkCreateInstance(&info, nullptr, &setup.instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED) {
    return environmentError(fmt::format("no Vulkan driver could be loaded ({}); install mesa-vulkan-drivers for "
                                        "lavapipe, or check VK_ICD_FILENAMES / VK_DRIVER_FILES", vkResultName(r)));
  }
  VK_CHECK(r);
  return setup;
}

// ---- Devices -----------------------------------------------------------------------------------------------------

std::string versionText(std::uint32_t v) {
  return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(v), VK_API_VERSION_MINOR(v), VK_API_VERSION_PATCH(v));
}

const char* typeName(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

bool hasDeviceExtension(VkPhysicalDevice pd, const char* name) {
  std::uint32_t n = 0;
  if (vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> all(n);
  if (vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, all.data()) != VK_SUCCESS) return false;
  return std::any_of(all.begin(), all.end(), [name](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

DeviceInfo describe(VkPhysicalDevice pd, std::uint32_t index) {
  VkPhysicalDeviceProperties props{};
  vkGetPhysicalDeviceProperties(pd, &props);
  DeviceInfo d;
  d.index = index;
  d.name = props.deviceName;
  d.type = typeName(props.deviceType);
  d.apiVersion = versionText(props.apiVersion);
  d.driverVersion = fmt::format("{:#x}", props.driverVersion);
  d.vendorId = props.vendorID;
  d.deviceId = props.deviceID;
  d.timestamps = props.limits.timestampComputeAndGraphics == VK_TRUE;
  d.timestampPeriodNs = props.limits.timestampPeriod;
  d.maxStorageBufferRange = props.limits.maxStorageBufferRange;
  if (hasDeviceExtension(pd, VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME)) {
    VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR pe{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f2.pNext = &pe;
    vkGetPhysicalDeviceFeatures2(pd, &f2);
    d.kernelStatistics = pe.pipelineExecutableInfo == VK_TRUE;
  }

  VkPhysicalDeviceIDProperties id{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ID_PROPERTIES};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceFloatControlsProperties fc{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FLOAT_CONTROLS_PROPERTIES};
  id.pNext = &subgroup;
  // Driver and float-control properties are Vulkan 1.2 core; ask only where the device has them (float controls also
  // through VK_KHR_shader_float_controls on a 1.1 device: the same structure).
  const bool v12 = props.apiVersion >= VK_API_VERSION_1_2;
  const bool fcExtension = !v12 && hasDeviceExtension(pd, VK_KHR_SHADER_FLOAT_CONTROLS_EXTENSION_NAME);
  if (v12) {
    subgroup.pNext = &driver;
    driver.pNext = &fc;
  } else if (fcExtension) {
    subgroup.pNext = &fc;
  }
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  p2.pNext = &id;
  vkGetPhysicalDeviceProperties2(pd, &p2);
  for (std::uint8_t byte : id.deviceUUID) d.uuid += fmt::format("{:02x}", byte);
  d.runs = std::any_of(std::begin(id.deviceUUID), std::end(id.deviceUUID), [](std::uint8_t b) { return b != 0; });
  d.subgroupSize = subgroup.subgroupSize;
  if (v12) {
    d.driverName = driver.driverName;
    d.driverInfo = driver.driverInfo;
  }
  if (v12 || fcExtension) {
    d.floatControlsKnown = true;
    d.denormPreserveFloat32 = fc.shaderDenormPreserveFloat32 == VK_TRUE;
    d.denormFlushToZeroFloat32 = fc.shaderDenormFlushToZeroFloat32 == VK_TRUE;
    d.roundingModeRteFloat32 = fc.shaderRoundingModeRTEFloat32 == VK_TRUE;
    d.signedZeroInfNanPreserveFloat32 = fc.shaderSignedZeroInfNanPreserveFloat32 == VK_TRUE;
  }
  return d;
}

Result<std::vector<VkPhysicalDevice>> physicalDevices(VkInstance instance) {
  std::uint32_t n = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
  std::vector<VkPhysicalDevice> devices(n);
  VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, devices.data()));
  if (devices.empty()) {
    return environmentError("no Vulkan device found; install mesa-vulkan-drivers for lavapipe (a CPU device), or "
                            "check VK_ICD_FILENAMES / VK_DRIVER_FILES");
  }
  return devices;
}

// ---- Choice ------------------------------------------------------------------------------------------------------

Result<std::uint32_t> chooseDevice(const std::vector<DeviceInfo>& devices, const std::string& spec) {
  if (spec.empty()) {
    // A real GPU where present: discrete, then integrated, then virtual; the CPU (lavapipe) last; never a null device.
    for (const char* type : {"discrete", "integrated", "virtual", "other", "cpu"}) {
      for (const DeviceInfo& d : devices) {
        if (d.type == type && d.runs) return d.index;
      }
    }
    return 0u;
  }
  if (std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c); }) && spec.size() < 4) {
    const auto index = static_cast<std::uint32_t>(std::stoul(spec));
    if (index < devices.size()) return index;
    return badInput(fmt::format("no Vulkan device {} (there are {}; see `radiance devices`)", index, devices.size()));
  }
  const std::string wanted = lowercase(spec);
  std::string uuid = wanted;
  uuid.erase(std::remove(uuid.begin(), uuid.end(), '-'), uuid.end());
  for (const DeviceInfo& d : devices) {
    if (d.uuid == uuid) return d.index;
  }
  for (const DeviceInfo& d : devices) {
    if (lowercase(d.name).find(wanted) != std::string::npos) return d.index;
  }
  return badInput(fmt::format("no Vulkan device matches '{}' (by index, UUID or name; see `radiance devices`)", spec));
}

}  // namespace

Status strictModeAllowed(const DeviceInfo& d) {
  if (d.roundingModeRteFloat32) return success();
  return environmentError(fmt::format(
      "{} cannot guarantee round-to-nearest-even float32 arithmetic in shaders (shaderRoundingModeRTEFloat32 is {}), "
      "so strict mode cannot be bit-identical to the CPU reference on it; use --mode fast, or another device "
      "(see `radiance devices`)", d.name, d.floatControlsKnown ? "false" : "not reported: no Vulkan 1.2 or VK_KHR_shader_float_controls"));
}

Result<std::vector<DeviceInfo>> listDevices() {
  auto setup = createInstance();
  if (!setup) return setup.error();
  auto devices = physicalDevices(setup->instance);
  std::vector<DeviceInfo> out;
  if (devices) {
    for (std::uint32_t i = 0; i < devices->size(); ++i) out.push_back(describe((*devices)[i], i));
  }
  vkDestroyInstance(setup->instance, nullptr);
  if (!devices) return devices.error();
  return out;
}

Result<std::unique_ptr<GpuContext>> GpuContext::create(const std::string& deviceSpec) {
  std::unique_ptr<GpuContext> ctx(new GpuContext());
  auto setup = createInstance();
  if (!setup) return setup.error();
  ctx->instance_ = setup->instance;
  if (setup->validation) {
    if (auto m = createValidationMessenger(ctx->instance_, ctx->validation, ctx->messenger_); !m) return m.error();
  }
  auto devices = physicalDevices(ctx->instance_);
  if (!devices) return devices.error();
  std::vector<DeviceInfo> infos;
  for (std::uint32_t i = 0; i < devices->size(); ++i) infos.push_back(describe((*devices)[i], i));
  auto chosen = chooseDevice(infos, deviceSpec);
  if (!chosen) return chosen.error();
  ctx->physical_ = (*devices)[*chosen];
  ctx->info = infos[*chosen];
  VkPhysicalDeviceProperties props{};
  vkGetPhysicalDeviceProperties(ctx->physical_, &props);
  ctx->limits = props.limits;
  if (props.apiVersion < VK_API_VERSION_1_1) {
    return environmentError(fmt::format("{} supports Vulkan {} only; Radiance needs 1.1", ctx->info.name, ctx->info.apiVersion));
  }
  vkGetPhysicalDeviceMemoryProperties(ctx->physical_, &ctx->memory_);

  std::uint32_t nq = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical_, &nq, nullptr);
  std::vector<VkQueueFamilyProperties> families(nq);
  vkGetPhysicalDeviceQueueFamilyProperties(ctx->physical_, &nq, families.data());
  bool found = false;
  for (std::uint32_t i = 0; i < nq && !found; ++i) {
    if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && families[i].timestampValidBits > 0) {
      ctx->queueFamily = i;
      found = true;
    }
  }
  if (!found) return environmentError(fmt::format("{} has no compute queue with timestamps", ctx->info.name));
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  q.queueFamilyIndex = ctx->queueFamily;
  q.queueCount = 1;
  q.pQueuePriorities = &priority;
  VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  di.queueCreateInfoCount = 1;
  di.pQueueCreateInfos = &q;
  // Strict kernels (and the physics kernel) declare RoundingModeRTE, a SPV_KHR_float_controls capability. It is core
  // from Vulkan 1.2, but the version that counts is the lower of the instance's (kInstanceApiVersion, 1.1) and the
  // device's; below 1.2 the device extension must be enabled wherever it exists.
  std::vector<const char*> deviceExtensions;
  if (std::min(kInstanceApiVersion, props.apiVersion) < VK_API_VERSION_1_2 &&
      hasDeviceExtension(ctx->physical_, VK_KHR_SHADER_FLOAT_CONTROLS_EXTENSION_NAME)) {
    deviceExtensions.push_back(VK_KHR_SHADER_FLOAT_CONTROLS_EXTENSION_NAME);
  }
  // Kernel statistics for `render --profile`, where the driver offers them.
  VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR executableInfo{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
  if (ctx->info.kernelStatistics) {
    deviceExtensions.push_back(VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME);
    executableInfo.pipelineExecutableInfo = VK_TRUE;
    di.pNext = &executableInfo;
  }
  di.enabledExtensionCount = static_cast<std::uint32_t>(deviceExtensions.size());
  di.ppEnabledExtensionNames = deviceExtensions.data();
  VK_CHECK(vkCreateDevice(ctx->physical_, &di, nullptr, &ctx->device));
  vkGetDeviceQueue(ctx->device, ctx->queueFamily, 0, &ctx->queue);
  return ctx;
}

GpuContext::~GpuContext() {
  // No wait for the queue here: its one user, the renderer, waits before it frees what the queue may still read,
  // and one that only compiled kernels submitted nothing (a driver's null device cannot even wait).
  if (device != VK_NULL_HANDLE) vkDestroyDevice(device, nullptr);
  if (messenger_ != VK_NULL_HANDLE) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy != nullptr) destroy(instance_, messenger_, nullptr);
  }
  if (instance_ != VK_NULL_HANDLE) vkDestroyInstance(instance_, nullptr);
}

// ---- Buffers -----------------------------------------------------------------------------------------------------

Result<Buffer> GpuContext::createBuffer(VkDeviceSize size, Memory where) {
  Buffer b;
  b.size = size;
  VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bi.size = size;
  bi.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VK_CHECK(vkCreateBuffer(device, &bi, nullptr, &b.buffer));
  VkMemoryRequirements req{};
  vkGetBufferMemoryRequirements(device, b.buffer, &req);
  const bool mapped = where != Memory::Device;
  const VkMemoryPropertyFlags visible = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  const VkMemoryPropertyFlags need = mapped ? visible : VkMemoryPropertyFlags{VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT};
  // Readback from uncached (write-combined) memory is slow on the CPU: prefer cached host memory. Uploads go the
  // other way: the CPU only writes them, the GPU reads them billions of times a second.
  VkMemoryPropertyFlags prefer = need;
  if (where == Memory::Host) prefer = need | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
  if (where == Memory::Upload) prefer = need | VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  std::uint32_t type = UINT32_MAX;
  for (VkMemoryPropertyFlags want : {prefer, need}) {
    for (std::uint32_t i = 0; i < memory_.memoryTypeCount && type == UINT32_MAX; ++i) {
      if ((req.memoryTypeBits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & want) == want) type = i;
    }
  }
  if (type == UINT32_MAX) {
    vkDestroyBuffer(device, b.buffer, nullptr);
    return environmentError(fmt::format("{} has no {} memory for a buffer", info.name, mapped ? "host-visible coherent" : "device-local"));
  }
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = req.size;
  ai.memoryTypeIndex = type;
  if (const VkResult r = vkAllocateMemory(device, &ai, nullptr, &b.memory); r != VK_SUCCESS) {
    vkDestroyBuffer(device, b.buffer, nullptr);
    return vkError(r, "vkAllocateMemory");
  }
  VK_CHECK(vkBindBufferMemory(device, b.buffer, b.memory, 0));
  if (mapped) VK_CHECK(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
  return b;
}

void GpuContext::destroyBuffer(Buffer& b) {
  if (b.memory != VK_NULL_HANDLE) vkFreeMemory(device, b.memory, nullptr);
  if (b.buffer != VK_NULL_HANDLE) vkDestroyBuffer(device, b.buffer, nullptr);
  b = Buffer{};
}

}  // namespace rad::render_gpu
