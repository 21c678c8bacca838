// tools/bench/html.h — internal to the bench component: what the benchmark report and the accuracy page share.
#pragma once
#include <string>

#include "report_js.h"

namespace rad::bench::html {

// Registered before the charting library loads, so that an error anywhere on the page shows on the page (the
// browser test checks that this box stays hidden).
inline constexpr const char* kErrorBox =
    "<div id=\"errors\" hidden></div>\n"
    "<script>window.reportError_ = function (m) { const b = document.getElementById('errors'); b.hidden = false; "
    "b.textContent += 'Report script error: ' + m + '\\n'; };\n"
    "window.addEventListener('error', function (e) { window.reportError_(e.message); });</script>\n";

// JSON for a <script type="application/json"> element: "</" could end the element early.
inline std::string scriptJson(std::string json) {
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3)) json.replace(at, 2, "<\\/");
  return json;
}

// Chart.js, chartjs-plugin-zoom and Hammer.js, inlined so the page opens offline.
inline std::string chartLibrary() { return "<script>" + std::string(kReportJs) + "</script>\n"; }

}  // namespace rad::bench::html
