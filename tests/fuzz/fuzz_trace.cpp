// tests/fuzz/fuzz_trace.cpp — libFuzzer target for the trace reader: decoding, keyframes, and replaying what decodes.
//
// Half the inputs (first byte odd) have their checksums repaired first (repair.h), to reach the payload decoders.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "replay/replay.h"
#include "repair.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  if (data[0] & 1u) rad::fuzz::repairChecksums(bytes, {48, 32, 40});
  auto trace = rad::replay::decodeTrace(bytes, "fuzz");
  if (!trace) return 0;
  for (const auto& k : trace->keyframes) (void)rad::replay::decodeKeyframe(k, "fuzz");
  // Replaying is bounded: the hash chunk is 20 bytes a tick, so a decoded trace has at most size/20 ticks.
  (void)rad::replay::verify(*trace);
  if (!trace->keyframes.empty()) (void)rad::replay::stateAt(*trace, trace->keyframes.back().tick);
  return 0;
}
