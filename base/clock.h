// base/clock.h — the wall clock as text: the benchmark's and sweep's start times, the default names of traces and bug
// reports (local time, so that a file's name matches the clock of the person who made it), and a bug report's
// creation time (UTC, so that two machines' reports compare).
#pragma once

#include <ctime>
#include <string>

namespace rad {

// Now, strftime-formatted: in local time, or in UTC when `utc`. `format` must expand to under 64 bytes.
inline std::string formatNow(const char* format, bool utc = false) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  if (utc) {
    gmtime_r(&now, &tm);
  } else {
    localtime_r(&now, &tm);
  }
  char text[64];
  const std::size_t n = std::strftime(text, sizeof text, format, &tm);
  return std::string(text, n);
}

}  // namespace rad
