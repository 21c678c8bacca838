#!/usr/bin/env bash
# tests/strict_bench_test.sh RADIANCE TRACES OUT [quick] — the deterministic benchmark (tools/bench/reference.h) end to
# end, against the lists shipped in traces/reference/ (made on the CPU reference):
#   1. `bench --preset quick --size 24x14 --mode strict` on the default Vulkan device (lavapipe in CI), effects all:
#      all 400 frames equal the shipped 24x14 list, and the same run as a generator (its frames cross-checked on the
#      CPU reference, one in 50) reproduces the list's hashes
#   2. the CPU back end, strict, effects needed: the same list verifies it (the savings never change a bit), and it
#      regenerates the shipped list's hashes exactly; so does the quick preset itself (96x54) on the CPU against the
#      shipped quick list
#   3. a list for other settings is not applied: none for 16x9 ("no reference list for these settings"), and the
#      24x14 list copied under the 16x9 name is refused by its header
#   4. a corrupted copy of the 24x14 list (one hash changed) fails with exit 1 naming that run and tick, in the
#      summary and in the JSON
# With `quick` as the fourth argument, instead: the quick preset itself (96x54) on the default device, effects needed,
# against the shipped quick list (about three minutes on lavapipe with 2 cores).
# Fast mode is untouched: tests/report_test.sh checks its output.
set -euo pipefail
radiance=$1
traces=$2
out=$3
what=${4:-lists}
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
hashes() { grep -v '^#' "$1"; }  # a list without its provenance comments
now() { echo $(($(date +%s%N) / 1000000)); }
verified() {  # LOG LIST: the summary says every one of the 400 frames equals LIST
  grep -q "^Verification: verified: 400 of 400 frames bit-identical to the reference ($2)\$" "$1" ||
    { cat "$1"; fail "$1: not verified against $2"; }
}

if [ "$what" = quick ]; then
  list="$traces/reference/strict_96x54_debris80_steps72.hashes"
  t=$(now)
  "$radiance" bench --preset quick --mode strict --effects needed --traces "$traces" -o "$out/quick" >"$out/quick.log" 2>&1 ||
    { cat "$out/quick.log"; fail "strict quick bench on the default device"; }
  verified "$out/quick.log" "$list"
  echo "strict quick preset on the default device: 400 of 400 frames verified ($(($(now) - t)) ms): $(grep '^SCORE' "$out/quick.log")"
  exit 0
fi

list="$traces/reference/strict_24x14_debris80_steps72.hashes"
[ -f "$list" ] || fail "no shipped list $list"

# ---- 1. the default device, strict, effects all ------------------------------------------------------------------
t=$(now)
"$radiance" bench --preset quick --size 24x14 --mode strict --traces "$traces" --write-reference "$out/gpu.hashes" \
  -o "$out/gpu" >"$out/gpu.log" 2>&1 || { cat "$out/gpu.log"; fail "strict bench on the default device"; }
verified "$out/gpu.log" "$list"
json=$(ls "$out"/gpu/benchmark_*.json)
grep -q '"verified": true' "$json" || fail "the JSON does not say verified"
frames=$(python3 -c 'import json, sys; print(len(json.load(open(sys.argv[1]))["strict_frames"]["frames"]))' "$json")
[ "$frames" = 400 ] || fail "the JSON holds $frames frames' hashes, expected 400"
grep -q '^# Cross-check: 8 of 400 frames (one in 50 per run) re-rendered by cpu' "$out/gpu.hashes" ||
  { head -8 "$out/gpu.hashes"; fail "the GPU-made list does not record its cross-check"; }
diff <(hashes "$list") <(hashes "$out/gpu.hashes") >/dev/null || fail "the GPU-made list differs from $list"
echo "default device, strict, effects all: 400 of 400 frames verified; as a generator it reproduces the list ($(($(now) - t)) ms)"

# ---- 2. the CPU reference, effects needed ------------------------------------------------------------------------
t=$(now)
"$radiance" bench --preset quick --size 24x14 --backend cpu --effects needed --traces "$traces" \
  --write-reference "$out/cpu.hashes" -o "$out/cpu" >"$out/cpu.log" 2>&1 || { cat "$out/cpu.log"; fail "strict bench on the CPU"; }
