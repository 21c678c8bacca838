// tools/cmd_devices.cpp — `radiance devices [--json]`: every Vulkan device, with what strict mode cares about.
#include <nlohmann/json.hpp>

#include "cli.h"
#include "render_gpu/render_gpu.h"

namespace rad::cli {
namespace {

nlohmann::json deviceJson(const render_gpu::DeviceInfo& d) {
  nlohmann::json fc = nullptr;
  if (d.floatControlsKnown) {
    fc = {{"shaderDenormPreserveFloat32", d.denormPreserveFloat32},
          {"shaderDenormFlushToZeroFloat32", d.denormFlushToZeroFloat32},
          {"shaderRoundingModeRTEFloat32", d.roundingModeRteFloat32},
          {"shaderSignedZeroInfNanPreserveFloat32", d.signedZeroInfNanPreserveFloat32}};
  }
  return {{"index", d.index}, {"name", d.name}, {"type", d.type}, {"driver", d.driverName}, {"driver_info", d.driverInfo},
          {"driver_version", d.driverVersion}, {"vulkan", d.apiVersion}, {"uuid", d.uuid},
          {"vendor_id", d.vendorId}, {"device_id", d.deviceId},  // numbers, as in a bug report's manifest
          {"subgroup_size", d.subgroupSize}, {"timestamps", d.timestamps}, {"timestamp_period_ns", d.timestampPeriodNs},
          {"kernel_statistics", d.kernelStatistics},
          {"max_storage_buffer_range", d.maxStorageBufferRange}, {"float_controls", fc}};
}

Exit runDevices(bool asJson) {
  auto devices = render_gpu::listDevices();
  if (!devices) return report(devices.error());
  if (asJson) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& d : *devices) all.push_back(deviceJson(d));
    fmt::print("{}\n", all.dump(2));
    return Exit::Ok;
  }
  for (const auto& d : *devices) {
    fmt::print("[{}] {} ({}), Vulkan {}, driver {} {}\n", d.index, d.name, d.type, d.apiVersion, d.driverName, d.driverInfo);
    fmt::print("    uuid {}, subgroup {}, timestamps {}, kernel statistics {}\n", d.uuid, d.subgroupSize,
               d.timestamps ? "yes" : "no", d.kernelStatistics ? "yes" : "no");
    // Strict mode needs it (render_gpu::strictModeAllowed): its kernels declare RoundingModeRTE 32.
    fmt::print("    rounding RTE: {}{}\n", d.roundingModeRteFloat32 ? "yes" : "no",
               d.roundingModeRteFloat32 ? "" : " (strict mode refused on this device)");
    if (d.floatControlsKnown) {
      fmt::print("    float32: denorm preserve {}, denorm flush {}, signed-zero/inf/nan preserve {}\n",
                 d.denormPreserveFloat32, d.denormFlushToZeroFloat32, d.signedZeroInfNanPreserveFloat32);
    }
  }
  return Exit::Ok;
}

}  // namespace

void addDevicesCommand(CLI::App& app, Runner& run) {
  auto asJson = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("devices", "List Vulkan devices with type, driver, Vulkan version and float controls");
  cmd->footer(exitStatuses());
  cmd->add_flag("--json", *asJson, "Print JSON");
  cmd->callback([&run, asJson] { run = [asJson] { return runDevices(*asJson); }; });
}

}  // namespace rad::cli
