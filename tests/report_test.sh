#!/usr/bin/env bash
# tests/report_test.sh RADIANCE OUT — the benchmark end to end on the default Vulkan device (lavapipe in CI), and its
# HTML report in a real browser (headless Chromium):
#   1. a quick benchmark at a small size writes the JSON, the CSV and the report, complete and verified; `score`
#      re-scores its CSV to exactly the same numbers; Ctrl-C (SIGINT) mid-run still writes all three, incomplete
#   2. a hand-made telemetry file with five known outliers (a high spike, a high burst of three, a low spike) is
#      re-scored and reported; the outliers are the expected rows
#   3. both reports load in Chromium without a script error, draw four charts with a size whose x axes span every
#      sample (a run's scene complexities are not in order), and mark as many outliers
#      as the JSON names; screenshots are saved in OUT
# (The accuracy sweep and its page: tests/accuracy_page_test.sh.)
set -euo pipefail
radiance=$1
out=$2
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
source "$(dirname "$0")/browser.sh"

# ---- 1. quick benchmark ------------------------------------------------------------------------------------------
"$radiance" bench --preset quick --size 24x14 -o "$out/quick" >"$out/quick.log" 2>&1 || { cat "$out/quick.log"; fail "bench"; }
json=$(ls "$out"/quick/benchmark_*.json)
csv=$(ls "$out"/quick/benchmark_*.csv)
html=$(ls "$out"/quick/benchmark_*.html)
[ "${html%.html}" = "${json%.json}" ] && [ "${csv%.csv}" = "${json%.json}" ] || fail "the three files do not share a name"
grep -q '"complete": true' "$json" || fail "quick bench not complete"
grep -q '"verified": true' "$json" || fail "quick bench not verified: $(grep -A3 '"verification"' "$json")"
[ "$(wc -l <"$csv")" -eq 401 ] || fail "expected 400 samples in $csv, found $(($(wc -l <"$csv") - 1))"
grep -q "^Report: $html\$" "$out/quick.log" || fail "the summary does not end with the report's path"
bench_scores=$(grep -o '"score": [^,]*' "$json" | tr '\n' ' ')
rescored=$("$radiance" score --telemetry "$csv" --size 24x14 --json | grep -o '"score": [^,]*' | tr '\n' ' ')
[ "$bench_scores" = "$rescored" ] || fail "re-scoring the CSV gives '$rescored', the benchmark said '$bench_scores'"
echo "quick bench: $(grep '^SCORE' "$out/quick.log"), verified, CSV re-scores identically"

# ---- 1b. Ctrl-C keeps what was measured, marked incomplete --------------------------------------------------------
"$radiance" bench --preset quick --size 24x14 --verify-frames 0 -o "$out/stopped" >"$out/stopped.log" 2>&1 &
pid=$!
for _ in $(seq 1 200); do grep -q 'run 1/1' "$out/stopped.log" && break; sleep 0.1; done  # measuring has begun
kill -INT "$pid"
status=0
wait "$pid" || status=$?
[ "$status" = 1 ] || { cat "$out/stopped.log"; fail "an interrupted bench exits $status, expected 1"; }
stopped=$(ls "$out"/stopped/benchmark_*.json) || fail "an interrupted bench wrote no result"
grep -q '"complete": false' "$stopped" || fail "an interrupted result is not marked incomplete"
ls "$out"/stopped/benchmark_*.html "$out"/stopped/benchmark_*.csv >/dev/null || fail "an interrupted bench lost its CSV or report"
grep -q 'INCOMPLETE' "$out/stopped.log" || fail "the summary does not say incomplete"
echo "interrupted bench: exit 1, $(($(wc -l <"${stopped%.json}.csv") - 1)) samples kept, marked incomplete"

# ---- 1c. one Ctrl-C delivered twice, as `timeout -s INT` does (to the process, then to its group) ------------------
"$radiance" bench --preset quick --size 24x14 --verify-frames 0 -o "$out/twice" >"$out/twice.log" 2>&1 &
pid=$!
for _ in $(seq 1 200); do grep -q 'run 1/1' "$out/twice.log" && break; sleep 0.1; done
kill -INT "$pid"; kill -INT "$pid"
status=0
wait "$pid" || status=$?
[ "$status" = 1 ] || { cat "$out/twice.log"; fail "one Ctrl-C delivered twice ends the bench with $status, expected 1 (stopped)"; }
grep -q '"complete": false' "$out"/twice/benchmark_*.json || fail "one Ctrl-C delivered twice: no incomplete result"
# A real second Ctrl-C ends at once (130), or finds the files already written (1); either way nothing half-written.
"$radiance" bench --preset quick --size 24x14 --verify-frames 0 -o "$out/second" >"$out/second.log" 2>&1 &
pid=$!
for _ in $(seq 1 200); do grep -q 'run 1/1' "$out/second.log" && break; sleep 0.1; done
kill -INT "$pid"; sleep 0.6; kill -INT "$pid" 2>/dev/null || true
status=0
wait "$pid" || status=$?
[ "$status" = 130 ] || [ "$status" = 1 ] || { cat "$out/second.log"; fail "a second Ctrl-C: exit $status"; }
[ -z "$(ls "$out/second" | grep '\.tmp-')" ] || fail "a second Ctrl-C left a temporary file: $(ls "$out/second")"
echo "Ctrl-C delivered twice: exit 1, incomplete result; a second Ctrl-C: exit $status, no temporary file"

