#!/usr/bin/env bash
# tools/test.sh — the whole test suite, as CI runs it:
#   1. gcc Release build, warnings as errors; every CTest test
#   2. clang Debug build (-O1 -g: sanitizers at -O0 would make the render tests crawl) with AddressSanitizer and
#      UndefinedBehaviorSanitizer; every CTest test again, which checks the golden hashes and renders: a clang -O1
#      build must reproduce gcc -O3's bits
#   3. both binaries verify every shipped trace and must print the same final hashes
#   4. the libFuzzer targets (trace, script, bug report), 30 s each
set -euo pipefail
RADIANCE_ROOT=$(cd "$(dirname "$0")/.." && pwd)
source "$RADIANCE_ROOT/tools/deps.sh"
radiance_install "${RADIANCE_PACKAGES[@]}" "${RADIANCE_TEST_PACKAGES[@]}"
cd "$RADIANCE_ROOT"
jobs=$(nproc)
FUZZ_SECONDS=${FUZZ_SECONDS:-30}

echo "== 1/4 gcc Release (-Werror)"
radiance_build build-ci-gcc -DCMAKE_BUILD_TYPE=Release -DRADIANCE_WERROR=ON
ctest --test-dir build-ci-gcc -j"$jobs" --output-on-failure --timeout 600

echo "== 2/4 clang Debug -O1 + ASan/UBSan (-Werror)"
CXX=clang++ radiance_build build-ci-clang -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-g -O1" -DRADIANCE_WERROR=ON \
  -DRADIANCE_SANITIZE=ON \
  -DRADIANCE_FUZZ=ON -DRADIANCE_BENCHMARKS=OFF
# Tests labelled `slow` (whole presets on lavapipe: the same shader work, only the host code is sanitized) run in the
# gcc build alone.
ctest --test-dir build-ci-clang -j"$jobs" --output-on-failure --timeout 900 -LE slow

echo "== 3/4 same sim hashes and same rendered bits from both builds"
for t in traces/*.rtrace traces/hard/*.rtrace; do
  a=$(build-ci-gcc/tools/radiance trace verify "$t" | grep -o 'final hash 0x[0-9a-f]*')
  b=$(build-ci-clang/tools/radiance trace verify "$t" | grep -o 'final hash 0x[0-9a-f]*')
  [ "$a" = "$b" ] || { echo "FAIL: $t: gcc Release says '$a', clang Debug says '$b'"; exit 1; }
  echo "  $t: $a (gcc -O3 = clang -O1)"
done

for t in bench_2:2000 hard/twelve_balls:250; do
  name=${t%%:*}; tick=${t##*:}
  for b in gcc clang; do
    build-ci-$b/tools/radiance render --trace traces/$name.rtrace --frames "$tick" --size 64x36 --no-exr -o "build-ci-$b/cross" >/dev/null
  done
  a=$(grep -o '"hdr_hash": "0x[0-9a-f]*"' build-ci-gcc/cross/render.json)
  b=$(grep -o '"hdr_hash": "0x[0-9a-f]*"' build-ci-clang/cross/render.json)
  [ "$a" = "$b" ] || { echo "FAIL: $name tick $tick renders differently: gcc $a, clang $b"; exit 1; }
  echo "  render $name tick $tick: $a (gcc -O3 = clang -O1)"
done

echo "== 4/4 fuzzing (${FUZZ_SECONDS}s per target)"
for target in trace script report; do
  corpus=$(mktemp -d)
  cp tests/fuzz/corpus/"$target"/* "$corpus"/
  log=$(mktemp)
  if ! build-ci-clang/tests/fuzz/fuzz_"$target" -max_total_time="$FUZZ_SECONDS" -max_len=16384 -timeout=10 \
      -print_final_stats=1 "$corpus" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "FAIL: fuzz_$target found a crash or a hang"
    exit 1
  fi
  echo "  fuzz_$target: $(grep -o 'number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$') inputs, no crash"
  rm -f "$log"
  rm -rf "$corpus"
done
echo "== all tests passed"