verified "$out/cpu.log" "$list"
diff <(hashes "$list") <(hashes "$out/cpu.hashes") || fail "regenerating $list on the CPU changes it"
echo "CPU, effects needed: 400 of 400 frames verified against the same list; regenerating it changes no hash ($(($(now) - t)) ms)"

# The quick preset itself (96x54) on the CPU, effects needed, against the shipped quick list; regenerating it too.
quick="$traces/reference/strict_96x54_debris80_steps72.hashes"
t=$(now)
"$radiance" bench --preset quick --backend cpu --effects needed --traces "$traces" --write-reference "$out/quick.hashes" \
  -o "$out/quick" >"$out/quick.log" 2>&1 || { cat "$out/quick.log"; fail "strict quick bench on the CPU"; }
verified "$out/quick.log" "$quick"
diff <(hashes "$quick") <(hashes "$out/quick.hashes") || fail "regenerating $quick on the CPU changes it"
echo "CPU, quick preset, effects needed: 400 of 400 frames verified against $quick; regenerating it changes no hash ($(($(now) - t)) ms)"

# ---- 3. other settings: no list applied --------------------------------------------------------------------------
copy="$out/traces"
mkdir -p "$copy/reference"
cp "$traces/bench_warmup.rtrace" "$traces/bench_1.rtrace" "$copy/"
tiny=(bench --preset quick --size 16x9 --backend cpu --effects needed --traces "$copy")
"$radiance" "${tiny[@]}" -o "$out/none" >"$out/none.log" 2>&1 || { cat "$out/none.log"; fail "16x9 without a list"; }
grep -q '^Verification: no reference list for these settings (.*strict_16x9_debris80_steps72.hashes: not shipped)' "$out/none.log" ||
  { cat "$out/none.log"; fail "16x9: a list was applied"; }
cp "$list" "$copy/reference/strict_16x9_debris80_steps72.hashes"  # the 24x14 list under another size's name
"$radiance" "${tiny[@]}" -o "$out/misnamed" >"$out/misnamed.log" 2>&1 || { cat "$out/misnamed.log"; fail "16x9, misnamed list"; }
grep -q '^Verification: no reference list for these settings (.*the list is for 24x14, 80 debris, 72 steps' "$out/misnamed.log" ||
  { cat "$out/misnamed.log"; fail "a list made for 24x14 was applied to 16x9"; }
echo "other settings: no list applied (none shipped; a 24x14 list under the 16x9 name is refused by its header)"

# ---- 4. a corrupted copy: exit 1 naming the tick -----------------------------------------------------------------
bad="$copy/reference/strict_24x14_debris80_steps72.hashes"
# The last digit of run 1 tick 1206's display hash flipped.
awk '$1 == 1 && $2 == 1206 { c = substr($4, 18, 1); $4 = substr($4, 1, 17) (c == "0" ? "1" : "0") } { print }' "$list" >"$bad"
[ "$(diff "$list" "$bad" | grep -c '^>')" = 1 ] || fail "the corrupted copy should differ in one line"
status=0
"$radiance" bench --preset quick --size 24x14 --backend cpu --effects needed --traces "$copy" -o "$out/corrupt" \
  >"$out/corrupt.log" 2>&1 || status=$?
[ "$status" = 1 ] || { cat "$out/corrupt.log"; fail "a corrupted list: exit $status, expected 1"; }
grep -q '^Verification: run 1 tick 1206 DIFFERS from the reference .*first of 1 of 400 frames that differ' "$out/corrupt.log" ||
  { cat "$out/corrupt.log"; fail "the summary does not name run 1 tick 1206"; }
json=$(ls "$out"/corrupt/benchmark_*.json)
grep -q '"verified": false' "$json" || fail "the JSON of a corrupted-list run says verified"
grep -A8 '"first_difference"' "$json" | grep -q '"tick": 1206' || fail "the JSON does not name tick 1206"
echo "corrupted list: exit 1, run 1 tick 1206 named"
