#!/usr/bin/env bash
# tests/render_interrupt_test.sh RADIANCE TRACES OUT — Ctrl-C (SIGINT), SIGTERM and SIGHUP during `radiance render`
# on the CPU reference: the frame in hand is written, the render stops, render.json lists exactly the frames written
# and says it is not complete, a message on stderr names the signal, and the exit status is 1 (a run stopped early,
# docs/RULES.md). SIGTERM stops `radiance validate` the same way. Then SIGTERM ends a headless `radiance play` session (as `timeout` does) with its trace written and
# verifying.
set -euo pipefail
radiance=$(realpath "$1")
traces=$(realpath "$2")
out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

# interrupted SIGNAL NAME: one render stopped by kill -SIGNAL, checked as above.
interrupted() {
  local signal=$1 name=$2 r="$out/r_$1"
  "$radiance" render --backend cpu --trace "$traces/bench_1.rtrace" --frames 0:2400:10 --size 96x54 --no-exr \
    -o "$r" >"$r.out" 2>"$r.err" &
  local pid=$!
  for _ in $(seq 600); do [ -n "$(ls "$r" 2>/dev/null | grep '^frame_.*\.png$')" ] && break; sleep 0.1; done
  kill -"$signal" "$pid"
  local s=0
  wait "$pid" || s=$?
  [ "$s" = 1 ] || { cat "$r.err"; fail "render stopped by SIG$signal exits $s, expected 1"; }
  grep -q "stopped ($name) after [0-9]* frames* of 241; .*render.json lists them" "$r.err" ||
    { cat "$r.err"; fail "no 'stopped ($name)' message"; }
  python3 - "$r" <<'PY' || fail "render.json does not match the frames written (SIG$signal)"
import json, os, sys
d = sys.argv[1]
j = json.load(open(os.path.join(d, "render.json")))
assert j["complete"] is False, j["complete"]
listed = sorted(f for fr in j["frames"] for f in fr["files"])
written = sorted(f for f in os.listdir(d) if f.startswith("frame_"))
assert listed == written and 0 < len(j["frames"]) < 241, (listed, written)
PY
  echo "SIG$signal during render: exit 1, $(grep -o '[0-9]* frames* of 241' "$r.err") written and listed, marked incomplete"
}
interrupted INT Ctrl-C
interrupted TERM SIGTERM
interrupted HUP SIGHUP

# Started with SIGHUP ignored (nohup, trap '' HUP), a render keeps it ignored and goes on.
(trap '' HUP; exec "$radiance" render --backend cpu --trace "$traces/bench_1.rtrace" --frames 0:2400:10 --size 96x54 \
  --no-exr -o "$out/nohup" >"$out/nohup.out" 2>"$out/nohup.err") &
pid=$!
for _ in $(seq 600); do [ -n "$(ls "$out/nohup" 2>/dev/null | grep '^frame_.*\.png$')" ] && break; sleep 0.1; done
kill -HUP "$pid"
sleep 1
kill -0 "$pid" 2>/dev/null || { cat "$out/nohup.err"; fail "a render started with SIGHUP ignored stopped on SIGHUP"; }
kill -INT "$pid"
s=0
wait "$pid" || s=$?
[ "$s" = 1 ] || { cat "$out/nohup.err"; fail "then stopped by SIGINT it exits $s, expected 1"; }
echo "SIGHUP ignored by the caller (nohup): the render went on, then stopped on Ctrl-C"

# validate stopped by SIGTERM while it compares (lavapipe here; exit 3 without a Vulkan device: skipped): exit 1, the
# --json summary lists exactly the frames compared, each with its heat map, and says it is incomplete and not passed.
v="$out/validate"
"$radiance" validate --trace "$traces/bench_1.rtrace" --frames 0:2400:40 --size 96x54 --json "$v.json" \
  --heatmaps "$v" >"$v.out" 2>"$v.err" &
pid=$!
for _ in $(seq 1200); do [ -n "$(ls "$v" 2>/dev/null | grep '^diff_.*\.png$')" ] && break; kill -0 $pid 2>/dev/null || break; sleep 0.1; done
kill -TERM $pid 2>/dev/null || true
s=0
wait $pid || s=$?
if [ "$s" = 3 ]; then
  echo "validate: no Vulkan device (exit 3), SIGTERM not tried"
else
  [ "$s" = 1 ] || { cat "$v.err"; fail "validate stopped by SIGTERM exits $s, expected 1"; }
  grep -q "stopped (SIGTERM) after [0-9]* frames* of 61 compared" "$v.err" || { cat "$v.err"; fail "no 'stopped (SIGTERM)' message from validate"; }
  grep -q "NOT FINISHED" "$v.out" || { cat "$v.out"; fail "validate's verdict does not say it did not finish"; }
  python3 - "$v" <<'PY' || fail "validate's --json does not match the frames compared"
import json, os, sys
d = sys.argv[1]
j = json.load(open(d + ".json"))
assert j["complete"] is False and j["passed"] is False, (j["complete"], j["passed"])
listed = sorted(os.path.basename(f) for fr in j["frames"] for f in fr["heatmaps"])
written = sorted(os.listdir(d))
assert listed == written and 0 < len(j["frames"]) < 61, (listed, written)
PY
  echo "SIGTERM during validate: exit 1, $(grep -o '[0-9]* frames* of 61' "$v.err") compared and listed, marked incomplete"
fi

# A headless play session ended by SIGTERM keeps its trace (lavapipe here; exit 3 without a Vulkan device: skipped).
# Leak detection off for this one process, as for the window tests (tests/play/CMakeLists.txt): in the sanitized
# build a presentation session ends with 112 bytes that Mesa's unloaded presentation code allocated.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$radiance" play --headless --size 32x18 --seed 2 --autoplay --record "$out/play.rtrace" >"$out/play.log" 2>&1 &
game=$!
for _ in $(seq 1200); do grep -q "first frame shown" "$out/play.log" 2>/dev/null && break; kill -0 $game 2>/dev/null || break; sleep 0.1; done
if grep -q "first frame shown" "$out/play.log"; then
  sleep 1
  kill -TERM $game
  s=0
  wait $game || s=$?
  [ "$s" = 0 ] || { cat "$out/play.log"; fail "play stopped by SIGTERM exits $s, expected 0"; }
  "$radiance" trace verify "$out/play.rtrace" >"$out/verify.log" || { cat "$out/verify.log"; fail "play's trace after SIGTERM"; }
  echo "SIGTERM during play: the session's trace written, $(grep -o '[0-9]* ticks' "$out/verify.log" | head -1) verified"
else
  s=0
  wait $game || s=$?
  [ "$s" = 3 ] || { cat "$out/play.log"; fail "play never showed a frame and exited $s"; }
  echo "play: no Vulkan device (exit 3), SIGTERM not tried"
fi
