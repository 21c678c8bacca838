// base/text.h — the one HTML escaping every page uses (the benchmark report, the accuracy page, the bug report's
// check page): text from traces, notes and device names goes into those pages, so none of it may open a tag.
#pragma once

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

}  // namespace rad
