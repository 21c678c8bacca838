// tests/test_paths.h — where the tests find the shipped traces and the `radiance` binary (set by CMake), and a loader.
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "replay/replay.h"

namespace rad::test {
inline std::string tracesDir() { return RADIANCE_TRACES_DIR; }
inline std::string radianceBinary() { return RADIANCE_BINARY; }
inline std::string tracePath(const std::string& name) { return tracesDir() + "/" + name; }

// A shipped trace, or an empty one (with a test failure) when it does not read.
inline replay::Trace loadTrace(const std::string& name) {
  auto t = replay::readTraceFile(tracePath(name));
  EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error().message);
  return t.ok() ? std::move(t).value() : replay::Trace{};
}
}  // namespace rad::test
