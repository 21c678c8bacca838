#!/usr/bin/env bash
# tests/play/play_test.sh RADIANCE OUT TRACE_INPUTS — `radiance play` end to end on the default Vulkan device
# (lavapipe in CI) under Xvfb, with the validation layers on (RADIANCE_VK_VALIDATION=1):
#   1. bad input: an unknown --vsync, a damaged --trace, no display without --headless, a --screenshot tick past the
#      watched trace: exit 2/3, nothing written; watching a trace headless ends with the trace
#   2. the window, keys injected with xdotool (Space, D held ~1 s, 3, V, ], B, F2 twice, a resize), quit with Q: the
#      trace verifies, its inputs hold the presses in order, the RGB split gives 3+ balls, the steps event is there,
#      the validation layers stayed silent; then watched (`--trace`) to its end, in sync. F12 before Q writes a bug
#      report into the default folder, of the tick it was pressed at and the frames a second apart before it; it
#      holds the session's frames (the hashes `render --backend gpu` gives for the written trace) and
#      `report check` reproduces it exactly. In small windows the HUD fits (640x240: no graph, PAUSED on the tick's
#      line, the key map inside) and has its graph where there is room (640x400)
#   3. strict, --no-hud, window at the render size: the screenshot equals `render --backend cpu` of the written
#      trace bit for bit, for the window presenter and for the offscreen presenter (--headless)
#   4. each VSync mode presents with the validation layers silent; a surface without IMMEDIATE falls back and says so
set -euo pipefail
radiance=$(realpath "$1")
out=$2
inputs=$(realpath "$3")
rm -rf "$out"
mkdir -p "$out"
cd "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
export RADIANCE_VK_VALIDATION=1
export XDG_CONFIG_HOME="$PWD/config"  # Mission Control keeps its state here, not in the user's ~/.config
start=$(date +%s)
for tool in Xvfb xdotool compare; do command -v $tool >/dev/null || fail "$tool is not installed (tools/test.sh installs it)"; done

# Pixels of two PNGs: ImageMagick's count of differing pixels (AE), 0 when identical.
same_pixels() {
  local ae
  ae=$(compare -metric AE "$1" "$2" null: 2>&1) || true
  [ "$ae" = "0" ] || fail "$1 and $2 differ in $ae pixels"
}
# Keys go only to a window that shows frames: one sent before the first frame (lavapipe's first use can take
# seconds, more under ASan) waits in the queue with the next, and both would land on the same tick. play says when
# its first frame is shown.
first_frame() {
  for _ in $(seq 1200); do grep -q "^radiance: play: first frame shown after " "$1" && break; sleep 0.1; done
  grep -q "^radiance: play: first frame shown after " "$1" || { cat "$1"; fail "no first frame within 120 s ($1)"; }
  sleep 0.5
}
silent_layers() {
  ! grep -q "Vulkan validation" "$1" || { grep "Vulkan validation" "$1" | head -5; fail "$1: validation messages"; }
  grep -q "validation messages: 0" "$1" || fail "$1: no 'validation messages: 0' summary"
}

