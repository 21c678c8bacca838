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

// "1 frame", "3 frames": n and the noun, with an s unless n is 1.
inline std::string counted(std::size_t n, std::string_view noun) {
  std::string out = std::to_string(n) + " ";
  out += noun;
  if (n != 1) out += "s";
  return out;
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
