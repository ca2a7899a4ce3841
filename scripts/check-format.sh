#!/usr/bin/env bash
# The C++ sources follow .clang-format (clang-format 14, Debian's): prints the files that do not
# and exits 1 when there is one; CTest runs it (test clang_format). Reformat with
#   clang-format -i $(find engine constraints scenarios test bench fuzz examples -name '*.[ch]pp')
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
files=$(find engine constraints scenarios test bench fuzz examples -name '*.cpp' -o -name '*.hpp' | sort)
if ! out=$(clang-format --dry-run --Werror $files 2>&1); then
  echo "$out" | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error:.*/\1: not formatted as .clang-format says/p' | sort -u
  echo "check-format: reformat the files above with clang-format -i" >&2
  exit 1
fi
echo "check-format: $(echo "$files" | wc -w) files follow .clang-format"