# ---- 1. bad input --------------------------------------------------------------------------------------------------
mkdir bad && cd bad
set +e
"$radiance" play --vsync sometimes --headless >log 2>&1; rc=$?
set -e
[ $rc -eq 2 ] || fail "unknown --vsync: exit $rc, wanted 2"
grep -q 'sometimes not in {off,on,triple}' log || fail "unknown --vsync: message: $(cat log)"
"$radiance" record --seed 5 --ticks 120 -o ok.rtrace >/dev/null
head -c 200 ok.rtrace >damaged.rtrace
set +e
"$radiance" play --trace damaged.rtrace --headless >log 2>&1; rc=$?
set -e
[ $rc -eq 2 ] || fail "damaged --trace: exit $rc, wanted 2 ($(cat log))"
set +e
env -u DISPLAY -u WAYLAND_DISPLAY "$radiance" play --size 32x18 >log 2>&1; rc=$?
set -e
[ $rc -eq 3 ] || fail "no display: exit $rc, wanted 3"
grep -q -- "--headless" log || fail "no display: the message does not say --headless: $(cat log)"
set +e
"$radiance" play --trace ok.rtrace --headless --screenshot 121:late.png >log 2>&1; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "tick 121 is after the end of ok.rtrace (120 ticks)" log || fail "screenshot past the trace: exit $rc ($(cat log))"
set +e
"$radiance" play --headless --screenshot 3:shot.jpg --quit-after-ticks 5 >log 2>&1; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "must name a .png file" log || fail "a screenshot named .jpg: exit $rc ($(cat log))"
set +e
"$radiance" play --headless --no-config --config c.json --quit-after-ticks 5 >log 2>&1; rc=$?
set -e
[ $rc -eq 2 ] && grep -q "excludes" log || fail "--no-config with --config: exit $rc ($(cat log))"
set +e
"$radiance" play --headless --no-config --size 16x8 --quit-after-ticks 5 --ui-layout nowhere/ui.json >log 2>&1; rc=$?
set -e
[ $rc -eq 2 ] && grep -q -- "--ui-layout: nowhere/ui.json: folder nowhere does not exist" log ||
  fail "an unwritable --ui-layout: exit $rc ($(cat log))"
[ "$(ls | sort | tr '\n' ' ')" = "damaged.rtrace log ok.rtrace " ] || fail "bad input wrote files: $(ls)"
# Watching headless, nobody can press Q: it ends with the trace (120 ticks, 2 s of game time).
timeout 60 "$radiance" play --trace ok.rtrace --headless --size 16x8 >log 2>&1 || fail "headless watch did not end by itself: $(tail -2 log)"
grep -q "ticks 0..120 of 120; in sync" log || fail "headless watch: $(tail -2 log)"
# Mission Control's state file takes its names in any case, as the command line does; a name outside its set makes
# the file damaged (the defaults and a warning), not another setting.
echo '{"vsync": "ON", "bench": {"preset": "Custom", "effects": "NEEDED", "vsync": "Triple"}}' >upper.json
echo '{"bench": {"effects": "some"}}' >unknown.json
for c in upper unknown; do
  timeout 120 "$radiance" play --headless --presenter ring --size 16x8 --quit-after-ticks 2 --config $c.json \
    --record $c.rtrace >$c.log 2>&1 || fail "config $c: $(tail -2 $c.log)"
done
grep -q "damaged Mission Control config" upper.log && fail "config names in upper case read as damaged: $(cat upper.log)"
grep -q "damaged 'bench' of the Mission Control config unknown.json (effects some)" unknown.log ||
  fail "an unknown bench effects in the config: $(cat unknown.log)"
# A damaged file is never lost to the defaults the session saves: it is kept beside them as .damaged (whole or in
# part damaged), and the message is the parser's, not its exception's name.
printf 'not json{' >whole.json
timeout 120 "$radiance" play --headless --presenter ring --size 16x8 --quit-after-ticks 2 --config whole.json >whole.log 2>&1 ||
  fail "config whole: $(tail -2 whole.log)"
grep -q "damaged Mission Control config whole.json (parse error at line 1" whole.log || fail "a damaged config: $(cat whole.log)"
grep -q "json.exception" whole.log unknown.log && fail "the warning names the parser's exception: $(cat whole.log unknown.log)"
grep -q "kept as whole.json.damaged" whole.log || fail "a damaged config is not said to be kept: $(cat whole.log)"
[ "$(cat whole.json.damaged)" = 'not json{' ] || fail "the damaged config was not kept as it was"
[ "$(cat unknown.json.damaged)" = '{"bench": {"effects": "some"}}' ] || fail "a config damaged in part was not kept as it was"
python3 -c 'import json; json.load(open("whole.json"))["bench"]' || fail "no fresh config was written: $(cat whole.json)"
# A bad part costs that part alone: the bench settings' bad size does not take the saved VSync with it.
echo '{"vsync": "triple", "bench": {"preset": "custom", "size": "9999x9999"}}' >part.json
timeout 120 "$radiance" play --headless --presenter ring --size 16x8 --quit-after-ticks 2 --config part.json >part.log 2>&1 ||
  fail "config part: $(tail -2 part.log)"
