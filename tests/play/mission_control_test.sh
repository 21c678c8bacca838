#!/usr/bin/env bash
# tests/play/mission_control_test.sh RADIANCE OUT TRACE_INPUTS ACTIONS_TEST [BENCH_SIZE] — Mission Control end to end on the default
# Vulkan device (lavapipe in CI) under Xvfb, driven only by xdotool clicks at the rectangles `--ui-layout` writes:
#   1. every control of the action table is drawn where the layout says (the live panel, the dialog, the results)
#   2. clicks on "no debris", the "ray steps" slider, "+1" and "RGB", then "quit": the written trace verifies and holds
#      those changes, in that order, at their ticks; the config file is written, and a damaged one is ignored with a
#      warning. Before "quit", "pause" then "Save bug report": a report in --report-dir of the paused tick (the trace's
#      last) and the frames a second apart before it, that `report check` reproduces exactly; the panel says where
#   3. "Launch Benchmark" -> custom, BENCH_SIZE (24x14 unless given; the slow test runs 96x54), every 6th tick (lavapipe renders a few frames a second), single run -> "Start": the three result files, verified; `radiance score`
#      re-scores the CSV to the JSON's score; `radiance bench` with the same settings gives the same result in every
#      field but the times; "Open report" without xdg-open says so; a second benchmark cancelled with Esc keeps its
#      files, marked incomplete; a third ended with Q keeps its files too and quits play
set -euo pipefail
radiance=$(realpath "$1")
out=$2
inputs=$(realpath "$3")
actions=$(realpath "$4")
bench_size=${5:-24x14}
rm -rf "$out"
mkdir -p "$out"
cd "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
export XDG_CONFIG_HOME="$PWD/config"
start=$(date +%s)
for tool in Xvfb xdotool python3 import; do command -v $tool >/dev/null || fail "$tool is not installed (tools/test.sh installs it)"; done

display=""
for n in $(seq $((300 + $$ % 100)) 499); do
  [ -e /tmp/.X$n-lock ] || [ -e /tmp/.X11-unix/X$n ] && continue
  Xvfb ":$n" -screen 0 1280x800x24 -nolisten tcp >xvfb.log 2>&1 &
  xvfb=$!
  for _ in $(seq 50); do [ -e /tmp/.X11-unix/X$n ] && break; sleep 0.1; done
  if kill -0 $xvfb 2>/dev/null && [ -e /tmp/.X11-unix/X$n ]; then display=":$n"; break; fi
done
[ -n "$display" ] || fail "Xvfb did not start"
game=""
trap 'kill $xvfb 2>/dev/null || true; [ -n "$game" ] && kill $game 2>/dev/null || true' EXIT
export DISPLAY=$display

click() {  # click LABEL [fraction across, default 0.5] [wait s]
  local r x y w h i
  # Where it is now and still is a moment later: a window that has just opened sizes itself over its first frames,
  # and a click at its first position can miss (more likely in the slow sanitized build).
  r=$(rect "$1" "${3:-30}")
  for i in $(seq 20); do
    sleep 0.3
    local again
    again=$(rect "$1" "${3:-30}")
    [ "$again" = "$r" ] && break
    r=$again
  done
  read -r x y w h <<<"$r"
  local fx=${2:-0.5}
  xdotool mousemove --window "$wid" "$(python3 -c "print(int($x + $w * $fx))")" $((y + h / 2))
  sleep 0.15
  xdotool click 1
  sleep 0.7
}
# python3 - LABEL < layout.json prints the rectangle or fails.
rect() {
  local label=$1 wait=${2:-30} i
  for i in $(seq $((wait * 10))); do
    if [ -s layout.json ] && python3 -c '
import json, sys
r = json.load(open("layout.json")).get(sys.argv[1])
if not r: sys.exit(1)
print(*r)' "$label" 2>/dev/null; then return 0; fi
    sleep 0.1
  done
  fail "control '$label' never appeared in the layout ($(tr -d '\n ' <layout.json 2>/dev/null | head -c 300))"
}
seen=seen.txt
: >$seen
remember() { python3 -c 'import json; print("\n".join(json.load(open("layout.json"))))' >>$seen; }

