// tests/test_paths.h — where the tests find the shipped traces and the `radiance` binary (set by CMake).
#pragma once
#include <string>

namespace rad::test {
inline std::string tracesDir() { return RADIANCE_TRACES_DIR; }
inline std::string radianceBinary() { return RADIANCE_BINARY; }
inline std::string tracePath(const std::string& name) { return tracesDir() + "/" + name; }
}  // namespace rad::test
