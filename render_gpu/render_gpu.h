// render_gpu/render_gpu.h — the Vulkan compute back end: device discovery and the GPU implementation of
// frame::Renderer. Strict mode is bit-identical to the CPU reference; fast mode uses native arithmetic.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "frame/frame.h"

namespace rad::render_gpu {

struct DeviceInfo {
  std::uint32_t index = 0;
  std::string name;
  std::string type;  // discrete, integrated, virtual, cpu, other
  std::string driverName, driverInfo;
  std::string apiVersion, driverVersion;
  std::string uuid;  // 32 hex digits
  // False for a driver's null device, which compiles kernels but runs nothing (RADV's, made by RADV_FORCE_FAMILY, is
  // one; such a device reports no UUID): `radiance kernels` uses it, rendering refuses it, the default choice skips it.
  bool runs = true;
  std::uint32_t vendorId = 0, deviceId = 0;
  std::uint32_t subgroupSize = 0;
  // Float controls that matter for strict mode (VkPhysicalDeviceFloatControlsProperties, Vulkan 1.2).
  bool floatControlsKnown = false;
  bool denormPreserveFloat32 = false, denormFlushToZeroFloat32 = false;
  bool roundingModeRteFloat32 = false, signedZeroInfNanPreserveFloat32 = false;
  bool timestamps = false;
  // VK_KHR_pipeline_executable_properties: the driver reports statistics of the compiled kernels (registers, code
  // size; what each driver names), which `render --profile` prints.
  bool kernelStatistics = false;
  double timestampPeriodNs = 0.0;
  std::uint64_t maxStorageBufferRange = 0;
};

// Every Vulkan device the loader reports, in enumeration order. Exit status 3 when there is no Vulkan at all.
Result<std::vector<DeviceInfo>> listDevices();

// Whether strict mode may run on the device: the strict kernels declare RoundingModeRTE 32, which only a device with
// shaderRoundingModeRTEFloat32 guarantees. An environment error (exit status 3) with the reason otherwise.
Status strictModeAllowed(const DeviceInfo& device);

// The render kernel's workgroup shape (specialization constants): a knob for occupancy, never for the image.
struct Workgroup {
  std::uint32_t width = limits::kDefaultWorkgroupWidth, height = limits::kDefaultWorkgroupHeight;
  bool operator==(const Workgroup&) const = default;
};
// "WxH" with both sides powers of two within base/limits.h's bounds; a usage error (exit status 2) otherwise. The
// device's own limits are checked when the renderer starts.
Result<Workgroup> parseWorkgroup(const std::string& text);

struct GpuOptions {
  std::string device;  // index, UUID or part of the name; empty: a real GPU if present, else lavapipe
  Workgroup workgroup;
};

class GpuRenderer : public frame::Renderer {
 public:
  virtual const DeviceInfo& device() const = 0;
  // Validation-layer errors and warnings seen so far (RADIANCE_VK_VALIDATION=1 enables the layers).
  virtual std::uint32_t validationMessages() const = 0;
  // Ticks whose debris the GPU physics kernel stepped and the CPU sim confirmed (every frame with debris is checked:
  // a difference stops the render with exit status 1).
  virtual std::uint64_t physicsTicksVerified() const = 0;
};

Result<std::unique_ptr<GpuRenderer>> makeGpuRenderer(const GpuOptions& options);

// The render kernel as the device's driver compiles it, never run: its statistics (registers, code size, spills,
// as each driver names them) for each mode the device allows, with the savings and without. Compiling needs no
// working queue, so a driver's null device gives its own compiler's figures with no GPU present: RADV's
// (RADV_FORCE_FAMILY=navi21) measures a kernel change's registers and size for AMD's compiler on a machine without a
// GPU. An environment error (exit status 3) where the device reports no statistics.
struct CompiledKernel {
  frame::Accuracy accuracy = frame::Accuracy::Fast;
  std::uint32_t savings = 0;  // frame::savingsFor: the savings, or kNoSavings for the full workload
  std::vector<frame::KernelStatistic> statistics;
};
struct CompiledKernels {
  DeviceInfo device;  // the device chosen as for rendering (GpuOptions::device), null devices allowed
  std::vector<CompiledKernel> kernels;  // fast then strict (where allowed); each with the savings, then without
  std::string strictRefused;  // why the strict kernels are left out (strictModeAllowed); empty where they are not
};
Result<CompiledKernels> compileRenderKernels(const GpuOptions& options);

}  // namespace rad::render_gpu
