// tools/images.h — writing frames to disk: OpenEXR (linear HDR, float32) and PNG (8-bit). Every file is written to a
// temporary name and renamed into place, so an interrupted render never leaves a half-written image.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/result.h"

namespace rad::images {

// `channels` interleaved floats per pixel (1: Z, 3: RGB).
Status writeExr(const std::string& path, std::uint32_t width, std::uint32_t height, int channels,
                std::span<const float> pixels);
// `channels` interleaved bytes per pixel (1: gray, 3: RGB): a PNG file's bytes, and the same written to a file.
Result<std::vector<std::uint8_t>> encodePng(std::uint32_t width, std::uint32_t height, int channels,
                                            std::span<const std::uint8_t> pixels);
Status writePng(const std::string& path, std::uint32_t width, std::uint32_t height, int channels,
                std::span<const std::uint8_t> pixels);
// Standard base64 with padding: PNGs inlined in a page as data: URLs.
std::string base64(std::span<const std::uint8_t> bytes);

}  // namespace rad::images