grep -q "damaged 'bench' of the Mission Control config part.json" part.log || fail "a bad bench size: $(cat part.log)"
grep -q "vsync triple" part.log || fail "a bad bench size cost the saved VSync too: $(cat part.log)"
# --vsync on the command line is for its run: the saved mode stays, and with none saved the default is written.
timeout 120 "$radiance" play --headless --presenter ring --size 16x8 --quit-after-ticks 2 --config part.json \
  --vsync on >part2.log 2>&1 || fail "config --vsync: $(tail -2 part2.log)"
grep -q "vsync on" part2.log || fail "--vsync on was not used: $(cat part2.log)"
timeout 120 "$radiance" play --headless --presenter ring --size 16x8 --quit-after-ticks 2 --config fresh.json \
  --vsync on >fresh.log 2>&1 || fail "fresh config --vsync: $(tail -2 fresh.log)"
python3 -c 'import json,sys; v=[json.load(open(f))["vsync"] for f in sys.argv[1:]]; assert v==["triple","off"], v' part.json fresh.json ||
  fail "a --vsync given for one run was saved as the default: $(cat part.json fresh.json)"
# --debris 0 is no debris: the session equals a recorded one that presses the debris switch at tick 0.
timeout 120 "$radiance" play --headless --presenter ring --size 16x8 --debris 0 --seed 3 --quit-after-ticks 30 \
  --no-config --record nodebris.rtrace >nodebris.log 2>&1 || fail "--debris 0: $(tail -2 nodebris.log)"
echo "0 debris" >nodebris.script
"$radiance" record --seed 3 --ticks 30 --script nodebris.script -o nodebris_recorded.rtrace >/dev/null
[ "$("$radiance" trace info nodebris.rtrace | grep 'final hash')" = "$("$radiance" trace info nodebris_recorded.rtrace | grep 'final hash')" ] ||
  fail "--debris 0 did not play as debris switched off at tick 0"
# Watching a trace takes the saved VSync (and window) as the game does, and leaves the file as it was.
before=$(md5sum <part.json)
timeout 60 "$radiance" play --trace ok.rtrace --headless --size 16x8 --config part.json >watchcfg.log 2>&1 ||
  fail "watch with a config: $(tail -2 watchcfg.log)"
grep -q "vsync triple" watchcfg.log || fail "watching did not take the saved VSync: $(cat watchcfg.log)"
[ "$(md5sum <part.json)" = "$before" ] || fail "watching a trace rewrote the config: $(cat part.json)"
cd ..
echo "  bad input: exit 2 (vsync), 2 (damaged trace), 3 (no display), 2 (screenshot past the trace, not .png), 2 (--no-config --config), nothing written; a headless watch ends with its trace; config names in any case, unknown ones refused, a bad part alone ignored, --vsync not saved, --debris 0; watching reads the config, never writes it"

# ---- Xvfb ----------------------------------------------------------------------------------------------------------
display=""
for n in $(seq $((100 + $$ % 100)) 299); do
  [ -e /tmp/.X$n-lock ] || [ -e /tmp/.X11-unix/X$n ] && continue
  Xvfb ":$n" -screen 0 640x480x24 -nolisten tcp >xvfb.log 2>&1 &
  xvfb=$!
  for _ in $(seq 50); do [ -e /tmp/.X11-unix/X$n ] && break; sleep 0.1; done
  if kill -0 $xvfb 2>/dev/null && [ -e /tmp/.X11-unix/X$n ]; then display=":$n"; break; fi
done
[ -n "$display" ] || fail "Xvfb did not start"
trap 'kill $xvfb 2>/dev/null || true' EXIT
export DISPLAY=$display