# ---- 1 + 2. the panel's controls into the trace ---------------------------------------------------------------------
"$radiance" play --size 64x36 --window 1280x720 --seed 3 --ui-layout layout.json --record panel.rtrace \
  --report-dir mc_reports >panel.log 2>&1 &
game=$!
wid=$(timeout 60 xdotool search --sync --name '^Radiance$' | head -1) || fail "no window appeared"
rect quit 90 >/dev/null
remember
click "no debris"
click "ray steps" 0.75
click "+1"
click "RGB"
click "Launch Benchmark"
rect "Close dialog" >/dev/null
click custom
rect "custom size (WxH)" >/dev/null
remember
click "custom size (WxH)"
xdotool type --delay 100 "99x"; sleep 0.5  # a size left half-typed: never saved (the last good one stays)
click "Close dialog"
click pause
click "Save bug report"
for _ in $(seq 600); do grep -q "^bug report of .* written to " panel.log && break; sleep 0.1; done
rect "bug report notice" 60 >/dev/null  # the panel is back (the save showed its own view), with the notice
sleep 0.5
import -window "$wid" report_saved.png
click quit
timeout 90 tail --pid=$game -f /dev/null || fail "play did not quit on the 'quit' control"
wait $game || { cat panel.log; fail "play exited $?"; }
game=""
"$radiance" trace verify panel.rtrace >verify.log || { cat verify.log; fail "the trace does not verify"; }
"$inputs" panel.rtrace >inputs.txt
first() { awk -v b="$1" '$2 == b { print $1; exit }' inputs.txt; }
debris=$(first debris); split=$(first split); rgb=$(first rgb)
for v in debris split rgb; do [ -n "${!v}" ] || { cat inputs.txt; fail "no '$v' input from its control"; }; done
"$radiance" trace info panel.rtrace --json >info.json
steps=$(python3 -c '
import json
e = [x for x in json.load(open("info.json"))["render_events"] if x["setting"] == "steps"]
print(len(e), int(e[0]["tick"]), int(e[0]["value"])) if e else print("0 0 0")')
read -r nsteps steptick stepvalue <<<"$steps"
[ "$nsteps" -eq 1 ] || { cat info.json; fail "the steps slider gave $nsteps render events, wanted 1"; }
[ "$stepvalue" -gt 600 ] && [ "$stepvalue" -lt 900 ] || fail "steps slider clicked at 3/4 gave $stepvalue"
[ "$debris" -le "$steptick" ] && [ "$steptick" -le "$split" ] && [ "$split" -lt "$rgb" ] ||
  { cat inputs.txt; fail "out of order: debris@$debris steps@$steptick split@$split rgb@$rgb"; }
[ "$(grep -c ' split$' inputs.txt)" -eq 1 ] && [ "$(grep -c ' rgb$' inputs.txt)" -eq 1 ] || fail "a click counted twice"
grep -q "validation messages: 0" panel.log || fail "validation: $(tail -3 panel.log)"
config=config/radiance/mission_control.json
python3 -c 'import json,sys; c=json.load(open(sys.argv[1])); assert c["window"]==[1280,720] and c["bench"]["preset"]=="custom" and c["bench"]["size"]=="480p", c' $config ||
  fail "config not written as expected (custom, the half-typed size not saved): $(cat $config)"
echo "  panel: no debris@$debris, steps $stepvalue@$steptick, +1@$split, RGB@$rgb; trace verifies; config written"

# "Save bug report" while paused: the report's last frame is the paused tick, which is the trace's last.
line=$(grep -m1 "^bug report of .* written to " panel.log) || { cat panel.log; fail "'Save bug report': no 'written to' line"; }
rep=$(sed -n 's/.* written to \([^ ]*\) (.*/\1/p' <<<"$line")
case "$rep" in mc_reports/radiance_report_*.rreport) ;; *) fail "'Save bug report': not in --report-dir: $line";; esac
[ -f "$rep" ] || fail "'Save bug report': $rep does not exist"
"$radiance" report info --json "$rep" >report_info.json || fail "report info $rep"
played=$(python3 -c 'import json; print(json.load(open("info.json"))["ticks"])')
python3 - "$line" report_info.json "$played" <<'PY' || fail "'Save bug report': report info --json does not hold the paused tick"
import json, re, sys
line, info, played = sys.argv[1], json.load(open(sys.argv[2])), int(sys.argv[3])
want = [played - k * 60 for k in (3, 2, 1, 0) if played >= k * 60]  # base/limits.h: 4 frames, 60 ticks apart
got = [f["tick"] for f in info["frames"]]
assert got == want, f"frames {got}, wanted {want} (paused at tick {played}, the trace's last)"
m = re.search(r"^bug report of ticks? (\d+)(?:\.\.(\d+))? \(", line)
assert m and int(m.group(2) or m.group(1)) == played and int(m.group(1)) == want[0], f"the line: {line}"
assert info["trace"]["ticks"] == played and info["trace"]["name"] == "panel.rtrace", info["trace"]
PY
"$radiance" report check "$rep" >report_check.log 2>&1 || { cat report_check.log; fail "'Save bug report': report check exits $?"; }
grep -q "REPRODUCED exactly" report_check.log || fail "'Save bug report': report check: $(tail -1 report_check.log)"
echo "  Save bug report: $(sed 's/ (.*//' <<<"$line"), the paused tick; report check: reproduced; screenshot report_saved.png"

