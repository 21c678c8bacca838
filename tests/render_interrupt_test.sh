#!/usr/bin/env bash
# tests/render_interrupt_test.sh RADIANCE TRACES OUT — Ctrl-C (SIGINT) during `radiance render` on the CPU reference:
# the frame in hand is written, the render stops, render.json lists exactly the frames written and says it is not
# complete, a message on stderr says so, and the exit status is 1 (a run stopped early, docs/RULES.md).
set -euo pipefail
radiance=$(realpath "$1")
traces=$(realpath "$2")
out=$3
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$radiance" render --backend cpu --trace "$traces/bench_1.rtrace" --frames 0:2400:10 --size 96x54 --no-exr \
  -o "$out/r" >"$out/r.out" 2>"$out/r.err" &
pid=$!
for _ in $(seq 600); do [ -n "$(ls "$out/r" 2>/dev/null | grep '^frame_.*\.png$')" ] && break; sleep 0.1; done
kill -INT "$pid"
s=0
wait "$pid" || s=$?
[ "$s" = 1 ] || { cat "$out/r.err"; fail "render interrupted by SIGINT exits $s, expected 1"; }
grep -q 'stopped (Ctrl-C) after [0-9]* frames* of 241; .*render.json lists them' "$out/r.err" ||
  { cat "$out/r.err"; fail "no 'stopped' message"; }
python3 - "$out/r" <<'PY' || fail "render.json does not match the frames written"
import json, os, sys
d = sys.argv[1]
j = json.load(open(os.path.join(d, "render.json")))
assert j["complete"] is False, j["complete"]
listed = sorted(f for fr in j["frames"] for f in fr["files"])
written = sorted(f for f in os.listdir(d) if f.startswith("frame_"))
assert listed == written and 0 < len(j["frames"]) < 241, (listed, written)
PY
echo "Ctrl-C during render: exit 1, $(grep -o '[0-9]* frames* of 241' "$out/r.err") written and listed, marked incomplete"
