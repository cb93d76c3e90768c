#!/bin/sh
# clang-tidy (14, Debian's) with the checks of .clang-tidy over the C++ sources of kernels/,
# engine/ and io/ (their headers through them), two files at a time. Fails on any finding.
#   scripts/tidy.sh [BUILD_DIR]     # BUILD_DIR holds compile_commands.json (build/release)
# The compiler's own warnings are the build's job (-Werror), so they are off here.
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
command -v clang-tidy-14 >/dev/null || { echo "tidy: clang-tidy-14 not found (scripts/deps.sh)"; exit 2; }
[ -f "$build/compile_commands.json" ] || { echo "tidy: no $build/compile_commands.json (cmake --preset release)"; exit 2; }
cd "$root" || exit 2
out=$(mktemp)
git ls-files 'kernels/*.cpp' 'engine/*.cpp' 'io/*.cpp' |
  xargs -P 2 -n 1 clang-tidy-14 -p "$build" --quiet --extra-arg=-Wno-everything >"$out" 2>/dev/null
status=0
if grep -q "warning:\|error:" "$out"; then
  grep -A3 "warning:\|error:" "$out"
  echo "tidy: $(grep -c 'warning:\|error:' "$out") findings (.clang-tidy lists the checks)"
  status=1
else
  echo "tidy ok ($(git ls-files 'kernels/*.cpp' 'engine/*.cpp' 'io/*.cpp' | wc -l) files)"
fi
rm -f "$out"
exit $status
