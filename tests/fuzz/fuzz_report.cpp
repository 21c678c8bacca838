// tests/fuzz/fuzz_report.cpp — libFuzzer target for the bug-report reader (docs/REPORT_FORMAT.md): the container, the
// manifest, the embedded trace, the frame PNGs; what decodes is then replayed and summarised.
//
// Checksums stop almost every mutation at the first chunk, so half the inputs (first byte odd) are "repaired" first:
// file size, header checksum and every chunk checksum rewritten to match, which lets the fuzzer reach the manifest's
// JSON, the trace decoder and libpng behind them.
#include <xxhash.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "tools/report/report.h"

namespace {

std::uint64_t readU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  std::memcpy(&v, p, 8);
  return v;
}
void writeU64(std::uint8_t* p, std::uint64_t v) { std::memcpy(p, &v, 8); }

void repairChecksums(std::vector<std::uint8_t>& b) {
  if (b.size() < 40) return;
  writeU64(b.data() + 24, b.size());
  writeU64(b.data() + 32, XXH3_64bits(b.data(), 32));
  std::size_t at = 40;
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
  auto report = rad::report::decodeReport(bytes, "fuzz");
  if (!report) return 0;
  // What `report info` and the start of `report check` do with a file that reads.
  (void)rad::report::infoText(*report, "fuzz", bytes.size());
  (void)rad::report::infoJson(*report, "fuzz", bytes.size());
  (void)rad::report::encodeReport(*report);
  (void)rad::replay::verify(report->trace);  // bounded: 20 bytes of hashes a tick
  return 0;
}
