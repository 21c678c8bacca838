// tools/cmd_devices.cpp — `radiance devices [--json]`: every Vulkan device, with what strict mode cares about;
// `radiance kernels [--device D] [--workgroup WxH] [--json]`: the render kernel as one device's driver compiles it
// (registers, code size, spills), never run.
#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "base/text.h"
#include "cli.h"
#include "render_args.h"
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
          {"kernel_statistics", d.kernelStatistics}, {"runs", d.runs},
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
    fmt::print("[{}] {} ({}), Vulkan {}, driver {} {}{}\n", d.index, d.name, d.type, d.apiVersion, d.driverName, d.driverInfo,
               d.runs ? "" : " (a null device: compiles kernels, runs nothing)");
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

std::string kernelName(const render_gpu::CompiledKernel& k) {
  return fmt::format("{}, {}", frame::accuracyName(k.accuracy), frame::effectsName(k.savings));
}

// One row per statistic, one column per kernel: the same driver names the same statistics for each of them.
void printKernelTable(const std::vector<render_gpu::CompiledKernel>& kernels) {
  std::vector<std::string> names;
  for (const auto& k : kernels) {
    for (const frame::KernelStatistic& st : k.statistics) {
      if (std::find(names.begin(), names.end(), st.name) == names.end()) names.push_back(st.name);
    }
  }
  const auto valueOf = [](const render_gpu::CompiledKernel& k, const std::string& name) {
    const auto it = std::find_if(k.statistics.begin(), k.statistics.end(), [&](const auto& st) { return st.name == name; });
    return it == k.statistics.end() ? std::string("-") : withoutControls(it->value);
  };
  const std::string header = "statistic";
  std::size_t nameWidth = header.size();
  for (const std::string& n : names) nameWidth = std::max(nameWidth, withoutControls(n).size());
  std::vector<std::size_t> widths;
  for (const auto& k : kernels) {
    std::size_t w = kernelName(k).size();
    for (const std::string& n : names) w = std::max(w, valueOf(k, n).size());
    widths.push_back(w);
  }
  fmt::print("{:<{}}", header, nameWidth);
  for (std::size_t i = 0; i < kernels.size(); ++i) fmt::print("  {:>{}}", kernelName(kernels[i]), widths[i]);
  fmt::print("\n");
  for (const std::string& n : names) {
    fmt::print("{:<{}}", withoutControls(n), nameWidth);
    for (std::size_t i = 0; i < kernels.size(); ++i) fmt::print("  {:>{}}", valueOf(kernels[i], n), widths[i]);
    fmt::print("\n");
  }
}

Exit runKernels(const std::string& device, const std::string& workgroup, bool asJson) {
  auto options = gpuOptions(device, workgroup);
  if (!options) return report(options.error());
  auto compiled = render_gpu::compileRenderKernels(*options);
  if (!compiled) return report(compiled.error());
  const render_gpu::DeviceInfo& d = compiled->device;
  const render_gpu::Workgroup& wg = options->workgroup;
  if (asJson) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& k : compiled->kernels) {
      nlohmann::json statistics = nlohmann::json::array();  // as render.json's kernel_statistics: the driver's order
      for (const frame::KernelStatistic& st : k.statistics) {
        statistics.push_back({{"name", st.name}, {"value", st.value}, {"description", st.description}});
      }
      all.push_back({{"mode", frame::accuracyName(k.accuracy)},
                     {"effects", frame::effectsName(k.savings)},
                     {"statistics", statistics}});
    }
    fmt::print("{}\n", nlohmann::json{{"device", deviceJson(d)},
                                      {"workgroup", fmt::format("{}x{}", wg.width, wg.height)},
                                      {"strict_refused", compiled->strictRefused.empty() ? nlohmann::json(nullptr) : nlohmann::json(compiled->strictRefused)},
                                      {"kernels", all}}.dump(2));
    return Exit::Ok;
  }
  fmt::print("The render kernel as {} ({} {}) compiled it, workgroup {}x{} (never run):\n", withoutControls(d.name),
             withoutControls(d.driverName), withoutControls(d.driverInfo), wg.width, wg.height);
  printKernelTable(compiled->kernels);
  if (!compiled->strictRefused.empty()) fmt::print("No strict kernels: {}\n", compiled->strictRefused);
  return Exit::Ok;
}

}  // namespace

void addKernelsCommand(CLI::App& app, Runner& run) {
  struct Args {
    std::string device, workgroup;
    bool asJson = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "kernels",
      "Compile the render kernel on a device, never running it, and print what its driver reports of the code: "
      "registers, size, spills, per mode and workload");
  cmd->footer(
      "A driver's null device gives its own compiler's figures with no GPU present: RADV_FORCE_FAMILY=navi21 radiance "
      "kernels --device RADV compiles for an AMD RDNA2 GPU with Mesa's RADV, which measures a kernel change's registers "
      "and size for AMD's compiler on a machine without a GPU.\n\n" +
      exitStatuses({}, "3 also: the device reports no kernel statistics (`radiance devices` says which do)."));
  cmd->add_option("--device", a->device, "GPU device: index, name or UUID (see `radiance devices`)");
  addWorkgroupOption(cmd, a->workgroup);
  cmd->add_flag("--json", a->asJson, "Print JSON");
  cmd->callback([&run, a] { run = [a] { return runKernels(a->device, a->workgroup, a->asJson); }; });
}

void addDevicesCommand(CLI::App& app, Runner& run) {
  auto asJson = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("devices", "List Vulkan devices with type, driver, Vulkan version and float controls");
  cmd->footer(exitStatuses());
  cmd->add_flag("--json", *asJson, "Print JSON");
  cmd->callback([&run, asJson] { run = [asJson] { return runDevices(*asJson); }; });
}

}  // namespace rad::cli
