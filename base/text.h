// base/text.h — the one HTML escaping every page uses (the benchmark report, the accuracy page, the bug report's
// check page): text from traces, notes and device names goes into those pages, so none of it may open a tag. And
// counted nouns ("1 frame", "2 frames") for the messages, and the lower case that names typed by users are compared in.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rad {

inline std::string escapeHtml(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// A byte as \xNN: how the two functions below show what a terminal must not receive raw.
inline void appendHexEscape(std::string& out, unsigned char c) {
  static constexpr char kHex[] = "0123456789abcdef";
  out += "\\x";
  out += kHex[c >> 4];
  out += kHex[c & 15];
}

// Text from a file shown whole on a terminal (a bug report's note, names and build lines): control characters (below
// 0x20, and DEL) as \xNN, so that a report from elsewhere cannot move the cursor, recolour or retitle the reader's
// terminal; everything else, UTF-8 included, as it is.
inline std::string withoutControls(std::string_view s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c != 0x7f) {
      out += ch;
    } else {
      appendHexEscape(out, c);
    }
  }
  return out;
}

// Text from a user's file quoted in a message: bytes outside printable ASCII as \xNN, and at most 40 of them, so that a
// binary file named as a script gives a readable line rather than raw bytes on the terminal.
inline std::string printable(std::string_view s) {
  static constexpr std::size_t kMax = 40;
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      appendHexEscape(out, c);
    }
  }
  if (s.size() > kMax) out += "...";
  return out;
}

// "1 frame", "3 frames": n and the noun, with an s unless n is 1.
inline std::string counted(std::size_t n, std::string_view noun) {
  std::string out = std::to_string(n) + " ";
  out += noun;
  if (n != 1) out += "s";
  return out;
}

// A text file without the UTF-8 byte-order mark that some editors and spreadsheets write at its start: no part of
// the first line.
inline std::string_view withoutByteOrderMark(std::string_view text) {
  return text.starts_with("\xEF\xBB\xBF") ? text.substr(3) : text;
}

// A word for a POSIX shell: as it is when it holds only characters no shell treats specially, else in single quotes
// (a quote inside as '\''). For the commands the tools print and run (xdg-open, report extract's render line).
inline std::string shellQuoted(std::string_view s) {
  bool plain = !s.empty();
  for (char c : s) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                      c == '-' || c == '.' || c == '/' || c == ',' || c == ':' || c == '=' || c == '+' || c == '@';
    if (!safe) plain = false;
  }
  if (plain) return std::string(s);
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// ASCII lower case: sizes, presets and device names are matched without regard to case ("1080P", "Extreme").
inline std::string lowercase(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return out;
}

}  // namespace rad
