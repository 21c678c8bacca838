// replay/chunks.h — the chunk framing that both of Radiance's containers use (.rtrace, docs/TRACE_FORMAT.md, and
// .rreport, docs/REPORT_FORMAT.md): a 16-byte head (four-character type, a reserved zero word, the payload length as
// a 64-bit little-endian integer), the payload, and the XXH3-64 of head and payload. One writer and one defensive
// reader serve both, so a damaged chunk reads the same way, with the same words, in either file.
#ifndef RADIANCE_REPLAY_CHUNKS_H
#define RADIANCE_REPLAY_CHUNKS_H

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rad::replay {

// The first eight bytes of each container (PNG-style: a high byte, the letters, CR LF, ^Z, LF, so that a text-mode
// transfer shows as damage). Both readers know both, so each can tell a user which command reads the other.
inline constexpr std::array<std::uint8_t, 8> kTraceMagic = {0x89, 'R', 'T', 'R', '\r', '\n', 0x1a, '\n'};
inline constexpr std::array<std::uint8_t, 8> kReportMagic = {0x89, 'R', 'R', 'P', '\r', '\n', 0x1a, '\n'};

inline constexpr std::size_t kChunkHeadSize = 16;
inline constexpr std::size_t kChunkTailSize = 8;

// A chunk type from its four letters, stored little-endian (so the file shows them in order).
constexpr std::uint32_t fourcc(const char (&s)[5]) {
  return std::uint32_t(std::uint8_t(s[0])) | std::uint32_t(std::uint8_t(s[1])) << 8 |
         std::uint32_t(std::uint8_t(s[2])) << 16 | std::uint32_t(std::uint8_t(s[3])) << 24;
}

// The four letters for messages; bytes that are not printable ASCII show as '?'.
std::string fourccText(std::uint32_t type);

// Appends one framed chunk to `out`.
void appendChunk(std::vector<std::uint8_t>& out, std::uint32_t type, std::span<const std::uint8_t> payload);

struct Chunk {
  std::uint32_t type;
  std::size_t offset;  // of its head, in the file
  std::span<const std::uint8_t> payload;
  std::size_t payloadOffset() const { return offset + kChunkHeadSize; }
};

// The chunks from byte `at` to the end of `file`, each one checked before it is trusted: a complete head, a zero
// reserved word, a length within the bytes left, and its checksum. On the first failure `error` says what, in words,
// and `errorAt` at which byte; `chunks` holds those read before it.
struct ChunkScan {
  std::vector<Chunk> chunks;
  std::string error;
  std::size_t errorAt = 0;
  bool ok() const { return error.empty(); }
};
ChunkScan scanChunks(std::span<const std::uint8_t> file, std::size_t at, std::size_t maxChunks);

// Both containers carry JSON metadata of at most kMaxJsonDepth nested brackets. A chunk nested deeper is not one we
// wrote; refusing it before parsing bounds the JSON parser's work (and its recursion) on a hostile file.
inline constexpr int kMaxJsonDepth = 8;
bool shallowJson(std::string_view text);

}  // namespace rad::replay

#endif
