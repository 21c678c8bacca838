#!/usr/bin/env bash
# tools/radiance.sh ARGS — install what is missing, build (Release, in build/), then run `radiance ARGS`.
set -euo pipefail
RADIANCE_ROOT=$(cd "$(dirname "$0")/.." && pwd)
source "$RADIANCE_ROOT/tools/deps.sh"
radiance_install "${RADIANCE_PACKAGES[@]}"
radiance_build "$RADIANCE_ROOT/build" -DCMAKE_BUILD_TYPE=Release >&2
exec "$RADIANCE_ROOT/build/tools/radiance" "$@"