# ---- 2. the window, played with keys -------------------------------------------------------------------------------
"$radiance" play --size 64x36 --seed 11 --record keys.rtrace >keys.log 2>&1 &
game=$!
wid=$(timeout 60 xdotool search --sync --name '^Radiance$' | head -1) || fail "no window appeared"
xdotool windowfocus --sync "$wid" 2>/dev/null || true
first_frame keys.log
key() { xdotool key --clearmodifiers "$@"; sleep 0.6; }
key space
xdotool keydown d; sleep 1.2; xdotool keyup d; sleep 0.4
key 3
key v
key bracketright
key b
key F2
key F2
xdotool windowsize "$wid" 96 54; sleep 1
key F12
for _ in $(seq 600); do grep -q "^bug report of .* written to " keys.log && break; sleep 0.1; done
key q
timeout 90 tail --pid=$game -f /dev/null || { kill $game; fail "play did not quit on Q"; }
wait $game || { cat keys.log; fail "play exited $?"; }
[ -f keys.rtrace ] || fail "no trace written"
grep -q "trace written to keys.rtrace" keys.log || fail "the exit line does not name the trace: $(tail -3 keys.log)"
"$radiance" trace verify keys.rtrace >verify.log || { cat verify.log; fail "the played trace does not verify"; }
"$inputs" keys.rtrace >inputs.txt
first() { awk -v b="$1" '$2 == b { print $1; exit }' inputs.txt; }
launch=$(first launch); right=$(first right); rgb=$(first rgb); debris=$(first debris); autoplay=$(first autoplay)
rights=$(grep -c ' right$' inputs.txt || true)
for v in launch right rgb debris autoplay; do [ -n "${!v}" ] || { cat inputs.txt; fail "no '$v' input recorded"; }; done
[ "$launch" -lt "$right" ] && [ "$right" -lt "$rgb" ] && [ "$rgb" -lt "$debris" ] && [ "$debris" -lt "$autoplay" ] ||
  { cat inputs.txt; fail "inputs out of order: launch $launch, right $right, rgb $rgb, debris $debris, autoplay $autoplay"; }
[ "$rights" -ge 2 ] || fail "D held ~1 s gave $rights tick(s) of 'right'"
for v in launch rgb debris autoplay; do
  [ "$(grep -c " $v\$" inputs.txt)" -eq 1 ] || fail "'$v' pressed once but recorded $(grep -c " $v\$" inputs.txt) times"
done
balls=$("$radiance" trace dump keys.rtrace --tick $((rgb + 1)) --json | grep -c '"state": "flying"\|"state": "held"' || true)
[ "$balls" -ge 3 ] || fail "after the RGB split (tick $rgb): $balls balls"
"$radiance" trace info keys.rtrace --json >info.json
ticks_played=$(grep -o '"ticks": [0-9]*' info.json | grep -o '[0-9]*$')
tr -d ' \n' <info.json | grep -q '"setting":"steps","tick":[0-9]*,"value":80.0}' || { cat info.json; fail "no steps 80 render event"; }
grep -q "vsync on" keys.log && grep -q "vsync triple" keys.log || fail "F2 did not switch vsync: $(cat keys.log)"
silent_layers keys.log
echo "  window + keys: launch@$launch right@$right x$rights rgb@$rgb ($balls balls) debris@$debris autoplay@$autoplay; verifies; $(grep -o 'validation messages: 0' keys.log)"

