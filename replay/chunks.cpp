// replay/chunks.cpp — the chunk framing of both containers (chunks.h).
#include "chunks.h"

#include <fmt/format.h>
#include <xxhash.h>

#include "bytes.h"

namespace rad::replay {

std::string fourccText(std::uint32_t type) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<char>((type >> (8 * i)) & 0xffu);
    s += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  return s;
}

void appendChunk(std::vector<std::uint8_t>& out, std::uint32_t type, std::span<const std::uint8_t> payload) {
  ByteWriter w;
  w.u32(type);
  w.u32(0);  // reserved
  w.u64(payload.size());
  w.bytes(payload);
  w.u64(XXH3_64bits(w.data().data(), w.size()));
  out.insert(out.end(), w.data().begin(), w.data().end());
}

ChunkScan scanChunks(std::span<const std::uint8_t> file, std::size_t at, std::size_t maxChunks) {
  ChunkScan scan;
  auto fail = [&](std::size_t where, std::string message) {
    scan.errorAt = where;
    scan.error = std::move(message);
    return scan;
  };
  while (at < file.size()) {
    if (scan.chunks.size() >= maxChunks) return fail(at, fmt::format("more chunks than the {} the header declares", maxChunks));
    ByteReader r(file.subspan(at), at);
    const std::uint32_t type = r.u32();
    const std::uint32_t reserved = r.u32();
    const std::uint64_t length = r.u64();
    if (r.failed()) return fail(at, "truncated chunk header");
    if (reserved != 0) return fail(at + 4, fmt::format("chunk '{}' has non-zero reserved field", fourccText(type)));
    if (length > r.remaining() || r.remaining() - length < kChunkTailSize) {
      return fail(at, fmt::format("chunk '{}' claims {} bytes but only {} remain", fourccText(type), length,
                                  r.remaining() > kChunkTailSize ? r.remaining() - kChunkTailSize : 0));
    }
    const auto payload = r.take(static_cast<std::size_t>(length));
    const std::uint64_t checksum = r.u64();
    const std::size_t end = r.offset();
    if (checksum != XXH3_64bits(file.data() + at, end - kChunkTailSize - at)) {
      return fail(at, fmt::format("checksum mismatch in chunk '{}' (the file is damaged)", fourccText(type)));
    }
    scan.chunks.push_back({type, at, payload});
    at = end;
  }
  return scan;
}

bool shallowJson(std::string_view text) {
  int depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxJsonDepth) return false;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return true;
}

}  // namespace rad::replay
