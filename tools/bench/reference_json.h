// tools/bench/reference_json.h — internal to the bench component: the deterministic benchmark's part of the result
// files (reference.h), for results.cpp.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "bench.h"

namespace rad::bench {

// "strict_frames": the check of the reference list and every frame's hashes (strict mode only).
nlohmann::json referenceJson(const BenchResult& r);
// "; verified: 400 of 400 frames bit-identical to the reference (...)" to follow the sampled verification's text;
// empty in fast mode.
std::string referenceText(const BenchResult& r);

}  // namespace rad::bench
