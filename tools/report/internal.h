// tools/report/internal.h — what the report component's sources share. Internal to tools/report/.
#pragma once
#include <nlohmann/json.hpp>

#include <string>

#include "report.h"

namespace rad::report {

// The manifest (RMAN chunk) as JSON: settings, build, device, trace summary and per-frame hashes.
nlohmann::json manifestObject(const Report& report);
std::string hex64(std::uint64_t v);  // "0x" + 16 hex digits
std::string base64(std::span<const std::uint8_t> bytes);

}  // namespace rad::report