# A damaged config: a warning, the defaults, and a good one written back at the end.
echo '{"panel": tru' >$config
"$radiance" play --size 32x18 --seed 1 --quit-after-ticks 6 --record damaged.rtrace >damaged.log 2>&1 || fail "damaged config run"
grep -q "ignoring the damaged Mission Control config" damaged.log || fail "no warning for a damaged config: $(cat damaged.log)"
python3 -c 'import json,sys; json.load(open(sys.argv[1]))' $config || fail "the config was not rewritten"
echo "  damaged config: warned, ignored, rewritten"

# --no-hud hides the panel for its own run only: the saved choice (shown) survives it.
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["panel"] is True' $config || fail "the panel was not saved as shown"
"$radiance" play --size 32x18 --seed 1 --quit-after-ticks 6 --no-hud >nohud.log 2>&1 || fail "--no-hud run: $(cat nohud.log)"
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["panel"] is True' $config ||
  fail "--no-hud saved the panel as hidden: $(cat $config)"
echo "  --no-hud: the saved panel choice kept"

# ---- 3. the benchmark from the window ---------------------------------------------------------------------------------
rm -f layout.json
env PATH=/nonexistent "$radiance" play --size 64x36 --window 1280x720 --seed 3 --ui-layout layout.json \
  --record bench.rtrace -o results >bench.log 2>&1 &
game=$!
wid=$(timeout 60 xdotool search --sync --name '^Radiance$' | head -1) || fail "no window appeared"
click "Launch Benchmark" 0.5 90
click custom
# The radio button is idempotent: click it again if its field has not appeared (a click lost to a busy frame).
for i in 1 2 3; do
  python3 -c 'import json,sys; sys.exit(0 if "custom size (WxH)" in json.load(open("layout.json")) else 1)' 2>/dev/null && break
  sleep 3
  python3 -c 'import json,sys; sys.exit(0 if "custom size (WxH)" in json.load(open("layout.json")) else 1)' 2>/dev/null && break
  click custom
done
click "custom size (WxH)"
xdotool type --delay 150 "$bench_size"; sleep 0.5  # the field selects all on activation: typing replaces it
click "dialog debris 80"
click "frame step 6"
click "dialog effects all"
click "single run (40 s)"
click Start
rect "Cancel (Esc)" 60 >/dev/null
grep -q "benchmark from the window (the same as \`radiance bench --preset default --size $bench_size " bench.log ||
  fail "the dialog did not take the custom size: $(grep 'benchmark from the window' bench.log)"
