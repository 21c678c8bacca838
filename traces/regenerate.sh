#!/usr/bin/env bash
# Re-records every shipped trace from its script. Run this only when the sim semantics change on purpose (and bump
# sim::kSimSemanticsVersion); then update traces/golden.txt from the printed hashes.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${RADIANCE:-$here/../build/tools/radiance}
rec() { "$bin" record "$@"; }
cd "$here"
rec --seed 99 --ticks 600 --autoplay --level 1 --script bench_warmup.script --name bench_warmup -o bench_warmup.rtrace
rec --seed 1001 --ticks 2400 --autoplay --level 0 --script bench_1.script --name bench_1 -o bench_1.rtrace
rec --seed 2002 --ticks 2400 --autoplay --level 2 --script bench_2.script --name bench_2 -o bench_2.rtrace
rec --seed 3003 --ticks 2400 --autoplay --level 3 --script bench_3.script --name bench_3 -o bench_3.rtrace
rec --seed 4004 --ticks 2400 --autoplay --level 5 --script bench_4.script --name bench_4 -o bench_4.rtrace
rec --seed 7 --ticks 300 --autoplay --keyframe-interval 100 --name test_short -o test_short.rtrace
rec --seed 8 --ticks 600 --debris-cap 40 --keyframe-interval 120 --script test_manual.script --name test_manual -o test_manual.rtrace
rec --seed 12 --ticks 300 --autoplay --debris-cap 320 --keyframe-interval 100 --script hard/twelve_balls.script --name hard_twelve_balls -o hard/twelve_balls.rtrace
rec --seed 13 --ticks 300 --keyframe-interval 100 --script hard/wall_hug.script --name hard_wall_hug -o hard/wall_hug.rtrace
rec --seed 14 --ticks 480 --autoplay --keyframe-interval 120 --script hard/cap_churn.script --name hard_cap_churn -o hard/cap_churn.rtrace
rec --seed 21 --ticks 5000 --autoplay --level 1 --debris-cap 8192 --keyframe-interval 0 --script hard/crowd.script --name hard_crowd -o hard/crowd.rtrace
for f in *.rtrace hard/*.rtrace; do
  printf '%s %s\n' "$f" "$("$bin" trace info "$f" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["final_hash"])')"
done
