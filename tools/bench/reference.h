// tools/bench/reference.h — the deterministic benchmark (docs/RULES.md, "The benchmark"; issue 15, part 4): in strict
// mode every measured frame is read back and hashed, the hashes go into the result, and where a reference list for
// the run's settings is shipped (traces/reference/) every frame is compared with it.
//
//   Frame hashes ..... per measured frame: run, tick, XXH3 of the HDR image (float32 bits) and of the display image
//   Reference list ... a text file per image-determining settings; its format, lookup and the check
//   Generator ........ `radiance bench --mode strict --write-reference FILE`: the run's hashes as a list, a GPU run's
//                      cross-checked against the CPU reference on one frame in 50 first
//
// Included by bench.h (BenchResult holds the hashes and the check); the functions take bench.h's types.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.h"
#include "frame/frame.h"

namespace rad::bench {

struct Settings;
struct BenchResult;
struct RunHooks;

// ---- Frame hashes ------------------------------------------------------------------------------------------------

struct FrameHash {
  std::uint32_t run = 0, tick = 0;
  std::uint64_t hdr = 0, display = 0;  // frame::hashHdr, frame::hashDisplay
  bool operator==(const FrameHash&) const = default;
};

// Strict mode only: every measured frame is read back (RenderOptions::images) and hashed. On a GPU that readback is
// part of each measured frame's time: strict-mode figures include it, fast-mode figures never do.
bool hashesFrames(const Settings& s);
// Appends the frame's hashes to the result when the settings hash frames (a no-op in fast mode).
void recordFrameHash(BenchResult& r, std::uint32_t run, const frame::Frame& f);

// ---- Reference list ----------------------------------------------------------------------------------------------
//
// A text file, one per set of settings that determines the images: size, debris cap, march steps (and the fixed
// shadow steps), named strict_<W>x<H>_debris<D>_steps<S>.hashes in <traces>/reference/. `--effects` is not part of
// the name: the savings provably never change a bit (docs/ARCHITECTURE.md, "Savings"), so one list serves `all` and
// `needed`. '#' lines are provenance and comments (ignored); then
//
//   radiance-reference 1
//   size 96x54
//   debris 80
//   steps 72
//   shadow_steps 160
//   frame_step 6                          the grid the list was made on (informational: coverage is checked)
//   trace 1 bench_1 0x<XXH3 of the .rtrace file>     one line per run the list covers
//   frames 400                            the number of frame lines that follow
//   1 6 0x<hdr hash> 0x<display hash>     run, tick, hashes; ascending by run, then tick
//
// A list applies to a strict run when its header names the run's settings, the traces of every measured run are
// the files it was made from (name and file hash), and it holds every (run, tick) rendered; then every rendered frame
// is compared. A list at the expected path that does not parse is a failure, never silently skipped.

struct ReferenceTrace {
  std::uint32_t run = 0;
  std::string name;
  std::uint64_t fileHash = 0;
};

struct ReferenceList {
  std::uint32_t width = 0, height = 0, debris = 0, steps = 0, shadowSteps = 0, frameStep = 0;
  std::vector<ReferenceTrace> traces;
  std::vector<FrameHash> frames;
  std::vector<std::string> provenance;  // the '#' lines, without the '#'; written back first
};

// "strict_96x54_debris80_steps72.hashes"
std::string referenceFileName(const Settings& s);
// <tracesDir>/reference/<referenceFileName>
std::string referencePath(const std::string& tracesDir, const Settings& s);
// Bad input (exit 2) naming the line for anything malformed.
Result<ReferenceList> parseReferenceList(std::string_view text);
std::string formatReferenceList(const ReferenceList& list);

struct ReferenceCheck {
  enum class State {
    NotStrict,   // fast mode: the sampled verification only
    NoList,      // strict, but no list applies to these settings (`reason` says why): nothing compared
    Damaged,     // the list at `path` does not parse (`reason`): a failure
    Compared,    // every rendered frame compared
  };
  State state = State::NotStrict;
  std::string path, reason;
  std::uint32_t compared = 0, differing = 0;
  FrameHash firstExpected, firstActual;  // the first differing frame (when differing > 0)
  bool agrees() const { return state != State::Damaged && differing == 0; }
};

// The check of the result's frame hashes against `list` (found at `path`).
ReferenceCheck compareWithReference(const BenchResult& r, const ReferenceList& list, const std::string& path);
// Before a strict run: a list at the settings' path that does not parse is bad input (exit 2), found before anything
// is measured rather than after the whole run. A missing list is fine (the run then says so).
Status checkReferenceReadable(const Settings& s, const std::string& tracesDir);
// Looks for the list of the result's settings under `tracesDir` and compares (NotStrict in fast mode).
ReferenceCheck checkReference(const BenchResult& r, const std::string& tracesDir);

// The summary's lines for the check, each to follow "Verification: "; none in fast mode.
std::vector<std::string> referenceSummary(const BenchResult& r);

// ---- Generator ---------------------------------------------------------------------------------------------------

inline constexpr std::uint32_t kCrossCheckEvery = 50;  // a GPU-made list: one frame in 50 re-rendered on the CPU

struct CrossCheck {
  std::uint32_t checked = 0, frames = 0;  // frames re-rendered by the reference, of all the run's frames
  std::vector<std::string> differing;     // "run 1 tick 606" for each frame that differs
};
// Re-renders frames 0, 50, 100, ... of every measured run (at least one per run) with `reference` at the run's full
// size and compares their hashes with the result's.
Result<CrossCheck> crossCheckFrames(const BenchResult& r, const std::string& tracesDir, frame::Renderer& reference,
                                    const RunHooks& hooks);
// The result as a reference list: refused (check failed) unless the run was strict, complete and its sampled strict
// frames equal the CPU reference's. `provenance` lines are written as '#' comments.
Result<ReferenceList> referenceListOf(const BenchResult& r, std::vector<std::string> provenance);
// `radiance bench --write-reference FILE`: the list's text, with its provenance (the command, device, build, date,
// the cross-check). `crossCheck` (a GPU made the frames): crossCheckFrames first, and no list when a frame differs.
Result<std::string> makeReferenceList(const BenchResult& r, const std::string& tracesDir, frame::Renderer& reference,
                                      const RunHooks& hooks, bool crossCheck);

}  // namespace rad::bench
