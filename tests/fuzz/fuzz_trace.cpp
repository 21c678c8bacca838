// tests/fuzz/fuzz_trace.cpp — libFuzzer target for the trace reader: decoding, keyframes, and replaying what decodes.
#include <cstddef>
#include <cstdint>

#include "replay/replay.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto trace = rad::replay::decodeTrace({data, size}, "fuzz");
  if (!trace) return 0;
  for (const auto& k : trace->keyframes) (void)rad::replay::decodeKeyframe(k, "fuzz");
  // Replaying is bounded: the hash chunk is 20 bytes a tick, so a decoded trace has at most size/20 ticks.
  (void)rad::replay::verify(*trace);
  if (!trace->keyframes.empty()) (void)rad::replay::stateAt(*trace, trace->keyframes.back().tick);
  return 0;
}
