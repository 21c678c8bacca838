#!/usr/bin/env bash
# tests/architecture/check.sh CXX — the build refuses what docs/ARCHITECTURE.md forbids. Each probe is compiled with
# exactly the include paths one component gets from the build (passed as NAME=DIR:DIR... arguments); a probe that
# reaches into another folder's internals, or into a component its folder may not use, must fail to compile, and the
# allowed include beside it must compile (so a broken probe cannot pass by failing for another reason). Then the
# edge table itself: declaring a forbidden dependency must stop the configure step.
set -u
cxx=$1; shift
here=$(cd "$(dirname "$0")" && pwd)
declare -A paths
for kv in "$@"; do paths[${kv%%=*}]=${kv#*=}; done
fails=0
probe() {  # probe COMPONENT HEADER expect(ok|refused)
  local flags=() dir
  IFS=: read -ra dirs <<<"${paths[$1]}"
  for dir in "${dirs[@]}"; do flags+=("-I$dir"); done
  local src; src=$(mktemp --suffix=.cpp)
  printf '#include "%s"\nint main() { return 0; }\n' "$2" >"$src"
  if "$cxx" -std=c++20 -fsyntax-only "${flags[@]}" "$src" 2>/dev/null; then got=ok; else got=refused; fi
  rm -f "$src"
  if [ "$got" = "$3" ]; then echo "  ok: $1 including $2: $got"; else echo "FAIL: $1 including $2: $got, expected $3"; fails=$((fails + 1)); fi
}
probe render_cpu frame/frame.h ok
probe render_cpu render_gpu/gpu_context.h refused   # another folder's internals
probe render_cpu render_gpu/render_gpu.h refused    # a component render_cpu may not use
probe render_gpu render_gpu/vk_check.h ok
probe render_gpu render_cpu/cpu_kernel.h refused
probe sim sim/sim.h ok
probe sim frame/frame.h refused                     # the sim knows nothing of frames
probe sim shade/world.h ok
probe frame replay/replay.h ok
probe frame render_cpu/render_cpu.h refused         # the interface never sees a back end
probe bench frame/frame.h ok
probe bench render_gpu/render_gpu.h refused         # the benchmark runs on the interface alone

out=$(cmake -DCOMPONENTS="$here/../../tools/components.cmake" -P "$here/forbidden_edge.cmake" 2>&1)
if [ $? -ne 0 ] && grep -q "component 'render_cpu' may not depend on 'render_gpu'" <<<"$out"; then
  echo "  ok: a forbidden edge (render_cpu -> render_gpu) stops the configure step"
else
  echo "FAIL: a forbidden edge was accepted: $out"; fails=$((fails + 1))
fi
out=$(cmake -DCOMPONENTS="$here/../../tools/components.cmake" -DALLOWED=1 -P "$here/forbidden_edge.cmake" 2>&1)
if [ $? -eq 0 ]; then echo "  ok: an allowed edge (render_cpu -> frame) is accepted"; else echo "FAIL: $out"; fails=$((fails + 1)); fi
[ $fails -eq 0 ] && echo "architecture: all probes as expected" || { echo "architecture: $fails probe(s) wrong"; exit 1; }
