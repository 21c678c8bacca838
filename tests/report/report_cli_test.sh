#!/usr/bin/env bash
# tests/report/report_cli_test.sh RADIANCE OUT TRACES — `radiance report` end to end on the default Vulkan device
# (lavapipe in CI), at 64x36 over three frames of test_short:
#   1. create -> check reproduces exactly (exit 0) in strict mode and in fast mode; info and info --json; extract
#      writes the embedded trace and a render command that gives the report's frames
#   2. the fast report checked in strict mode: exit 1, every frame named "reporter differs from the reference"; the
#      strict report checked in fast mode: refused (exit 2), nothing to compare
#   3. bad input: truncated, foreign (a trace, text), newer version, flipped byte, missing file, a folder -> exit 2 with one line;
#      create into a missing folder -> exit 2 and nothing written; no Vulkan driver -> exit 3; Ctrl-C (SIGINT) during
#      create -> exit 1, nothing written (not even a temporary file)
#   4. the check's page in headless Chromium: no script error, every frame and image present; screenshot in OUT
set -euo pipefail
radiance=$1
out=$2
traces=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
status() { set +e; "$@" >"$out/last.out" 2>"$out/last.err"; echo $?; set -e; }
trace="$traces/test_short.rtrace"
common=(--trace "$trace" --frames 10:50:20 --size 64x36)

# ---- 1. reproduces exactly ----------------------------------------------------------------------------------------
s=$(status "$radiance" report create "${common[@]}" --mode strict --with-reference --note "strict on lavapipe" -o "$out/strict.rreport")
[ "$s" = 0 ] || { cat "$out/last.err"; fail "create strict exits $s"; }
s=$(status "$radiance" report check "$out/strict.rreport" -o "$out/strict-page")
[ "$s" = 0 ] || { cat "$out/last.out" "$out/last.err"; fail "check of a strict report exits $s, expected 0"; }
grep -q 'REPRODUCED exactly (3 frames)' "$out/last.out" || fail "strict check does not say reproduced"
[ "$(grep -c ': all agree$' "$out/last.out")" = 3 ] || fail "strict check: three frames should agree"
echo "strict: create -> check exit 0, 3 frames agree"

s=$(status "$radiance" report create "${common[@]}" --mode fast -o "$out/fast.rreport")
[ "$s" = 0 ] || { cat "$out/last.err"; fail "create fast exits $s"; }
s=$(status "$radiance" report check "$out/fast.rreport")
[ "$s" = 0 ] || { cat "$out/last.out" "$out/last.err"; fail "check of a fast report exits $s, expected 0"; }
grep -q 'fast mode' "$out/last.out" || fail "the fast report was not checked in fast mode"
echo "fast: create -> check exit 0 (the reporter's own device hashes)"

s=$(status "$radiance" report info "$out/strict.rreport")
[ "$s" = 0 ] || fail "info exits $s"
grep -q 'note      strict on lavapipe' "$out/last.out" || fail "info lacks the note"
grep -q '50 of 300 ticks kept' "$out/last.out" || fail "info: the trace was not cut at the last frame"
s=$(status "$radiance" report info "$out/strict.rreport" --json)
[ "$s" = 0 ] || fail "info --json exits $s"
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["format"]=="radiance-report" and len(j["frames"])==3 and j["device"]["uuid"] and j["settings"]["mode"]=="strict" and j["frames"][0]["reference"]["hdr_differing_pixels"]==0, j' "$out/last.out" ||
  fail "info --json is not what the report holds"
echo "info: text and JSON"
# A note with terminal escapes (a report from anywhere) is shown with its control characters spelled out.
s=$(status "$radiance" report create --trace "$trace" --frames 10 --size 16x9 --backend cpu \
  --note $'red \e[31mRED\e[0m\nline' -o "$out/escapes.rreport")
