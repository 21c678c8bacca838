#!/usr/bin/env bash
# tests/regenerate_test.sh RADIANCE TRACES OUT — traces/regenerate.sh, run into OUT, must give back every shipped
# trace: `trace diff` finds the same inputs, render settings and state every tick (the files' bytes differ only in
# their recorded_by block), and the hashes it prints are golden.txt's. A script left behind by a change to record's
# options (such as levels numbered from 1) fails here instead of damaging the shipped traces when someone runs it.
set -euo pipefail
radiance=$(realpath "$1") traces=$(realpath "$2") out=$3
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out"
RADIANCE=$radiance bash "$traces/regenerate.sh" "$out/traces" >"$out/regenerate.log" 2>&1 ||
  fail "regenerate.sh exits $?: $(tail -3 "$out/regenerate.log")"
n=0
while read -r file hash; do
  case "$file" in ''|'#'*) continue ;; esac
  [ -f "$out/traces/$file" ] || fail "regenerate.sh wrote no $file"
  "$radiance" trace diff "$traces/$file" "$out/traces/$file" >"$out/diff.log" 2>&1 ||
    fail "$file re-recorded differs from the shipped one: $(head -5 "$out/diff.log")"
  grep -qxF "$file $hash" "$out/regenerate.log" || fail "regenerate.sh did not print $file's golden hash $hash"
  n=$((n + 1))
done <"$traces/golden.txt"
shipped=$(cd "$traces" && ls *.rtrace hard/*.rtrace | wc -l)
[ "$n" = "$shipped" ] || fail "golden.txt lists $n traces, traces/ ships $shipped"
echo "regenerate.sh gives back all $n shipped traces (golden hashes, identical inputs and states)"
