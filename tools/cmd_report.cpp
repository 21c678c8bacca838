// tools/cmd_report.cpp — `radiance report create|check|info|extract`: bug reports (issue 14; tools/report/report.h,
// docs/REPORT_FORMAT.md). This file only parses options, opens the renderers and prints; the library does the rest.
//
// Exit status: 0 reproduced exactly (check) / written (create, extract) / read (info); 1 something differs (a desync,
// a frame that differs); 2 a damaged, foreign or newer file, or bad usage; 3 no Vulkan device, or a write that fails
// midway. Each command's --help says the same (cli::exitStatuses where it is declared).
#include <cstdio>
#include <filesystem>
#include <optional>

#include "base/text.h"
#include "cli.h"
#include "render_args.h"
#include "render_gpu/render_gpu.h"
#include "tools/play/play.h"  // reportDevice, shared with the play window's F12
#include "tools/report/report.h"

namespace rad::cli {
namespace {

std::optional<report::Device> deviceOf(const frame::Renderer& r) {
  if (const auto* gpu = dynamic_cast<const render_gpu::GpuRenderer*>(&r)) return reportDevice(gpu->device());
  return std::nullopt;
}

void progress(std::uint32_t tick, const char* what) {
  std::fprintf(stderr, "  %-10s tick %u\n", what, tick);
}

// ---- create ------------------------------------------------------------------------------------------------------

struct CreateArgs {
  RenderArgs render;
  std::string note;
  bool withReference = false;
  std::string output;
};

Exit runCreate(const CreateArgs& a) {
  if (auto s = checkCpuMode(a.render.backend, a.render.mode); !s) return report(s.error());
  if (auto s = checkOutputFile(a.output); !s) return report(s.error());
  auto job = prepareRenderJob(a.render);
  if (!job) return report(job.error());
  auto renderer = makeRenderer(a.render.backend, a.render.device, a.render.workgroup);
  if (!renderer) return report(renderer.error());
  std::unique_ptr<frame::Renderer> reference;
  if (a.withReference) {
    auto cpu = makeRenderer("cpu", "");
    if (!cpu) return report(cpu.error());
    reference = std::move(*cpu);
  }
  InterruptWatch watch;
  report::CreateOptions o;
  o.frames = job->frames;
  o.options = job->options;
  o.backend = a.render.backend;
  o.device = deviceOf(**renderer);
  o.note = a.note;
  o.traceName = std::filesystem::path(a.render.trace).filename().string();
  o.build = currentBuild();
  o.stop = watch.stop();
  o.progress = progress;
  auto made = report::createReport(o, job->trace, **renderer, reference.get());
  if (!made) return report(made.error());
  const std::vector<std::uint8_t> bytes = report::encodeReport(*made);
  if (auto s = replay::writeFileAtomically(a.output, bytes); !s) return report(s.error());
  std::fputs(report::infoText(*made, a.output, bytes.size()).c_str(), stdout);
  fmt::print("wrote {} ({} bytes)\n", a.output, bytes.size());
  return Exit::Ok;
}

// ---- check -------------------------------------------------------------------------------------------------------

struct CheckArgs {
  std::string file;
  std::string device;
  std::string mode;  // empty: the report's
  unsigned threads = 0;
  std::string output;
};

Exit runCheck(const CheckArgs& a) {
  auto rep = report::readReportFile(a.file);
  if (!rep) return report(rep.error());
  auto gpu = makeRenderer("gpu", a.device);
  if (!gpu) return report(gpu.error());
  auto cpu = makeRenderer("cpu", "");
  if (!cpu) return report(cpu.error());
  std::optional<OutputDirectory> outputDir;
  if (!a.output.empty()) {  // before rendering, so that an unwritable folder is known at once
    auto made = makeOutputDirectory(a.output);
    if (!made) return report(made.error());
    outputDir.emplace(std::move(*made));
  }
  InterruptWatch watch;
  report::CheckOptions o;
  if (!a.mode.empty()) o.mode = a.mode == "fast" ? frame::Accuracy::Fast : frame::Accuracy::Strict;
  o.threads = a.threads;
  o.keepImages = !a.output.empty();
  o.stop = watch.stop();
  o.progress = progress;
  o.build = currentBuild();
  auto checked = report::checkReport(*rep, **gpu, deviceOf(**gpu), **cpu, o);
  if (!checked) return report(checked.error());
  const report::CheckResult& c = *checked;
  if (c.desync) {
    std::fprintf(stderr, "radiance: %s: embedded trace DESYNC, %s\n", a.file.c_str(), replay::describe(*c.desync).c_str());
    return Exit::CheckFailed;
  }
  fmt::print("{}: trace verified ({}, {}); {} at {}x{}, {} mode\n", a.file, counted(c.verify.ticksChecked, "tick"),
             counted(c.verify.keyframesChecked, "keyframe"), counted(c.frames.size(), "frame"), rep->options.width,
             rep->options.height,
             frame::accuracyName(c.mode));
  fmt::print("  reporter:  {}\n  local GPU: {}\n  reference: {}\n", rep->renderer, c.localRenderer, c.referenceRenderer);
  // Fast frames against the strict reference always differ: then the check measures how far they are, and its
  // "reporter differs" blames nobody.
  const bool fastCheckedStrict = rep->options.accuracy == frame::Accuracy::Fast && c.mode == frame::Accuracy::Strict;
  if (fastCheckedStrict) {
    fmt::print("  note: the report's frames are fast (native arithmetic), which never equals the strict reference: "
               "this shows how far they are, and 'reporter differs' is expected (without --mode, the check compares "
               "them with this GPU in fast mode)\n");
  }
  std::size_t differing = 0;
  for (const report::FrameCheck& f : c.frames) {
    const bool ok = report::reproduces(f.verdict);
    differing += ok ? 0 : 1;
    std::string detail;
    if (!ok) {
      detail = fmt::format(":\n      reporter vs reference: HDR differs in {} of {} 16x16 tiles, display in {} of {} pixels "
                           "(max {} levels), primary rays {}; reporter vs local GPU: {} display pixels\n"
                           "      local GPU vs reference: {} pixels differ (HDR), max {} ulp, primary rays {}",
                           f.reporterVsReferenceTiles, f.tiles, f.reporterVsReferencePixels, f.pixels,
                           f.reporterVsReferenceMaxLevels, f.reporterRaysDiffer ? "differ" : "agree", f.reporterVsLocalPixels,
                           f.local.hdrDifferingPixels, f.local.hdrMaxUlp,
                           f.local.stepsDiffering + f.local.materialDiffering + f.local.depthDiffering > 0 ? "differ" : "agree");
    }
    const auto& recorded = rep->frames[static_cast<std::size_t>(&f - c.frames.data())].reference;
    if (!ok && recorded) {
      detail += fmt::format("\n      the reporter's own comparison (--with-reference): {} pixels differ (HDR), max {} ulp, "
                            "{} on the display, primary rays {}",
                            recorded->hdrDifferingPixels, recorded->hdrMaxUlp, recorded->displayDifferingPixels,
                            recorded->stepsDiffering + recorded->materialDiffering + recorded->depthDiffering > 0 ? "differ" : "agree");
    }
    fmt::print("  tick {:>5}: {}{}\n", f.tick, report::verdictText(f.verdict), detail);
  }
  if (!a.output.empty()) {
    auto page = report::checkPage(*rep, c, a.file);
    if (!page) return report(page.error());
    const std::string path = a.output + "/check.html";
    if (auto s = writeTextFile(path, *page); !s) return report(s.error());
    fmt::print("page: {}\n", path);
  }
  if (c.reproduced()) {
    fmt::print("{}: REPRODUCED exactly ({} frame{})\n", a.file, c.frames.size(), c.frames.size() == 1 ? "" : "s");
    return Exit::Ok;
  }
  fmt::print("{}: DIFFERS ({} of {} frames){}\n", a.file, differing, c.frames.size(),
             fastCheckedStrict ? "; fast frames checked in strict mode, as expected" : "");
  return Exit::CheckFailed;
}

// ---- info --------------------------------------------------------------------------------------------------------

Exit runInfo(const std::string& file, bool asJson) {
  auto rep = report::readReportFile(file);
  if (!rep) return report(rep.error());
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(file, ec);
  const std::string text = asJson ? report::infoJson(*rep, file, ec ? 0 : bytes) : report::infoText(*rep, file, ec ? 0 : bytes);
  std::fputs(text.c_str(), stdout);
  return Exit::Ok;
}

// ---- extract -----------------------------------------------------------------------------------------------------

// render's --frames for the report's ticks: one A:B:STEP where they are evenly spaced (as create and F12 make them),
// else one per tick.
std::vector<std::string> framesSpecs(const std::vector<report::FrameRecord>& frames) {
  std::vector<std::string> specs;
  const std::uint32_t step = frames.size() > 1 ? frames[1].tick - frames[0].tick : 0;
  bool even = frames.size() > 1;
  for (std::size_t i = 1; i < frames.size(); ++i) even = even && frames[i].tick - frames[i - 1].tick == step;
  if (even) return {fmt::format("{}:{}:{}", frames.front().tick, frames.back().tick, step)};
  for (const report::FrameRecord& f : frames) specs.push_back(std::to_string(f.tick));
  return specs;
}

// The embedded trace as a file of its own, so that every tool (render --diagnostics or --profile, validate, play)
// can replay what the reporter saw; and the render command that gives the report's frames with its settings.
Exit runExtract(const std::string& file, const std::string& output) {
  std::error_code ec;
  if (std::filesystem::equivalent(file, output, ec)) {
    return report(badInput(fmt::format("{}: is the report itself; name another file for its trace", output)));
  }
  if (auto s = checkOutputFile(output); !s) return report(s.error());
  auto rep = report::readReportFile(file);
  if (!rep) return report(rep.error());
  if (auto s = replay::writeTraceFile(output, rep->trace); !s) return report(s.error());
  const frame::RenderOptions& o = rep->options;
  const std::vector<std::string> specs = framesSpecs(rep->frames);
  fmt::print("wrote {}: the report's trace, {} (seed {}, level {}, debris cap {})\n", output,
             counted(rep->trace.meta.ticks, "tick"), rep->trace.meta.seed, rep->trace.meta.level + 1,
             rep->trace.meta.debrisCap);
  // The reporter's back end (render's default is the CPU, which renders strict only); steps unset: the trace's own
  // setting at each frame, which is render's default too. Several commands write into folders of their own.
  fmt::print("its frames with the report's settings:\n");
  for (const std::string& spec : specs) {
    const std::string folder = specs.size() == 1 ? "" : fmt::format(" -o radiance-results/render_tick{}", spec);
    fmt::print("  radiance render --trace {} --backend {} --frames {} --size {}x{} --mode {}{} --shadow-steps {} "
               "--hit-epsilon {} --effects {}{}\n",
               shellQuoted(output), rep->backend, spec, o.width, o.height, frame::accuracyName(o.accuracy),
               o.steps ? fmt::format(" --steps {}", *o.steps) : std::string(), o.shadowSteps, o.hitEpsilon,
               frame::effectsName(o.savings), folder);
  }
  return Exit::Ok;
}

}  // namespace

void addReportCommand(CLI::App& app, Runner& run) {
  CLI::App* rep = app.add_subcommand("report", "Bug reports: one file with the trace, settings, device, hashes and "
                                               "images; checked on any machine");
  rep->require_subcommand(1);
  {
    auto a = std::make_shared<CreateArgs>();
    a->render.backend = "gpu";
    CLI::App* cmd = rep->add_subcommand("create", "Render frames of a trace and write them with everything needed to "
                                                  "reproduce them into one .rreport file");
    cmd->footer(exitStatuses("the trace does not replay as recorded, or stopped early"));
    addRenderOptions(cmd, a->render);
    addBackendOptions(cmd, a->render);
    cmd->add_option("--note", a->note, "What the reporter saw");
    cmd->add_flag("--with-reference", a->withReference, "Also render on the CPU reference and record the comparison");
    cmd->add_option("-o,--output", a->output, "The report file (.rreport)")->type_name("FILE")->required();
    cmd->callback([&run, a] { run = [a] { return runCreate(*a); }; });
  }
  {
    auto a = std::make_shared<CheckArgs>();
    CLI::App* cmd = rep->add_subcommand("check", "Verify a report's trace, re-render its frames on this machine's GPU "
                                                 "and the CPU reference, and say which agree (exit 0: reproduced exactly)");
    cmd->footer(exitStatuses("something differs, or the embedded trace desyncs"));
    cmd->add_option("file", a->file, "Report file (.rreport)")->required();
    cmd->add_option("--device", a->device, "GPU device: index, name or UUID (see `radiance devices`)");
    cmd->add_option("--mode", a->mode, "Render the local GPU in this mode instead of the report's (strict or fast)")
        ->transform(modeChoice());
    addThreadsOption(cmd, a->threads, "CPU reference threads");
    cmd->add_option("-o,--output", a->output, "Write check.html (one offline page) into this directory");
    cmd->callback([&run, a] { run = [a] { return runCheck(*a); }; });
  }
  {
    auto file = std::make_shared<std::string>();
    auto asJson = std::make_shared<bool>(false);
    CLI::App* cmd = rep->add_subcommand("info", "What a report holds, without rendering");
    cmd->footer(exitStatuses());
    cmd->add_option("file", *file, "Report file (.rreport)")->required();
    cmd->add_flag("--json", *asJson, "Print JSON");
    cmd->callback([&run, file, asJson] { run = [file, asJson] { return runInfo(*file, *asJson); }; });
  }
  {
    auto file = std::make_shared<std::string>();
    auto output = std::make_shared<std::string>();
    CLI::App* cmd = rep->add_subcommand("extract", "Write a report's embedded trace as an .rtrace file, for render, "
                                                   "validate and play, and print the render command of its frames");
    cmd->footer(exitStatuses());
    cmd->add_option("file", *file, "Report file (.rreport)")->required();
    cmd->add_option("-o,--output", *output, "The trace file to write (.rtrace)")->type_name("FILE")->required();
    cmd->callback([&run, file, output] { run = [file, output] { return runExtract(*file, *output); }; });
  }
}

}  // namespace rad::cli
