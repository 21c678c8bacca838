// tests/play/trace_inputs.cpp — prints a trace's non-empty inputs, one "TICK NAME" line per button held at a tick
// (the names of the input-script actions), so that play_test.sh can check which keys the window recorded and when.
#include <cstdio>

#include "replay/replay.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: play_trace_inputs FILE.rtrace\n");
    return 2;
  }
  auto trace = rad::replay::readTraceFile(argv[1]);
  if (!trace) {
    std::fprintf(stderr, "%s\n", trace.error().message.c_str());
    return 2;
  }
  static constexpr const char* kNames[] = {"left",     "right",  "launch", "split",        "double", "rgb",     "reset",
                                           "next-level", "autoplay", "debris", "clear-debris", "cap-up", "cap-down"};
  for (std::size_t t = 0; t < trace->inputs.size(); ++t) {
    for (int b = 0; b < 13; ++b) {
      if (trace->inputs[t].buttons & (1u << b)) std::printf("%zu %s\n", t, kNames[b]);
    }
  }
  return 0;
}
