// tests/fuzz/fuzz_script.cpp — libFuzzer target for the input-script parser.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "replay/replay.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)rad::replay::parseScript(text, "fuzz", 2400);
  return 0;
}
