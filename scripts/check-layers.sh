#!/usr/bin/env bash
# The include graph of the library points down its layers (docs/architecture.md): a file may
# include project headers of its own folder and of folders of a lower layer only, never of its
# own layer's other folders or of a higher one, so the folders form no cycle. Prints each
# offending include (file:line: include) and exits 1 when there is one; CTest runs it
# (test include_layers).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

# Layer of each library folder, lowest first.
declare -A layer=(
  [engine/base]=0
  [engine/linalg]=1 [engine/element]=1
  [engine/model]=2 [engine/theory]=2
  [constraints]=3
  [engine/assembly]=4 [engine/sundials]=4
  [engine/statics]=5 [engine/dynamics]=5 [engine/modal]=5
  [engine/analysis]=6
  [engine/io]=7
  [scenarios/common]=8
  [scenarios]=9
)

# The folder of a path: its longest prefix that is a layer folder.
folder_of() {
  local dir
  dir=$(dirname "$1")
  while [ "$dir" != "." ] && [ -z "${layer[$dir]+set}" ]; do dir=$(dirname "$dir"); done
  echo "$dir"
}

bad=0
files=$(find engine constraints scenarios -name '*.hpp' -o -name '*.cpp' | sort)
for f in $files; do
  from=$(folder_of "$f")
  if [ -z "${layer[$from]+set}" ]; then
    echo "$f: in no layer folder (add its folder to scripts/check-layers.sh)"
    bad=1
    continue
  fi
  while IFS=: read -r line include; do
    target=$(echo "$include" | sed -E 's/^#include "([^"]+)".*/\1/')
    [ -e "$target" ] || continue  # not a project header (or a typo the compiler reports)
    to=$(folder_of "$target")
    [ "$to" = "$from" ] && continue
    if [ -z "${layer[$to]+set}" ] || [ "${layer[$to]}" -ge "${layer[$from]}" ]; then
      echo "$f:$line: $include  (layer ${layer[$from]} $from includes layer ${layer[$to]:-?} $to)"
      bad=1
    fi
  done < <(grep -n '^#include "' "$f" || true)
done
if [ "$bad" -ne 0 ]; then
  echo "check-layers: includes that do not point down the layers (see above)" >&2
  exit 1
fi
echo "check-layers: every include of $(echo "$files" | wc -w) files points down the layers"
