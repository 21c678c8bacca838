// tests/fuzz/repair.h — makes a mutated container's checksums true again, so that a fuzzer gets past them.
//
// Checksums stop almost every mutation at the first chunk. Both containers (.rtrace, .rreport) end their header with
// the file size and the header's own XXH3 and frame their chunks alike (replay/chunks.h), so rewriting the size, the
// header checksum and every chunk checksum to match lets the fuzzer reach the payload decoders behind them.
#ifndef RADIANCE_TESTS_FUZZ_REPAIR_H
#define RADIANCE_TESTS_FUZZ_REPAIR_H

#include <xxhash.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace rad::fuzz {

struct HeaderLayout {
  std::size_t size;        // bytes before the first chunk
  std::size_t fileSizeAt;  // where the header holds the file size (u64)
  std::size_t checksumAt;  // where it holds the XXH3 of the bytes before this field (u64)
};

inline void repairChecksums(std::vector<std::uint8_t>& b, HeaderLayout h) {
  auto readU64 = [&](std::size_t at) {
    std::uint64_t v = 0;
    std::memcpy(&v, b.data() + at, 8);
    return v;
  };
  auto writeU64 = [&](std::size_t at, std::uint64_t v) { std::memcpy(b.data() + at, &v, 8); };
  if (b.size() < h.size) return;
  writeU64(h.fileSizeAt, b.size());
  writeU64(h.checksumAt, XXH3_64bits(b.data(), h.checksumAt));
  std::size_t at = h.size;
  while (b.size() - at >= 24) {
    const std::uint64_t length = readU64(at + 8);
    if (length > b.size() - at - 24) return;
    const std::size_t end = at + 16 + static_cast<std::size_t>(length);
    writeU64(end, XXH3_64bits(b.data() + at, end - at));
    at = end + 8;
  }
}

}  // namespace rad::fuzz

#endif
