// tests/fuzz/fuzz_report.cpp — libFuzzer target for the bug-report reader (docs/REPORT_FORMAT.md): the container, the
// manifest, the embedded trace, the frame PNGs; what decodes is then replayed and summarised.
//
// Half the inputs (first byte odd) have their checksums repaired first (repair.h), which lets the fuzzer reach the
// manifest's JSON, the trace decoder and libpng behind them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tools/report/report.h"
#include "repair.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  if (data[0] & 1u) rad::fuzz::repairChecksums(bytes, {40, 24, 32});
  auto report = rad::report::decodeReport(bytes, "fuzz");
  if (!report) return 0;
  // What `report info` and the start of `report check` do with a file that reads.
  (void)rad::report::infoText(*report, "fuzz", bytes.size());
  (void)rad::report::infoJson(*report, "fuzz", bytes.size());
  (void)rad::report::encodeReport(*report);
  (void)rad::replay::verify(report->trace);  // bounded: 20 bytes of hashes a tick
  return 0;
}
