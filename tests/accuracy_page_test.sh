#!/usr/bin/env bash
# tests/accuracy_page_test.sh RADIANCE FIXTURE TRACES OUT — the accuracy sweep end to end on the default Vulkan device
# (lavapipe in CI) and its page in a real browser (headless Chromium):
#   1. bad timing options are refused with exit 2 and a message naming the option
#   2. a small sweep: the error falls as the march steps rise, every saving leaves the image identical and prints what
#      it saves, one verdict per knob, --repeats 2 --time-limit 0 times every setting exactly twice
#   3. its page and the made-up sweep's page (FIXTURE: known frontier and order, 854x480 pictures) load without a
#      script error at two window widths; every chart has a size; nothing is wider than the window (the page checks
#      scrollWidth <= innerWidth itself); the frontier and every knob's x order are the ones the data says; screenshots
#      are saved in OUT
set -euo pipefail
radiance=$1
fixture=$2
traces=$3
out=$4
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
source "$(dirname "$0")/browser.sh"

# ---- 1. bad timing options ---------------------------------------------------------------------------------------
refused() {
  local option=$1
  shift
  local status=0
  "$radiance" accuracy --knobs debris --frames 1500 --size 16x9 -o "$out/refused" "$@" >"$out/refused.log" 2>&1 || status=$?
  [ "$status" = 2 ] || { cat "$out/refused.log"; fail "accuracy $* exits $status, expected 2"; }
  grep -q -- "$option" "$out/refused.log" || { cat "$out/refused.log"; fail "accuracy $*: the message does not name $option"; }
  [ ! -e "$out/refused/accuracy.json" ] || fail "accuracy $* wrote a result"
}
refused --repeats --repeats 0
refused --max-repeats --repeats 4 --max-repeats 3
refused --target-spread --target-spread 0
refused --time-limit --time-limit -1
echo "bad timing options: exit 2, each named"

# ---- 2. a small sweep --------------------------------------------------------------------------------------------
"$radiance" accuracy --trace "$traces/bench_2.rtrace" --knobs steps,debris,effects --repeats 2 --time-limit 0 \
  --frames 1500 --size 32x18 -o "$out/sweep" >"$out/sweep.log" 2>"$out/sweep.err" || { cat "$out/sweep.log" "$out/sweep.err"; fail "accuracy"; }
err() { grep -E "^$1 " "$out/sweep.log" | awk '{print $(NF-4)}'; }  # display mean (levels): the fifth column from the end
awk -v a="$(err 'steps 8')" -v b="$(err 'steps 72')" 'BEGIN { exit !(a > b) }' ||
  fail "8 steps should be less accurate than 72: $(err 'steps 8') vs $(err 'steps 72') levels"
json=$out/sweep/accuracy.json
grep -q '"cost_only": true' "$json" || fail "the debris knob should be cost only"
[ "$(grep -E '^(effects all|cull objects only|skip bloom only|effects needed)' "$out/sweep.log" | grep -c ' identical$')" = 4 ] ||
  fail "every effects setting should render the image of effects all"
[ "$(grep -cE ' (saves|costs) .* the speed' "$out/sweep.log")" = 3 ] || fail "the effects knob should print what each saving saves"
for knob in 'ray steps' debris effects; do grep -q "^$knob: " "$out/sweep.log" || fail "no verdict for $knob"; done
# Two rounds of every setting (the JSON's rounds lists), in two rounds per knob.
rounds=$(tr -d ' \n' <"$json" | grep -o '"rounds":\[[^]]*\]' | grep -o '\[.*' | awk -F, '{print NF}' | sort -u | tr '\n' ' ')
[ "$rounds" = "2 " ] || fail "every setting should have been timed twice, found round counts: $rounds"
[ "$(grep -c ': round 2$' "$out/sweep.err")" = 3 ] || fail "expected one 'round 2' per knob in the progress lines"
echo "sweep: 8 steps $(err 'steps 8') levels, 72 steps $(err 'steps 72'); savings identical; two rounds each"