# F12: the bug report, in the default folder. Its frames: the tick F12 was taken at and up to three before it, a
# second apart (base/limits.h: kWindowReportFrames, kWindowReportSpacingTicks), all within the session.
line=$(grep -m1 "^bug report of .* written to " keys.log) || { cat keys.log; fail "F12: no 'bug report ... written to' line"; }
rep=$(sed -n 's/.* written to \([^ ]*\) (.*/\1/p' <<<"$line")
case "$rep" in radiance-results/reports/radiance_report_*.rreport) ;; *) fail "F12: not the default folder: $line";; esac
[ -f "$rep" ] || fail "F12: $rep does not exist"
[ "$(ls radiance-results/reports)" = "$(basename "$rep")" ] || fail "F12: other files left: $(ls radiance-results/reports)"
"$radiance" report info --json "$rep" >report_info.json || fail "report info $rep"
report_frames=$(python3 - "$line" report_info.json "$ticks_played" <<'PY'
import json, re, sys
line, info, played = sys.argv[1], json.load(open(sys.argv[2])), int(sys.argv[3])
m = re.search(r"^bug report of ticks? (\d+)(?:\.\.(\d+))? \(", line)
assert m, f"the line does not name the ticks: {line}"
first, last = int(m.group(1)), int(m.group(2) or m.group(1))
want = [last - k * 60 for k in (3, 2, 1, 0) if last >= k * 60]
got = [f["tick"] for f in info["frames"]]
assert got == want and want[0] == first, f"frames {got}, wanted {want} (the line says {first}..{last})"
assert 0 < last <= played, f"report at tick {last}, the session played {played}"
t = info["trace"]
assert t["ticks"] == last and t["name"] == "keys.rtrace", f"the report's trace: {t}"
s = info["settings"]
assert (s["width"], s["height"], s["mode"]) == (64, 36, "fast"), f"settings {s}"
print(last if first == last else f"{first}:{last}:60")
PY
) || fail "F12: report info --json does not hold what the line says"
"$radiance" render --trace keys.rtrace --backend gpu --frames "$report_frames" --size 64x36 --mode fast --no-exr \
  -o report_render >/dev/null 2>&1 || fail "render of frames $report_frames"
python3 - report_info.json report_render/render.json <<'PY' || fail "F12: the report's frames are not the session's"
import json, sys
rep, ren = (json.load(open(p)) for p in sys.argv[1:])
a = [(f["tick"], f["hdr_hash"], f["display_hash"]) for f in rep["frames"]]
b = [(f["tick"], f["hdr_hash"], f["display_hash"]) for f in ren["frames"]]
assert a == b, f"report {a}, render {b}"
PY
"$radiance" report check "$rep" >report_check.log 2>&1 || { cat report_check.log; fail "F12: report check exits $?"; }
grep -q "REPRODUCED exactly" report_check.log || fail "F12: report check: $(tail -1 report_check.log)"
echo "  F12: $(sed 's/ (.*//' <<<"$line") ($(grep -o '[0-9.]* s)$' <<<"$line"); the session's frames; report check: reproduced"

# Watched to the end in the window, the recorded hashes checked every tick.
ticks=$(grep -o '"ticks": [0-9]*' info.json | grep -o '[0-9]*$')
"$radiance" play --trace keys.rtrace --quit-after-ticks "$ticks" --no-hud >watch.log 2>&1 &
watcher=$!
wid=$(timeout 60 xdotool search --sync --name 'watching' | head -1) || fail "no watch window"
first_frame watch.log
xdotool windowfocus --sync "$wid" 2>/dev/null || true
xdotool key --clearmodifiers End
timeout 120 tail --pid=$watcher -f /dev/null || { kill $watcher; fail "watching did not end"; }
wait $watcher || { cat watch.log; fail "watch exited $?"; }
grep -q "in sync with the recording" watch.log || fail "watch: $(cat watch.log)"
silent_layers watch.log
echo "  watch: $ticks ticks, in sync"

