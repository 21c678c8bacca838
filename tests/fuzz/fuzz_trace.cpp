// tests/fuzz/fuzz_trace.cpp — libFuzzer target for the trace reader: decoding, keyframes, and replaying what decodes.
//
// Checksums stop almost every mutation at the first chunk, so half the inputs (first byte odd) are "repaired" first:
// file size and every checksum rewritten to match. That lets the fuzzer reach the payload decoders behind them.
#include <xxhash.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "replay/replay.h"

namespace {

std::uint64_t readU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  std::memcpy(&v, p, 8);
  return v;
}
void writeU64(std::uint8_t* p, std::uint64_t v) { std::memcpy(p, &v, 8); }

void repairChecksums(std::vector<std::uint8_t>& b) {
  if (b.size() < 48) return;
  writeU64(b.data() + 32, b.size());
  writeU64(b.data() + 40, XXH3_64bits(b.data(), 40));
  std::size_t at = 48;
  while (b.size() - at >= 24) {
    const std::uint64_t length = readU64(b.data() + at + 8);
    if (length > b.size() - at - 24) return;
    const std::size_t end = at + 16 + static_cast<std::size_t>(length);
    writeU64(b.data() + end, XXH3_64bits(b.data() + at, end - at));
    at = end + 8;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  if (data[0] & 1u) repairChecksums(bytes);
  auto trace = rad::replay::decodeTrace(bytes, "fuzz");
  if (!trace) return 0;
  for (const auto& k : trace->keyframes) (void)rad::replay::decodeKeyframe(k, "fuzz");
  // Replaying is bounded: the hash chunk is 20 bytes a tick, so a decoded trace has at most size/20 ticks.
  (void)rad::replay::verify(*trace);
  if (!trace->keyframes.empty()) (void)rad::replay::stateAt(*trace, trace->keyframes.back().tick);
  return 0;
}