[ "$s" = 0 ] || { cat "$out/last.err"; fail "create with escapes in the note exits $s"; }
s=$(status "$radiance" report info "$out/escapes.rreport")
[ "$s" = 0 ] || fail "info of a note with escapes exits $s"
grep -qF 'note      red \x1b[31mRED\x1b[0m\x0aline' "$out/last.out" || { cat "$out/last.out"; fail "the note's escapes are not spelled out"; }
if LC_ALL=C grep -q $'\e' "$out/last.out"; then fail "report info wrote a raw escape character"; fi
echo "info: a note's control characters spelled out, none raw"
# extract: the embedded trace as a file, and the render command it prints gives the report's own frames (the HDR
# hashes of report info --json). A debris cap the report was made with shows in info, text and JSON.
s=$(status "$radiance" report create --trace "$trace" --frames 20:60:20 --size 32x18 --debris-cap 320 -o "$out/cap.rreport")
[ "$s" = 0 ] || { cat "$out/last.err"; fail "create with --debris-cap exits $s"; }
s=$(status "$radiance" report info "$out/cap.rreport")
grep -q '(seed 7, level 1, debris cap 320), 60 of 300 ticks kept' "$out/last.out" || { cat "$out/last.out"; fail "info does not show the trace's cap"; }
s=$(status "$radiance" report extract "$out/cap.rreport" -o "$out/extracted trace.rtrace")
[ "$s" = 0 ] || { cat "$out/last.err"; fail "extract exits $s"; }
"$radiance" trace verify "$out/extracted trace.rtrace" >/dev/null || fail "the extracted trace does not verify"
line=$(grep '^  radiance render ' "$out/last.out") || { cat "$out/last.out"; fail "extract printed no render command"; }
eval "\"$radiance\" ${line#  radiance } --no-exr -o \"$out/extracted-render\"" >/dev/null || fail "the printed command fails: $line"
"$radiance" report info "$out/cap.rreport" --json >"$out/cap.json"
python3 - "$out/cap.json" "$out/extracted-render/render.json" <<'PY' || fail "the printed render command does not give the report's frames"
import json, sys
info, ren = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert info["trace"]["debris_cap"] == 320, info["trace"]
a = [(f["tick"], f["hdr_hash"]) for f in info["frames"]]
b = [(f["tick"], f["hdr_hash"]) for f in ren["frames"]]
assert a == b and len(a) == 3, (a, b)
PY
# A fast report's command renders on the GPU in fast mode, as the reporter did (render's default back end, the CPU,
# renders strict only): its frames are the reporter's, the same device here.
s=$(status "$radiance" report extract "$out/fast.rreport" -o "$out/fast.rtrace")
[ "$s" = 0 ] || { cat "$out/last.err"; fail "extract of the fast report exits $s"; }
line=$(grep '^  radiance render ' "$out/last.out") || fail "extract printed no render command for the fast report"
grep -q -- '--backend gpu .*--mode fast' <<<"$line" || fail "the fast report's command: $line"
eval "\"$radiance\" ${line#  radiance } --no-exr -o \"$out/fast-render\"" >/dev/null || fail "the printed command fails: $line"
"$radiance" report info "$out/fast.rreport" --json >"$out/fast.json"
python3 - "$out/fast.json" "$out/fast-render/render.json" <<'PY' || fail "the fast report's command does not give its frames"
import json, sys
info, ren = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert [(f["tick"], f["hdr_hash"]) for f in info["frames"]] == [(f["tick"], f["hdr_hash"]) for f in ren["frames"]]
PY
s=$(status "$radiance" report extract "$out/cap.rreport" -o "$out/cap.rreport")
[ "$s" = 2 ] && grep -q "is the report itself" "$out/last.err" || fail "extract onto the report itself exits $s"
s=$(status "$radiance" report extract "$out/cap.rreport" -o "$out/no/such/folder/x.rtrace")
[ "$s" = 2 ] || fail "extract into a missing folder exits $s, expected 2"
echo "extract: the trace verifies, the printed render commands give the strict and fast reports' frames; info shows debris cap 320; the report itself or a missing folder refused"

# ---- 2. made in fast, checked in strict ---------------------------------------------------------------------------
s=$(status "$radiance" report check "$out/fast.rreport" --mode strict -o "$out/fast-page")
[ "$s" = 1 ] || { cat "$out/last.out" "$out/last.err"; fail "a fast report checked strict exits $s, expected 1"; }
for t in 10 30 50; do
  grep -q "tick    $t: reporter differs from the reference" "$out/last.out" || { cat "$out/last.out"; fail "tick $t not named"; }
done
grep -q 'DIFFERS (3 of 3 frames); fast frames checked in strict mode, as expected' "$out/last.out" || fail "the summary does not count three frames"
grep -q "note: the report's frames are fast" "$out/last.out" || fail "no note that fast frames never equal the strict reference"
echo "fast report checked strict: exit 1, ticks 10, 30, 50 named"

# The other way round compares nothing: fast frames never equal strict ones bit for bit.
s=$(status "$radiance" report check "$out/strict.rreport" --mode fast)
[ "$s" = 2 ] || { cat "$out/last.out" "$out/last.err"; fail "a strict report checked fast exits $s, expected 2"; }
grep -q "frames are strict: a fast local render cannot be compared" "$out/last.err" || fail "strict report checked fast: no reason given"
echo "strict report checked fast: refused (exit 2)"

# ---- 3. bad input -------------------------------------------------------------------------------------------------
refused() {  # file, expected text
  local s
  s=$(status "$radiance" report check "$1")
  [ "$s" = 2 ] || { cat "$out/last.err"; fail "$1: exit $s, expected 2"; }
  [ "$(wc -l <"$out/last.err")" = 1 ] || { cat "$out/last.err"; fail "$1: not one line"; }
  grep -q "$2" "$out/last.err" || { cat "$out/last.err"; fail "$1: message lacks '$2'"; }
  s=$(status "$radiance" report info "$1")
  [ "$s" = 2 ] || fail "info $1: exit $s, expected 2"
}
size=$(stat -c %s "$out/strict.rreport")
for n in 0 7 39 40 100 $((size / 2)) $((size - 1)); do
  head -c "$n" "$out/strict.rreport" >"$out/cut_$n.rreport"
  refused "$out/cut_$n.rreport" "truncated\|empty\|claims\|checksum"