# The HUD in a small window (--ui-layout gives its windows' rectangles): at 640x240 it leaves its graph and settings
# out and fits, PAUSED shares the tick's line (pausing adds no line, which would be cut off for a frame), and the key
# map fits as well (it scrolls); at 640x400 the graph and the settings are there. A watch shows the most lines.
"$radiance" record --seed 8 --ticks 7200 --autoplay -o long.rtrace >/dev/null || fail "record long.rtrace"
rect() { python3 -c 'import json, sys; r = json.load(open(sys.argv[1])).get(sys.argv[2]); print(*(r or ["none"]))' "$@"; }
settle() { sleep 2; }  # an auto-sized window takes its size from the frame before's content
declare -A hud_height
for size in 640x240 640x400; do
  height=${size#*x}
  "$radiance" play --trace long.rtrace --window $size --size 64x36 --ui-layout hud_$size.json >hud_$size.log 2>&1 &
  watcher=$!
  wid=$(timeout 60 xdotool search --sync --name 'watching' | head -1) || fail "HUD $size: no watch window"
  first_frame hud_$size.log
  xdotool windowfocus --sync "$wid" 2>/dev/null || true
  settle
  read -r _ y _ h < <(rect hud_$size.json "HUD window")
  [ "$h" != "" ] && [ "$y" != none ] || fail "HUD $size: no HUD in the layout: $(cat hud_$size.json)"
  [ $((y + h)) -le "$height" ] || fail "HUD $size: the HUD runs off the window (y $y, height $h)"
  key space; settle
  read -r _ _ _ paused_h < <(rect hud_$size.json "HUD window")
  [ "$paused_h" = "$h" ] || fail "HUD $size: pausing changed the HUD's height ($h -> $paused_h)"
  key F1; settle
  read -r kx ky kw kh < <(rect hud_$size.json "key map window")
  [ "$kx" != none ] || fail "HUD $size: F1 showed no key map: $(cat hud_$size.json)"
  [ "$kx" -ge 0 ] && [ $((ky + kh)) -le "$height" ] && [ $((kx + kw)) -le 640 ] ||
    fail "HUD $size: the key map runs off the window ($kx $ky $kw $kh)"
  key q
  timeout 60 tail --pid=$watcher -f /dev/null || { kill $watcher; fail "HUD $size: Q did not end the watch"; }
  hud_height[$size]=$h
done
# The graph alone is 36 px high: the taller window's HUD has it (and the settings' lines), the small one's not.
[ "${hud_height[640x400]}" -ge $((hud_height[640x240] + 36)) ] ||
  fail "HUD: 640x400 shows no more than 640x240 (${hud_height[640x400]} against ${hud_height[640x240]} px)"
echo "  HUD: fits 640x240 (${hud_height[640x240]} px high, paused the same, the key map inside), full at 640x400 (${hud_height[640x400]} px)"

# ---- 3. strict screenshots equal the CPU reference -----------------------------------------------------------------
printf '2 launch\n6 right 10\n14 rgb\n16 steps 64\n' >strict.txt
for presenter in window headless; do
  flag=""; [ $presenter = headless ] && flag=--headless
  "$radiance" play $flag --size 48x27 --mode strict --no-hud --seed 4 --script strict.txt --quit-after-ticks 24 \
    --screenshot 18:$presenter.png --record $presenter.rtrace >$presenter.log 2>&1 || { cat $presenter.log; fail "$presenter strict run"; }
  "$radiance" render --trace $presenter.rtrace --backend cpu --frames 18 --size 48x27 --mode strict --no-exr \
    -o cpu_$presenter >/dev/null
  same_pixels $presenter.png cpu_$presenter/frame_000018.png
  silent_layers $presenter.log
done
grep -q "offscreen ring" headless.log || fail "--headless did not use the offscreen ring here"
echo "  strict screenshots: window and offscreen ring identical to the CPU reference"

# ---- 4. VSync modes ------------------------------------------------------------------------------------------------
for mode in off on triple; do
  "$radiance" play --size 32x18 --seed 2 --vsync $mode --quit-after-ticks 12 --record v_$mode.rtrace >v_$mode.log 2>&1 ||
    { cat v_$mode.log; fail "vsync $mode"; }
  silent_layers v_$mode.log
  grep -q "played 12 ticks" v_$mode.log || fail "vsync $mode: $(tail -2 v_$mode.log)"
done
RADIANCE_PLAY_PRESENT_MODES=fifo "$radiance" play --size 32x18 --seed 2 --vsync off --quit-after-ticks 6 \
  --record fallback.rtrace >fallback.log 2>&1 || { cat fallback.log; fail "fallback run"; }
grep -q "IMMEDIATE unsupported by this surface, fell back to FIFO" fallback.log || fail "no fallback message: $(cat fallback.log)"
silent_layers fallback.log
"$radiance" play --headless --size 32x18 --seed 2 --vsync on --quit-after-ticks 6 --record ring_on.rtrace >ring_on.log 2>&1 ||
  { cat ring_on.log; fail "ring vsync on"; }
silent_layers ring_on.log
echo "  vsync off/on/triple presented with silent layers; IMMEDIATE -> FIFO fallback said so"
echo "play test passed in $(( $(date +%s) - start )) s"
