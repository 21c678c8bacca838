// tools/report/page.cpp — what a report holds, as text and JSON (`report info`), and the offline HTML page of a
// check (`report check -o DIR`): per frame the reporter's, the local GPU's and the reference's images side by side
// and the difference heat maps, all inline base64 PNGs; the two devices in a table.
#include <fmt/format.h>

#include "base/text.h"
#include "internal.h"
#include "tools/images.h"

namespace rad::report {
namespace {

using nlohmann::json;

std::string yesNo(bool v) { return v ? "yes" : "no"; }

std::string settingsText(const frame::RenderOptions& o) {
  return fmt::format("{}x{}, {} mode, steps {}, shadow steps {}, hit epsilon {}, effects {}", o.width, o.height,
                     frame::accuracyName(o.accuracy), o.steps ? fmt::format("{}", *o.steps) : "from the trace",
                     o.shadowSteps, o.hitEpsilon, frame::effectsName(o.savings));
}

std::string deviceText(const std::optional<Device>& d) {
  if (!d) return "none (CPU reference)";
  return fmt::format("{} ({}), Vulkan {}, driver {} {} ({}), uuid {}", d->name, d->type, d->vulkan, d->driver,
                     d->driverInfo, d->driverVersion, d->uuid);
}

std::string floatControls(const Device& d) {
  if (!d.floatControlsKnown) return "unknown";
  return fmt::format("denorm preserve {}, flush {}, RTE {}, signed-zero/inf/nan preserve {}", yesNo(d.denormPreserveFloat32),
                     yesNo(d.denormFlushToZeroFloat32), yesNo(d.roundingModeRteFloat32),
                     yesNo(d.signedZeroInfNanPreserveFloat32));
}

}  // namespace

std::string infoJson(const Report& r, std::string_view path, std::uint64_t fileBytes) {
  json j = manifestObject(r);
  j["file"] = path;
  j["file_bytes"] = fileBytes;
  j["report_version"] = kReportVersion;
  j["trace"]["keyframes"] = r.trace.keyframes.size();
  j["trace"]["seed"] = r.trace.meta.seed;
  j["trace"]["level"] = r.trace.meta.level;  // 0-based, as the trace file's own JSON
  j["trace"]["debris_cap"] = r.trace.meta.debrisCap;
  j["trace"]["recorded_by"] = r.trace.meta.recordedBy.version;
  std::uint64_t png = 0;
  for (const FrameRecord& f : r.frames) png += f.png.size();
  j["png_bytes_total"] = png;
  return j.dump(2) + "\n";
}

std::string infoText(const Report& r, std::string_view path, std::uint64_t fileBytes) {
  std::uint64_t png = 0;
  for (const FrameRecord& f : r.frames) png += f.png.size();
  std::string out = fmt::format("{}: Radiance bug report (version {}), {} bytes\n", path, kReportVersion, fileBytes);
  // Every text the file brings goes through withoutControls: the report may come from anywhere.
  out += fmt::format("  created   {}\n", withoutControls(r.created));
  if (!r.note.empty()) out += fmt::format("  note      {}\n", withoutControls(r.note));
  // The debris cap is the embedded trace's: `report create --debris-cap` re-simulates with another one, and a receiver
  // must see that the frames are not the named trace's own workload.
  out += fmt::format("  trace     {} (seed {}, level {}, debris cap {}), {} of {} ticks kept, {}\n",
                     withoutControls(r.traceName), r.trace.meta.seed, r.trace.meta.level + 1, r.trace.meta.debrisCap,
                     r.trace.meta.ticks, r.originalTicks, counted(r.trace.keyframes.size(), "keyframe"));
  out += fmt::format("  settings  {}\n", settingsText(r.options));
  // The renderer's name starts with its back end ("gpu: llvmpipe ...", "cpu reference ..."): named once.
  const bool named = r.renderer.rfind(r.backend, 0) == 0;
  out += fmt::format("  renderer  {}{}\n", withoutControls(r.renderer),
                     named ? std::string() : fmt::format(" ({})", withoutControls(r.backend)));
  out += fmt::format("  device    {}\n", withoutControls(deviceText(r.device)));
  if (r.device) out += fmt::format("  float32   {}\n", floatControls(*r.device));
  out += fmt::format("  build     radiance {} ({}, {}, {})\n", withoutControls(r.build.version),
                     withoutControls(r.build.compiler), withoutControls(r.build.buildType), withoutControls(r.build.flags));
  out += fmt::format("  machine   {}\n", withoutControls(r.build.machine));
  out += fmt::format("  frames    {} ({} bytes of PNG)\n", r.frames.size(), png);
  for (const FrameRecord& f : r.frames) {
    out += fmt::format("    tick {:>5}: hdr {} display {} rays {} ({} bytes PNG)", f.tick, hex64(f.hdrHash),
                       hex64(f.displayHash), hex64(f.raysHash), f.png.size());
    if (f.reference) {
      const ReferenceComparison& c = *f.reference;
      out += c.hdrDifferingPixels == 0 && c.displayDifferingPixels == 0
                 ? "; = reference"
                 : fmt::format("; vs reference: {} pixels differ (HDR), max {} ulp, display {} pixels (max {} levels), "
                               "primary rays {}",
                               c.hdrDifferingPixels, c.hdrMaxUlp, c.displayDifferingPixels, c.displayMaxLevels,
                               c.stepsDiffering + c.materialDiffering + c.depthDiffering > 0 ? "differ" : "agree");
    }
    out += "\n";
  }
  return out;
}

Result<std::string> checkPage(const Report& r, const CheckResult& c, std::string_view path) {
  const std::uint32_t w = r.options.width, h = r.options.height;
  // Small frames scale up (pixelated), large ones down, to a common width.
  const std::uint32_t shown = 232;
  auto img = [&](const std::vector<std::uint8_t>& rgb, const std::string& alt) -> Result<std::string> {
    auto png = images::encodePng(w, h, 3, rgb);
    if (!png) return png.error();
    return fmt::format("<figure><img alt=\"{0}\" src=\"data:image/png;base64,{1}\" width=\"{2}\"><figcaption>{0}</figcaption></figure>",
                       escapeHtml(alt), base64(*png), shown);
  };
  std::string rows;
  for (const FrameCheck& f : c.frames) {
    const bool ok = reproduces(f.verdict);
    rows += fmt::format("<section class=\"frame {}\" data-tick=\"{}\" data-verdict=\"{}\"><h2>tick {} · {}</h2>\n",
                        ok ? "ok" : "bad", f.tick, escapeHtml(verdictText(f.verdict)), f.tick, escapeHtml(verdictText(f.verdict)));
    rows += fmt::format("<p class=\"meta\">reporter = local GPU: {} · reporter = reference: {} · local GPU = reference: "
                        "{} · reporter vs reference: HDR differs in {} of {} 16x16 tiles, {} of {} pixels differ on the display (max {} levels), primary rays "
                        "{} · local GPU vs reference: {} pixels differ (HDR), max {} ulp, primary rays {}</p>\n",
                        yesNo(f.reporterEqualsLocal), yesNo(f.reporterEqualsReference), yesNo(f.localEqualsReference),
                        f.reporterVsReferenceTiles, f.tiles, f.reporterVsReferencePixels, f.pixels, f.reporterVsReferenceMaxLevels,
                        f.reporterRaysDiffer ? "differ" : "agree", f.local.hdrDifferingPixels, f.local.hdrMaxUlp,
                        f.local.stepsDiffering + f.local.materialDiffering + f.local.depthDiffering > 0
                            ? fmt::format("differ in {} pixels", std::max({f.local.stepsDiffering, f.local.materialDiffering,
                                                                           f.local.depthDiffering}))
                            : std::string("agree"));
    const std::pair<const std::vector<std::uint8_t>*, std::string> pictures[] = {
        {&f.reporterImage, "reporter (" + r.renderer + ")"},
        {&f.localImage, "local GPU (" + c.localRenderer + ", " + std::string(frame::accuracyName(c.mode)) + ")"},
        {&f.referenceImage, "CPU reference (strict)"},
        {&f.reporterHeat, "reporter vs reference (display levels; violet: HDR-only tiles)"},
        {&f.localHeat, "local GPU vs reference (HDR ulps)"}};
    rows += "<div class=\"row\">";
    for (const auto& [pixels, title] : pictures) {
      auto tag = img(*pixels, title);
      if (!tag) return tag.error();
      rows += *tag;
    }
    rows += "</div></section>\n";
  }
  auto deviceRows = [&](const std::optional<Device>& d) {
    if (!d) return std::string("<td colspan=\"5\">none</td>");
    return fmt::format("<td>{}</td><td>{}</td><td>{} {} ({})</td><td>{}</td><td>{}</td>", escapeHtml(d->name),
                       escapeHtml(d->vulkan), escapeHtml(d->driver), escapeHtml(d->driverInfo), escapeHtml(d->driverVersion),
                       escapeHtml(d->uuid), escapeHtml(floatControls(*d)));
  };
  std::size_t agree = 0;
  for (const FrameCheck& f : c.frames) agree += reproduces(f.verdict) ? 1 : 0;
  const std::string summary =
      c.reproduced() ? fmt::format("Reproduced exactly: {} of {} frames agree.", agree, c.frames.size())
                     : fmt::format("Not reproduced: {} of {} frames differ.", c.frames.size() - agree, c.frames.size());

  std::string page = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>Radiance bug report check</title>\n<style>";
  page += R"(body{margin:0;background:#0b0d17;color:#d8dcf0;font:14px/1.45 system-ui,sans-serif}main{max-width:1280px;margin:0 auto;padding:24px}
h1{margin:0;font-size:22px;color:#8fe9ff}h2{font-size:16px;margin:18px 0 4px;color:#b9c2ff}
table{border-collapse:collapse;width:100%}th,td{padding:4px 8px;border-bottom:1px solid #23284a;text-align:left;vertical-align:top}
thead th{color:#9aa3d6}.meta{color:#9aa3d6;font-size:12px}.frame{border-left:4px solid #3ccf7a;padding-left:10px;margin:14px 0}
.frame.bad{border-left-color:#ff6b6b}.summary{font-size:16px}.summary.bad{color:#ff9b9b}.summary.ok{color:#7ff0a8}
figure{display:inline-block;margin:3px;vertical-align:top}.row{white-space:nowrap;overflow-x:auto}figcaption{white-space:normal}img{image-rendering:pixelated;border:1px solid #23284a;cursor:zoom-in}
img.zoom{width:840px}figcaption{color:#9aa3d6;font-size:12px;max-width:232px}
#errors{white-space:pre-wrap;background:#401018;border:1px solid #ff6b6b;color:#ffb3b3;padding:8px})";
  page += "</style></head><body><main>\n<h1>RADIANCE · bug report check</h1>\n";
  page += "<div id=\"errors\" hidden></div>\n<script>window.addEventListener('error', function (e) { const b = "
          "document.getElementById('errors'); b.hidden = false; b.textContent += 'Page script error: ' + e.message + '\\n'; });</script>\n";
  page += fmt::format("<p class=\"summary {}\">{}</p>\n", c.reproduced() ? "ok" : "bad", escapeHtml(summary));
  page += fmt::format("<p class=\"meta\">report {} · created {} · trace {} ({} of {} ticks, verified) · {} · mode checked: {}{}</p>\n",
                      escapeHtml(path), escapeHtml(r.created), escapeHtml(r.traceName), r.trace.meta.ticks, r.originalTicks,
                      escapeHtml(settingsText(r.options)), frame::accuracyName(c.mode),
                      r.note.empty() ? "" : " · note: " + escapeHtml(r.note));
  page += "<h2>Devices</h2>\n<table><thead><tr><th></th><th>device</th><th>Vulkan</th><th>driver</th><th>UUID</th>"
          "<th>float32 controls</th><th>build and machine</th></tr></thead><tbody>\n";
  const auto buildText = [](const replay::BuildInfo& b) {
    return b.version.empty() ? std::string("unknown")
                             : escapeHtml(fmt::format("radiance {} ({}, {}); {}", b.version, b.compiler, b.buildType, b.machine));
  };
  page += fmt::format("<tr><th>reporter</th>{}<td>{}</td></tr>\n", deviceRows(r.device), buildText(r.build));
  page += fmt::format("<tr><th>local GPU</th>{}<td>{}</td></tr>\n", deviceRows(c.localDevice), buildText(c.localBuild));
  page += fmt::format("<tr><th>reference</th><td colspan=\"5\">{}</td><td></td></tr>\n</tbody></table>\n",
                      escapeHtml(c.referenceRenderer));
  page += "<h2>Frames</h2>\n<p class=\"meta\">Each row: the reporter's image, this machine's GPU, the CPU reference, and "
          "the two heat maps against the reference (black: identical). Click an image to enlarge it.</p>\n";
  page += rows;
  page += "</main>\n<script>\n(function () {\n"
          "  const frames = document.querySelectorAll('section.frame');\n"
          "  document.querySelectorAll('img').forEach(function (im) { im.addEventListener('click', function () { im.classList.toggle('zoom'); }); });\n"
          "  document.body.dataset.frames = String(frames.length);\n"
          "  document.body.dataset.differing = String(document.querySelectorAll('section.frame.bad').length);\n"
          "  document.body.dataset.ready = 'yes';\n"
          "})();\n</script>\n</body></html>\n";
  return page;
}

}  // namespace rad::report
