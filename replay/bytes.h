// replay/bytes.h — little-endian byte writing and bounds-checked reading. Internal to replay/.
#pragma once
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <vector>

namespace rad::replay {

class ByteWriter {
 public:
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void varint(std::uint64_t v) {
    while (v >= 0x80u) {
      out_.push_back(static_cast<std::uint8_t>(v | 0x80u));
      v >>= 7u;
    }
    out_.push_back(static_cast<std::uint8_t>(v));
  }
  // resize + memcpy rather than insert(): GCC 12 at -O3 warns falsely (stringop-overflow) on insert into a vector.
  void bytes(std::span<const std::uint8_t> b) {
    if (b.empty()) return;
    const std::size_t at = out_.size();
    out_.resize(at + b.size());
    std::memcpy(out_.data() + at, b.data(), b.size());
  }
  void text(std::string_view s) { out_.insert(out_.end(), s.begin(), s.end()); }
  void patchU64(std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  std::size_t size() const { return out_.size(); }
  std::vector<std::uint8_t>& data() { return out_; }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> out_;
};

// Reads never run past the span; a short read sets `failed` and returns zeros, so callers check once at the end of a
// record instead of after every field.
class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> b, std::size_t base = 0) : b_(b), base_(base) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  float f32() { return std::bit_cast<float>(u32()); }
  // At most 10 bytes (64 bits); an over-long or truncated varint fails.
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const std::uint8_t byte = u8();
      if (failed_) return 0;
      v |= std::uint64_t{byte & 0x7fu} << shift;
      if ((byte & 0x80u) == 0) return v;
    }
    failed_ = true;
    return 0;
  }
  std::span<const std::uint8_t> take(std::size_t n) {
    if (remaining() < n) {
      failed_ = true;
      at_ = b_.size();
      return {};
    }
    auto s = b_.subspan(at_, n);
    at_ += n;
    return s;
  }
  std::size_t remaining() const { return b_.size() - at_; }
  std::size_t offset() const { return base_ + at_; }  // absolute offset in the file, for messages
  bool failed() const { return failed_; }

 private:
  std::uint64_t le(int n) {
    if (remaining() < static_cast<std::size_t>(n)) {
      failed_ = true;
      at_ = b_.size();
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= std::uint64_t{b_[at_ + static_cast<std::size_t>(i)]} << (8 * i);
    at_ += static_cast<std::size_t>(n);
    return v;
  }
  std::span<const std::uint8_t> b_;
  std::size_t base_;
  std::size_t at_ = 0;
  bool failed_ = false;
};

}  // namespace rad::replay
