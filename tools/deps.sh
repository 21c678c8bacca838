# tools/deps.sh — sourced by tools/radiance.sh and tools/test.sh: installs the Debian 12 packages Radiance needs when
# they are missing, and configures + builds a tree. Nothing else on the machine is assumed.

RADIANCE_PACKAGES=(
  cmake ninja-build g++ pkg-config
  libglm-dev libfmt-dev libcli11-dev nlohmann-json3-dev libxxhash-dev libzstd-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev libopenexr-dev libpng-dev
  libvulkan-dev mesa-vulkan-drivers glslang-tools glslang-dev spirv-tools
  libglfw3-dev libimgui-dev
)
RADIANCE_TEST_PACKAGES=(clang libclang-rt-14-dev vulkan-validationlayers chromium fonts-dejavu-core
  xvfb xauth xdotool x11-apps imagemagick)

radiance_install() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "radiance: missing Debian packages: ${missing[*]} (run as root, or: sudo apt-get install ${missing[*]})" >&2
    exit 3
  fi
  echo "radiance: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq || { echo "radiance: apt-get update failed" >&2; exit 3; }
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null ||
    { echo "radiance: apt-get install ${missing[*]} failed" >&2; exit 3; }
}

# radiance_build DIR [cmake args...]: configure (once) and build DIR from the repository root.
radiance_build() {
  local dir=$1
  shift
  if [ ! -f "$dir/build.ninja" ]; then
    cmake -S "$RADIANCE_ROOT" -B "$dir" -G Ninja "$@" >/dev/null || { echo "radiance: cmake configure failed" >&2; exit 3; }
  fi
  echo "radiance: building $dir" >&2
  local log
  log=$(mktemp)
  if ! cmake --build "$dir" -- -j"$(nproc)" >"$log" 2>&1; then
    cat "$log" >&2
    rm -f "$log"
    echo "radiance: build failed" >&2
    exit 3
  fi
  rm -f "$log"
}
