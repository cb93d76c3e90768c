#!/bin/sh
# Fails when a C++ file of the tree is not in the house style (.clang-format): the
# command that fixes it is `git ls-files '*.cpp' '*.hpp' | xargs clang-format -i`.
# Skipped (77) where clang-format 14 is absent: another version formats differently.
root=$1
command -v clang-format >/dev/null || { echo "clang-format not found: skipped"; exit 77; }
clang-format --version | grep -q "version 14\." || { echo "not clang-format 14: skipped"; exit 77; }
cd "$root" || exit 2
files=$(git ls-files '*.cpp' '*.hpp' 2>/dev/null) || files=$(find kernels engine io bench tests -name '*.[ch]pp')
# shellcheck disable=SC2086
clang-format --dry-run --Werror $files 2>&1 | grep "error:" | sed 's/:[0-9]*:[0-9]*: error:.*//' | sort -u > /tmp/wetbed_format.$$
if [ -s /tmp/wetbed_format.$$ ]; then
  echo "not formatted (clang-format -i FILE):"; cat /tmp/wetbed_format.$$; rm -f /tmp/wetbed_format.$$; exit 1
fi
rm -f /tmp/wetbed_format.$$
echo "format ok ($(echo $files | wc -w) files)"