done
refused "$trace" "this is a trace"
# ... and the other way round: the trace commands name the report's.
s=$(status "$radiance" trace info "$out/strict.rreport")
[ "$s" = 2 ] && grep -q 'this is a bug report (.rreport), not a trace: `radiance report extract` writes its trace' "$out/last.err" ||
  { cat "$out/last.err"; fail "trace info on a report: exit $s"; }
echo "just some text, long enough to fill a header and then some more" >"$out/text.rreport"
refused "$out/text.rreport" "not a Radiance bug report"
cp "$out/strict.rreport" "$out/newer.rreport"
printf '\x02' | dd of="$out/newer.rreport" bs=1 seek=12 conv=notrunc status=none
refused "$out/newer.rreport" "newer than this build reads"
cp "$out/strict.rreport" "$out/flipped.rreport"
printf '\x5a' | dd of="$out/flipped.rreport" bs=1 seek=$((size / 2)) conv=notrunc status=none
refused "$out/flipped.rreport" "checksum mismatch"
refused "$out/missing.rreport" "no such file"
mkdir -p "$out/folder.rreport"
refused "$out/folder.rreport" "is a directory, not a bug report"
s=$(status "$radiance" report create "${common[@]}" -o "$out/no/such/dir/x.rreport")
[ "$s" = 2 ] || fail "create into a missing folder exits $s"
[ ! -e "$out/no" ] || fail "create left something behind"
s=$(status "$radiance" report create "${common[@]}" --frames 400 -o "$out/past.rreport")
[ "$s" = 2 ] && [ ! -e "$out/past.rreport" ] || fail "a frame past the trace's end: exit $s"
echo "bad input: 7 truncations, a trace, text, a newer version, a flipped byte, a missing file, a folder: exit 2, one line each"
s=$(status env VK_ICD_FILENAMES=/nonexistent.json VK_DRIVER_FILES=/nonexistent.json "$radiance" report check "$out/strict.rreport" -o "$out/nodev")
[ "$s" = 3 ] || { cat "$out/last.err"; fail "check without a Vulkan driver exits $s, expected 3"; }
[ "$(wc -l <"$out/last.err")" = 1 ] || fail "no device: not one line"
[ ! -e "$out/nodev" ] || fail "no device: something was written"
echo "no Vulkan driver: exit 3, one line, no page"
# Ctrl-C once the first frame is rendered (29 frames to go): create stops after its frame and writes nothing.
mkdir "$out/stopped"
"$radiance" report create --trace "$trace" --frames 0:280:10 --size 96x54 --mode strict -o "$out/stopped/x.rreport" \
  >"$out/stopped.out" 2>"$out/stopped.err" &
pid=$!
for _ in $(seq 600); do grep -q 'render .*tick' "$out/stopped.err" && break; sleep 0.1; done
kill -INT "$pid"
s=0
wait "$pid" || s=$?
[ "$s" = 1 ] || { cat "$out/stopped.err"; fail "create interrupted by SIGINT exits $s, expected 1"; }
grep -q "stopped: nothing written" "$out/stopped.err" || { cat "$out/stopped.err"; fail "SIGINT: no 'nothing written' message"; }
[ -z "$(ls -A "$out/stopped")" ] || fail "SIGINT during create left files: $(ls -A "$out/stopped")"
echo "Ctrl-C during create: exit 1, nothing written"

# ---- 4. the page in Chromium --------------------------------------------------------------------------------------
source "$(dirname "$0")/../browser.sh"
for page in strict fast; do
  html="$out/$page-page/check.html"
  [ -s "$html" ] || fail "$page: no page written"
  grep -q 'src="http\|src="//\|href="http' "$html" && fail "$page: the page loads something from the network"
  browser --virtual-time-budget=5000 --dump-dom "file://$html" >"$out/$page.dom" 2>"$out/$page.console" ||
    fail "chromium could not load $html"
  if grep -E 'Uncaught|SyntaxError|ReferenceError|TypeError' "$out/$page.console"; then fail "$page: script error"; fi
  grep -q '<div id="errors" hidden="">' "$out/$page.dom" || fail "$page: the page reported an error"
  grep -q 'data-ready="yes"' "$out/$page.dom" || fail "$page: the page script did not run"
  grep -q 'data-frames="3"' "$out/$page.dom" || fail "$page: not three frames"
  [ "$(grep -o 'data:image/png;base64' "$out/$page.dom" | wc -l)" = 15 ] || fail "$page: expected 15 images"
  browser --window-size=1300,1500 --virtual-time-budget=5000 --screenshot="$out/$page.png" "file://$html" 2>/dev/null ||
    fail "$page: no screenshot"
  [ "$(stat -c %s "$out/$page.png")" -gt 20000 ] || fail "$page: the screenshot is blank"
done
grep -q 'data-differing="0"' "$out/strict.dom" || fail "strict page: frames marked differing"
grep -q 'data-differing="3"' "$out/fast.dom" || fail "fast-checked-strict page: three frames should be marked"
echo "pages: no script error, 3 frames and 15 images each; screenshots $out/strict.png, $out/fast.png"