# ---- 2. known outliers -------------------------------------------------------------------------------------------
{
  echo "run,time_s,fps,gpu_ms,bricks,debris,balls"
  for run in 1 2; do
    for i in $(seq 0 59); do
      fps=$((40 + i % 10))  # P90 = 49 and P10 = 40 in both runs
      if [ "$run" = 1 ] && [ "$i" = 12 ]; then fps=120; fi                     # high spike
      if [ "$run" = 1 ] && [ "$i" -ge 32 ] && [ "$i" -le 34 ]; then fps=130; fi  # high burst of three
      if [ "$run" = 2 ] && [ "$i" = 25 ]; then fps=10; fi                      # low spike
      echo "$run,$(( (i + 1) / 10 )).$(( (i + 1) % 10 )),$fps,$((1000 / fps)),$((80 - i)),$((i * 4)),$((1 + i % 3))"
    done
  done
} >"$out/known.csv"
"$radiance" score --telemetry "$out/known.csv" --size 854x480 --json --html "$out/known.html" >"$out/known.json"
outliers=$(tr -d ' \n' <"$out/known.json" | grep -o '"outliers":\[[0-9,]*\]')
[ "$outliers" = '"outliers":[12,32,33,34,85]' ] || fail "known outliers: expected rows 12, 32-34 and 85, got $outliers"
# Re-scored telemetry carries no verification: the page says so in a neutral colour, neither verified's nor failed's.
grep -q '<div class="unverified">re-scored telemetry: verification is not part of the file' "$out/known.html" ||
  fail "the re-scored page does not mark its verification as absent: $(grep -o 'class="[a-z]*">re-scored[^<]*' "$out/known.html")"
grep -q '<div class="ok">verified' "$html" || fail "the benchmark's page does not mark its verification as passed"
echo "known telemetry: outliers $outliers; verification absent, marked neutrally"

# ---- 3. the reports in Chromium ----------------------------------------------------------------------------------
check_report() {
  local page=$1 name=$2 expected=$3
  browser --virtual-time-budget=10000 --dump-dom "file://$page" >"$out/$name.dom" 2>"$out/$name.console" ||
    fail "chromium could not load $page"
  if grep -E 'Uncaught|SyntaxError|ReferenceError|TypeError' "$out/$name.console"; then fail "$name: script error"; fi
  grep -q '<div id="errors" hidden="">' "$out/$name.dom" || fail "$name: the page reported an error: $(grep -A2 'id="errors"' "$out/$name.dom")"
  grep -q '<body data-charts="4">' "$out/$name.dom" || fail "$name: the charts were not all created"
  for chart in fps-chart bricks-chart debris-chart scatter-chart; do
    tag=$(grep -o "<canvas id=\"$chart\"[^>]*>" "$out/$name.dom") || fail "$name: no canvas $chart"
    echo "$tag" | grep -q 'data-rendered="yes"' || fail "$name: $chart has no size"
    echo "$tag" | grep -q 'data-covers="yes"' || fail "$name: $chart's x axis leaves samples out"
    echo "$tag" | grep -Eq 'width="[1-9][0-9]*" height="[1-9][0-9]*"' || fail "$name: $chart canvas has no size"
  done
  for chart in fps-chart scatter-chart; do
    grep -o "<canvas id=\"$chart\"[^>]*>" "$out/$name.dom" | grep -q "data-outliers=\"$expected\"" ||
      fail "$name: $chart does not mark $expected outliers"
  done
  browser --window-size=1280,2600 --virtual-time-budget=10000 --screenshot="$out/$name.png" "file://$page" 2>/dev/null ||
    fail "$name: no screenshot"
  [ "$(stat -c %s "$out/$name.png")" -gt 20000 ] || fail "$name: the screenshot is blank"
  echo "$name report: 4 charts drawn, $expected outliers marked, no script error; screenshot $out/$name.png"
}
quick_outliers=$(grep -o '"outliers": [0-9][0-9]*' "$json" | head -1 | grep -o '[0-9]*$')
check_report "$html" quick "$quick_outliers"
check_report "$out/known.html" known 5
