#!/usr/bin/env bash
# Install the Debian 12 packages wetbed needs to build, test and benchmark.
# Installs only what is missing, so a second run is a no-op. Needs root or sudo.
#   scripts/deps.sh --peers   also LIGGGHTS 3.8, the peer of bench/peers/liggghts.py
#   scripts/deps.sh --peers-optimised
#                             also LIGGGHTS 3.8 built here as wetbed is (-O3 -march=native, the
#                             protocol's contact models only) into build/peers/lmp_native, by
#                             scripts/build_liggghts.sh from Debian's source package
#   scripts/deps.sh --viz     also ParaView's pvpython (tests/cli/paraview_test.py,
#                             scripts/render.py under xvfb-run) and ffmpeg (scripts/animate.py's MP4)
set -euo pipefail

build_peer=0
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libtbb-dev libhdf5-dev libtomlplusplus-dev libcli11-dev
  libspdlog-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev
  hdf5-tools python3 python3-numpy python3-h5py python3-matplotlib
  libopenmpi-dev openmpi-bin libbenchmark-tools python3-scipy clang-format clang-tidy
)
for option in "$@"; do
  case "$option" in
    --peers) packages+=(liggghts) ;;
    --peers-optimised) build_peer=1; packages+=(xz-utils) ;;
    --viz) packages+=(python3-paraview ffmpeg xvfb xauth) ;;
    *) echo "deps: unknown option '$option' (scripts/deps.sh [--peers] [--peers-optimised] [--viz])" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

peer() { if [ "$build_peer" = 1 ]; then "$(dirname "$0")/build_liggghts.sh"; fi; }
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages present"
  peer
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then sudo_cmd=(sudo); else
    echo "deps: missing ${missing[*]}; run as root or install sudo" >&2; exit 1
  fi
fi

echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
peer
