#!/usr/bin/env bash
# traces/regenerate.sh [DIR] — re-records every shipped trace from its seed and script into DIR (default: traces/
# itself) and prints each one's final hash. Overwrite the shipped traces only when the sim semantics change on purpose
# (and bump sim::kSimSemanticsVersion); then update traces/golden.txt from the printed hashes. Into another folder it
# is a check: the test traces.RegenerateReproducesTheShippedTraces runs it and compares every trace with `trace diff`
# (the bytes differ only in the recorded_by block) and the printed hashes with golden.txt.
# Levels are record's, 1..6.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${RADIANCE:-$here/../build/tools/radiance}
out=$(mkdir -p "${1:-$here}/hard" && cd "${1:-$here}" && pwd)
rec() { "$bin" record "$@"; }
cd "$here"
rec --seed 99 --ticks 600 --autoplay --level 2 --script bench_warmup.script --name bench_warmup -o "$out/bench_warmup.rtrace"
rec --seed 1001 --ticks 2400 --autoplay --level 1 --script bench_1.script --name bench_1 -o "$out/bench_1.rtrace"
rec --seed 2002 --ticks 2400 --autoplay --level 3 --script bench_2.script --name bench_2 -o "$out/bench_2.rtrace"
rec --seed 3003 --ticks 2400 --autoplay --level 4 --script bench_3.script --name bench_3 -o "$out/bench_3.rtrace"
rec --seed 4004 --ticks 2400 --autoplay --level 6 --script bench_4.script --name bench_4 -o "$out/bench_4.rtrace"
rec --seed 7 --ticks 300 --autoplay --keyframe-interval 100 --name test_short -o "$out/test_short.rtrace"
rec --seed 8 --ticks 600 --debris-cap 40 --keyframe-interval 120 --script test_manual.script --name test_manual -o "$out/test_manual.rtrace"
rec --seed 12 --ticks 300 --autoplay --debris-cap 320 --keyframe-interval 100 --script hard/twelve_balls.script --name hard_twelve_balls -o "$out/hard/twelve_balls.rtrace"
rec --seed 13 --ticks 300 --keyframe-interval 100 --script hard/wall_hug.script --name hard_wall_hug -o "$out/hard/wall_hug.rtrace"
rec --seed 14 --ticks 480 --autoplay --keyframe-interval 120 --script hard/cap_churn.script --name hard_cap_churn -o "$out/hard/cap_churn.rtrace"
rec --seed 21 --ticks 5000 --autoplay --level 2 --debris-cap 8192 --keyframe-interval 0 --script hard/crowd.script --name hard_crowd -o "$out/hard/crowd.rtrace"
cd "$out"
for f in *.rtrace hard/*.rtrace; do
  printf '%s %s\n' "$f" "$("$bin" trace info "$f" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["final_hash"])')"
done
