// replay/compare.cpp — frame comparison for validation and the benchmark's self-verification.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>

#include "frame/frame.h"

namespace rad::frame {
namespace {

// Maps float bits onto integers that are ordered like the floats, so that subtraction counts representable values.
std::int64_t ordered(float f) {
  const auto bits = static_cast<std::int32_t>(std::bit_cast<std::uint32_t>(f));
  return bits < 0 ? static_cast<std::int64_t>(INT32_MIN) - bits : bits;
}

}  // namespace

std::uint64_t ulpDistance(float a, float b) {
  const std::int64_t d = ordered(a) - ordered(b);
  return static_cast<std::uint64_t>(d < 0 ? -d : d);
}

FrameDiff compareFrames(const Frame& ref, const Frame& test) {
  FrameDiff d;
  d.tick = test.tick;
  d.pixels = std::uint64_t{ref.width} * ref.height;
  if (ref.width != test.width || ref.height != test.height || test.hdr.size() != ref.hdr.size() ||
      test.display.size() != ref.display.size()) {
    d.hdrDifferingPixels = d.displayDifferingPixels = d.pixels;
    return d;
  }
  d.ulpMap.assign(d.pixels, 0);
  std::uint64_t levelSum = 0;
  for (std::size_t i = 0; i < d.pixels; ++i) {
    bool hdrDiffers = false, displayDiffers = false, overOne = false;
    for (int c = 0; c < 3; ++c) {
      // The display bytes are compared for every channel, a non-finite one's too: they are what the display hash
      // covers, so that no differing display pixel means equal display hashes (a bug report's reader relies on it).
      const int levels = std::abs(int(ref.display[3 * i + c]) - int(test.display[3 * i + c]));
      levelSum += static_cast<std::uint64_t>(levels);
      d.displayMaxLevels = std::max(d.displayMaxLevels, levels);
      displayDiffers = displayDiffers || levels != 0;
      overOne = overOne || levels > 1;
      const float a = ref.hdr[3 * i + c], b = test.hdr[3 * i + c];
      if (!std::isfinite(b)) {  // never a match, even where the reference has the same bits
        ++d.nonFinite;
        hdrDiffers = true;
        d.ulpMap[i] = UINT32_MAX;
        continue;
      }
      if (std::bit_cast<std::uint32_t>(a) != std::bit_cast<std::uint32_t>(b)) {
        hdrDiffers = true;
        d.hdrMaxAbs = std::max(d.hdrMaxAbs, std::fabs(static_cast<double>(a) - b));
        const std::uint64_t ulp = ulpDistance(a, b);
        d.hdrMaxUlp = std::max(d.hdrMaxUlp, ulp);
        d.ulpMap[i] = std::max(d.ulpMap[i], static_cast<std::uint32_t>(std::min<std::uint64_t>(ulp, UINT32_MAX)));
      }
    }
    if (hdrDiffers && d.firstDifferingPixel < 0) d.firstDifferingPixel = static_cast<std::int64_t>(i);
    d.hdrDifferingPixels += hdrDiffers ? 1 : 0;
    d.displayDifferingPixels += displayDiffers ? 1 : 0;
    d.displayOverOneLevel += overOne ? 1 : 0;
  }
  if (ref.steps.size() == d.pixels && test.steps.size() == d.pixels) {
    for (std::size_t i = 0; i < d.pixels; ++i) {
      d.stepsDiffering += ref.steps[i] != test.steps[i] ? 1 : 0;
      d.materialDiffering += ref.material[i] != test.material[i] ? 1 : 0;
      d.depthDiffering += std::bit_cast<std::uint32_t>(ref.depth[i]) != std::bit_cast<std::uint32_t>(test.depth[i]) ? 1 : 0;
    }
  }
  d.displayMeanLevels = d.pixels ? static_cast<double>(levelSum) / static_cast<double>(3 * d.pixels) : 0.0;
  return d;
}

std::vector<std::uint8_t> ulpHeatmap(const std::vector<std::uint32_t>& ulpMap) {
  std::vector<std::uint8_t> rgb(ulpMap.size() * 3);
  for (std::size_t i = 0; i < ulpMap.size(); ++i) {
    const std::uint32_t u = ulpMap[i];
    if (u == UINT32_MAX) {
      rgb[3 * i] = 255, rgb[3 * i + 1] = 0, rgb[3 * i + 2] = 255;
      continue;
    }
    // 1 ULP starts the ramp at 1/24; 2^23 ULPs (values a factor of two apart) reach its top.
    const double t = u == 0 ? 0.0 : std::min(1.0, (std::log2(static_cast<double>(u)) + 1.0) / 24.0);
    rgb[3 * i] = static_cast<std::uint8_t>(255.0 * std::min(1.0, t * 2.0));
    rgb[3 * i + 1] = static_cast<std::uint8_t>(255.0 * std::max(0.0, t * 2.0 - 1.0));
    rgb[3 * i + 2] = static_cast<std::uint8_t>(u == 0 ? 0 : 60);
  }
  return rgb;
}

}  // namespace rad::frame