remember
rect "Close results" 400 >/dev/null
sleep 1
remember
import -window "$wid" finished.png
click "Open report"
click "Close results"
# A second one, cancelled with Esc: files kept, marked incomplete.
click "Launch Benchmark"
click Start
rect "Cancel (Esc)" 60 >/dev/null
sleep 2
xdotool key --clearmodifiers Escape
rect "Close results" 120 >/dev/null
# A third, ended with Q: cancelled (files kept, marked incomplete), then play quits and writes its trace.
click "Close results"
click "Launch Benchmark"
click Start
rect "Cancel (Esc)" 60 >/dev/null
sleep 2
xdotool key --clearmodifiers q
timeout 90 tail --pid=$game -f /dev/null || fail "Q during a benchmark did not quit play"
wait $game || { cat bench.log; fail "play exited $?"; }
game=""
"$radiance" trace verify bench.rtrace >/dev/null || fail "the trace of the session ended with Q does not verify"
grep -q "xdg-open is not installed" bench.log || fail "'Open report' without xdg-open: $(grep 'open report' bench.log)"
grep -q "the same as \`radiance bench --preset default --size $bench_size --debris 80 --steps 72 --frame-step 6 --effects all --runs 1\`" bench.log ||
  fail "the window's benchmark command line: $(grep 'benchmark from the window' bench.log)"
mapfile -t jsons < <(ls results/benchmark_*.json)
[ ${#jsons[@]} -eq 3 ] || fail "wanted 3 results (finished, cancelled with Esc, with Q), found ${#jsons[@]}: $(ls results)"
for f in "${jsons[@]}"; do for e in csv html; do [ -s "${f%.json}.$e" ] || fail "no ${f%.json}.$e"; done; done
"$radiance" bench --preset default --size "$bench_size" --debris 80 --steps 72 --frame-step 6 --effects all --runs 1 -o cli >cli.log 2>&1 ||
  { cat cli.log; fail "radiance bench"; }
cli=$(ls cli/benchmark_*.json)
python3 - "${jsons[0]}" "${jsons[1]}" "${jsons[2]}" "$cli" "$radiance" "$bench_size" <<'PY' || fail "the window's result differs from radiance bench"
import csv, json, subprocess, sys
win, cancelled, quitted, cli, radiance, size = sys.argv[1:]
w, c, q, x = (json.load(open(p)) for p in (win, cancelled, quitted, cli))
assert not q["complete"], "the result of the benchmark ended with Q is not marked incomplete"
assert w["complete"] and w["verification"]["verified"], "window result not complete and verified"
assert not c["complete"], "the cancelled result is not marked incomplete"
# Every field but the times (and what is computed from them: FPS, GPU ms, scores, outliers, stability, warnings).
timed = {"started", "wall_seconds", "score", "cleaned_avg_fps", "outliers", "overall", "runs", "stability", "warnings"}
for k in sorted(set(w) | set(x)):
    if k not in timed:
        assert w.get(k) == x.get(k), f"field {k}: window {w.get(k)} != bench {x.get(k)}"
assert [r["samples"] for r in w["runs"]] == [r["samples"] for r in x["runs"]]
def rows(p):
    return [{k: v for k, v in r.items() if k in ("run", "time_s", "bricks", "debris", "balls", "frames")}
            for r in csv.DictReader(open(p.replace(".json", ".csv")))]
assert rows(win) == rows(cli), "telemetry differs outside the times"
out = subprocess.run([radiance, "score", "--telemetry", win.replace(".json", ".csv"), "--size", size, "--json"],
                     check=True, capture_output=True, text=True).stdout
rescored = json.loads(out)["score"]
assert abs(rescored - w["score"]) <= 1e-9 * max(1.0, abs(w["score"])), f"re-scored {rescored} != {w['score']}"
print(f"  window = bench in every field but the times; score {w['score']:.1f} (CLI {x['score']:.1f}), re-scored "
      f"{rescored:.1f}; {len(w['verification']['frames'])} frames verified; cancelled runs (Esc, Q) kept, incomplete")
PY
grep -q "validation messages: 0" bench.log || fail "validation: $(tail -3 bench.log)"

# ---- 1. every control of the table was drawn --------------------------------------------------------------------------
missing=$("$actions" --controls | while read -r c; do grep -qxF -- "$c" $seen || echo "$c"; done)
[ -z "$missing" ] || fail "controls of the action table never drawn: $missing"
echo "  every control of the action table drawn ($("$actions" --controls | wc -l) labels)"
echo "mission control test passed in $(( $(date +%s) - start )) s"
