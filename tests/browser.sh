# tests/browser.sh — sourced by the tests that open pages in headless Chromium (the benchmark report, the accuracy
# page, the bug report's check page): finds Debian's chromium (tools/test.sh installs it) and defines `browser ARGS`
# with the flags every such test needs (no sandbox and no GPU in a container, no first-run or network noise, scroll
# bars hidden so that screenshots show the page's own width). Needs `fail` defined by the caller.
chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || fail "chromium is not installed (tools/test.sh installs Debian's chromium)"
browser() { "$chromium" --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run \
  --disable-background-networking --hide-scrollbars --enable-logging=stderr "$@"; }
