#!/usr/bin/env bash
# LIGGGHTS 3.8 built as wetbed is built, for bench/peers/liggghts.py: Debian's own source
# (liggghts_3.8.0+repack1.orig.tar.xz from the deb-src archive), -O3 -march=native, no VTK,
# and only the contact models the reference protocol uses (hooke/stiffness, tangential
# history, without cohesion and with easo/capillary/viscous; no rolling friction; the
# default surface). Debian's package is a generic -O2 build of every model combination.
#
#   scripts/build_liggghts.sh [DIR]      # default build/peers; prints the executable's path
#   bench/peers/liggghts.py --liggghts build/peers/lmp_native --wetbed build/release/bench/wetbed_protocol_bench
#
# Needs root or sudo once, to add a deb-src entry beside Debian's deb sources; the source
# tarball is kept in DIR, and a second run with the executable present does nothing.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mkdir -p "${1:-$root/build/peers}" && cd "${1:-$root/build/peers}" && pwd)
exe="$dir/lmp_native"
if [ -x "$exe" ]; then
  echo "$exe"
  exit 0
fi
command -v mpicxx >/dev/null || { echo "build_liggghts: mpicxx missing (scripts/deps.sh installs libopenmpi-dev)" >&2; exit 1; }
command -v xz >/dev/null || { echo "build_liggghts: xz missing (apt-get install xz-utils)" >&2; exit 1; }

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "build_liggghts: run as root or install sudo (to add a deb-src entry)" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
tarball=$(ls "$dir"/liggghts_3.8.0*.orig.tar.xz 2>/dev/null | head -1 || true)
if [ -z "$tarball" ]; then
  src_list=/etc/apt/sources.list.d/wetbed-deb-src.sources
  if ! grep -rqs '^Types:.*deb-src' /etc/apt/sources.list.d/ && ! grep -qs '^deb-src' /etc/apt/sources.list; then
    [ -f /etc/apt/sources.list.d/debian.sources ] ||
      { echo "build_liggghts: no /etc/apt/sources.list.d/debian.sources to take a deb-src entry from; add one" >&2; exit 1; }
    # Debian's deb822 entries with Types: deb-src, the same archives and suites.
    sed 's/^Types: deb$/Types: deb-src/' /etc/apt/sources.list.d/debian.sources | "${sudo_cmd[@]}" tee "$src_list" >/dev/null
  fi
  "${sudo_cmd[@]}" apt-get update -qq
  # The Debian patch tarball is not needed (its patches are packaging): the original suffices.
  (cd "$dir" && apt-get source --download-only liggghts >"$dir/source.log" 2>&1 || true)
  tarball=$(ls "$dir"/liggghts_3.8.0*.orig.tar.xz 2>/dev/null | head -1 || true)
  [ -n "$tarball" ] || { tail -5 "$dir/source.log" >&2; echo "build_liggghts: apt-get source liggghts fetched no orig tarball into $dir" >&2; exit 1; }
fi

work="$dir/src"
rm -rf "$work"
mkdir -p "$work"
tar -xJf "$tarball" -C "$work" --strip-components=1
cd "$work/src"
# The makefile: Debian's Makefile.mpi with wetbed's optimisation flags and without VTK.
sed -e 's/^CCFLAGS =.*/CCFLAGS =\t-O3 -march=native -funroll-loops -fstrict-aliasing -Wno-unused-result -fPIC/' \
    -e 's/^LINKFLAGS =.*/LINKFLAGS =\t-O3 -march=native -fPIC/' \
    -e 's/^LMP_INC =.*/LMP_INC =\t-DLAMMPS_GZIP/' \
    -e 's/^VTK_INC =.*/VTK_INC =/' -e 's/^VTK_PATH =.*/VTK_PATH =/' -e 's/^VTK_LIB =.*/VTK_LIB =/' \
    MAKE/Makefile.mpi > MAKE/Makefile.native
cat > style_contact_model.whitelist <<'EOF'
GRAN_MODEL(HOOKE_STIFFNESS, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_DEFAULT)
GRAN_MODEL(HOOKE_STIFFNESS, TANGENTIAL_HISTORY, COHESION_EASO_CAPILLARY_VISCOUS, ROLLING_OFF, SURFACE_DEFAULT)
EOF
# g++ 12 refuses utils.h's cast of a temporary stream (Debian patches it; the patch set is
# not fetched): the same conversion through a named stream.
sed -i 's|return static_cast< std::ostringstream & >(( std::ostringstream() << std::dec << a ) ).str();|std::ostringstream s; s << std::dec << a; return s.str();|' utils.h
grep -q 'std::ostringstream s; s << std::dec << a;' utils.h || { echo "build_liggghts: utils.h not as expected" >&2; exit 1; }
# finish.cpp compares a pointer with 0 by '>', which g++ 12 refuses: the same test as != 0.
sed -i 's|if (neighbor->lists\[m\]->numneigh > 0) {|if (neighbor->lists[m]->numneigh != 0) {|' finish.cpp
grep -q 'numneigh != 0) {' finish.cpp || { echo "build_liggghts: finish.cpp not as expected" >&2; exit 1; }
# VTK sources stay out of the build (LAMMPS_VTK is not defined, but some include VTK headers).
for f in *vtk*.cpp *vtk*.h; do [ -e "$f" ] && rm -f "$f"; done
make native -j"$(nproc)" >"$dir/build.log" 2>&1 || { tail -20 "$dir/build.log" >&2; exit 1; }
cp lmp_native "$exe"
echo "$exe"
