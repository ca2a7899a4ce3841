#!/bin/bash
# tools/plot.py columns on a model file's probes CSV: a figure of named columns and probes
# (units from the probe types), and exit 2 naming an unknown column.
# Usage: plot_columns_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin/ancfdae" run "$src/examples/spring_damper.json" --out "$tmp/run" >/dev/null
/usr/bin/python3 "$src/tools/plot.py" columns "$tmp/fig.png" --y block,block_velocity_x,energy "$tmp/run/probes.csv"
test -s "$tmp/fig.png"
# Two files overlaid, the x axis by name.
/usr/bin/python3 "$src/tools/plot.py" columns "$tmp/two.png" --x t --y block_x "$tmp/run/probes.csv" \
  "$tmp/run/probes.csv"
test -s "$tmp/two.png"
# A scenario's CSV with text columns (status) and empty cells (relative_error): only the
# plotted columns need numbers.
"$bin/clamped_beam" --elements 1,2,4 --quiet --csv "$tmp/cb.csv" >/dev/null
/usr/bin/python3 "$src/tools/plot.py" columns "$tmp/cb.png" --x elements --y uy,relative_error "$tmp/cb.csv"
test -s "$tmp/cb.png"
set +e
message=$(/usr/bin/python3 "$src/tools/plot.py" columns "$tmp/bad.png" --y angle "$tmp/run/probes.csv" 2>&1)
code=$?
set -e
test "$code" -eq 2
grep -q "plot.py: error: --y angle: no such column or probe" <<<"$message"
test ! -e "$tmp/bad.png"
echo "plot_columns_test: ok"