# ---- 3. the pages in Chromium ------------------------------------------------------------------------------------
"$fixture" "$out/fixture.html" || fail "the page fixture did not write its page"
check_page() {
  local page=$1 name=$2 charts=$3 pictures=$4 width=$5
  browser --window-size="$width,900" --virtual-time-budget=10000 --dump-dom "file://$page" >"$out/$name.dom" 2>"$out/$name.console" ||
    fail "chromium could not load $page"
  if grep -E 'Uncaught|SyntaxError|ReferenceError|TypeError' "$out/$name.console"; then fail "$name: script error"; fi
  grep -q '<div id="errors" hidden="">' "$out/$name.dom" || fail "$name: the page reported an error: $(grep -A2 'id="errors"' "$out/$name.dom")"
  grep -q 'src="http\|src="//\|href="http' "$page" && fail "$name: the page loads something from the network"
  grep -q "<body data-charts=\"$charts\"" "$out/$name.dom" || fail "$name: expected $charts charts, $(grep -o '<body[^>]*>' "$out/$name.dom")"
  grep -o '<body[^>]*>' "$out/$name.dom" | grep -q 'data-fits="yes"' || fail "$name: the page is wider than a $width px window"
  local tags
  tags=$(grep -o '<canvas data-chart[^>]*>' "$out/$name.dom")
  [ "$(echo "$tags" | wc -l)" = "$charts" ] || fail "$name: expected $charts canvases"
  echo "$tags" | grep -v 'data-rendered="yes"' && fail "$name: a chart has no size"
  echo "$tags" | grep -Ev 'width="[1-9][0-9]*" height="[1-9][0-9]*"' && fail "$name: a canvas has no size"
  [ "$(grep -o '<figure><img' "$out/$name.dom" | wc -l)" = "$pictures" ] || fail "$name: expected $pictures pictures"
  browser --window-size="$width,3200" --virtual-time-budget=10000 --screenshot="$out/$name.png" "file://$page" 2>/dev/null ||
    fail "$name: no screenshot"
  [ "$(stat -c %s "$out/$name.png")" -gt 20000 ] || fail "$name: the screenshot is blank"
  echo "$name: $charts charts with a size, $pictures pictures, fits $width px, no script error; screenshot $out/$name.png"
}
# The sweep's page: the summary, error and time for steps, time for debris and effects; the reference, then the knee
# and the next cheaper setting, each with its difference, where the sweep has them. Which settings those are rests on
# measured times (under load the knee can be the cheapest point of the frontier, leaving no next cheaper), so the
# count comes from the sweep's JSON: 1 + 2 per one it names.
named() { tr -d ' \n' <"$json" | grep -o "\"$1\":[0-9][0-9]*" >/dev/null && echo 2 || echo 0; }
sweep_pictures=$((1 + $(named knee) + $(named next_cheaper)))
check_page "$out/sweep/accuracy.html" sweep 5 "$sweep_pictures" 1280
case $sweep_pictures in
  5) heading='The reference, the knee, and the next cheaper setting' ;;
  3) heading='The reference and the knee (no cheaper setting on the frontier)' ;;
  *) heading='The reference (' ;;
esac
grep -qF "<h2>$heading" "$out/sweep.dom" || fail "sweep: the pictures' heading should be '$heading'"
for width in 1280 420; do check_page "$out/fixture.html" "fixture_$width" 9 5 "$width"; done

# What the charts drew, from the made-up sweep whose answers are known (tests/accuracy_fixture.h).
drawn() { grep -o "<canvas data-chart=\"$1\"[^>]*>" "$out/fixture_1280.dom" | grep -o "data-$2=\"[^\"]*\"" | head -1; }
[ "$(drawn summary frontier)" = 'data-frontier="steps 8|steps 32|steps 48|epsilon 0.001|steps 1024|strict"' ] ||
  fail "the frontier drawn is $(drawn summary frontier)"
[ "$(drawn summary defaults)" = 'data-defaults="3"' ] || fail "the summary should mark the three defaults: $(drawn summary defaults)"
for chart in error time; do
  order=$(grep -o "<canvas data-chart=\"$chart\" data-knob=\"steps\"[^>]*>" "$out/fixture_1280.dom" | grep -o 'data-order="[^"]*"')
  [ "$order" = 'data-order="steps 8|steps 16|steps 32|steps 48|steps 72|steps 1024"' ] || fail "steps $chart panel drew x in the order $order"
done
order=$(grep -o '<canvas data-chart="time" data-knob="epsilon"[^>]*>' "$out/fixture_1280.dom" | grep -o 'data-order="[^"]*"')
[ "$order" = 'data-order="epsilon 0.0001|epsilon 0.001|epsilon 0.01"' ] || fail "epsilon drew x in the order $order"
echo "fixture: frontier and x orders as constructed"
