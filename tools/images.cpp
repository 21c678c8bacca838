// tools/images.cpp — OpenEXR and libpng writers (PNG encodes in memory, then one atomic write).
#include "images.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <fmt/format.h>
#include <png.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <vector>

#include "replay/replay.h"

namespace rad::images {
namespace {

std::string tempName(const std::string& path) { return fmt::format("{}.tmp-{}", path, ::getpid()); }

Status commit(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    return environmentError(fmt::format("{}: cannot write: {}", path, ec.message()));
  }
  return success();
}

}  // namespace

Status writeExr(const std::string& path, std::uint32_t width, std::uint32_t height, int channels,
                std::span<const float> pixels) {
  static const char* const kRgb[] = {"R", "G", "B"};
  const std::string tmp = tempName(path);
  try {
    Imf::Header header(static_cast<int>(width), static_cast<int>(height));
    Imf::FrameBuffer fb;
    const std::size_t xStride = sizeof(float) * static_cast<std::size_t>(channels);
    for (int c = 0; c < channels; ++c) {
      const char* name = channels == 1 ? "Z" : kRgb[c];
      header.channels().insert(name, Imf::Channel(Imf::FLOAT));
      fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(pixels.data() + c)), xStride,
                                 xStride * width));
    }
    Imf::OutputFile file(tmp.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(static_cast<int>(height));
  } catch (const std::exception& e) {  // OpenEXR reports errors only by exception; none escapes this function
    std::remove(tmp.c_str());
    return environmentError(fmt::format("{}: cannot write EXR: {}", path, e.what()));
  }
  return commit(tmp, path);
}

namespace {
void appendToVector(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}
void flushNothing(png_structp) {}
}  // namespace

Result<std::vector<std::uint8_t>> encodePng(std::uint32_t width, std::uint32_t height, int channels,
                                            std::span<const std::uint8_t> pixels) {
  std::vector<std::uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  volatile bool ok = png != nullptr && info != nullptr;  // volatile: it must survive libpng's longjmp
  if (ok && setjmp(png_jmpbuf(png)) != 0) ok = false;  // libpng reports errors by longjmp
  if (ok) {
    png_set_write_fn(png, &out, appendToVector, flushNothing);
    png_set_IHDR(png, info, width, height, 8, channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_write_info(png, info);
    const std::size_t rowBytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
    for (std::uint32_t y = 0; y < height; ++y) {
      png_write_row(png, const_cast<png_bytep>(pixels.data() + rowBytes * y));
    }
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  if (!ok) return environmentError("cannot encode PNG");
  return out;
}

Status writePng(const std::string& path, std::uint32_t width, std::uint32_t height, int channels,
                std::span<const std::uint8_t> pixels) {
  auto bytes = encodePng(width, height, channels, pixels);
  if (!bytes) return environmentError(fmt::format("{}: {}", path, bytes.error().message));
  return replay::writeFileAtomically(path, *bytes);
}

std::string base64(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0u, b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0u;
    const std::uint32_t v = b0 << 16 | b1 << 8 | b2;
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += i + 1 < bytes.size() ? kDigits[v >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

}  // namespace rad::images
