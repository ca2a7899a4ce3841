#!/usr/bin/env bash
# Regenerate the figures under docs/figures/ from fresh scenario runs (needs
# python3-matplotlib, used through Debian's /usr/bin/python3; scripts/install-deps.sh installs it).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh" >/dev/null
bin="$root/build/scenarios"
tmp=$(mktemp -d)
for taper in I II II-consistent; do
  "$bin/clamped_beam" --taper "$taper" --json "$tmp/clamped_$taper.json" >/dev/null
done
"$bin/pendulum" --integrator ida --quiet --csv "$tmp/ida.csv" >/dev/null
"$bin/pendulum" --integrator generalized-alpha --quiet --csv "$tmp/generalized-alpha.csv" >/dev/null
"$bin/pendulum" --integrator hht --alpha -0.2 --quiet --csv "$tmp/hht.csv" >/dev/null
mkdir "$tmp/slider_crank"
"$bin/slider_crank" --t-end 0.0838 --quiet --csv "$tmp/slider_crank/ida.csv" >/dev/null
"$bin/slider_crank" --t-end 0.0838 --integrator generalized-alpha --quiet \
  --csv "$tmp/slider_crank/generalized-alpha.csv" >/dev/null
/usr/bin/python3 "$root/tools/plot.py" slider_crank "$root/docs/figures/slider_crank.png" \
  "$tmp"/slider_crank/ida.csv "$tmp"/slider_crank/generalized-alpha.csv
# The bend at P = 0..600, both formulations; the spin-up with both kinds of integrator (IDA,
# resolving the beam's axial vibration, takes about 2.5 min).
loads=$(seq -s, 0 50 600)
"$bin/bent_cantilever" --load "$loads" --elements 8,32 --formulation continuum --quiet --json "$tmp/bend_continuum.json" >/dev/null
"$bin/bent_cantilever" --load "$loads" --elements 32 --formulation enhanced --quiet --json "$tmp/bend_enhanced.json" >/dev/null
/usr/bin/python3 "$root/tools/plot.py" bent_cantilever "$root/docs/figures/bent_cantilever.png" \
  "$tmp"/bend_continuum.json "$tmp"/bend_enhanced.json
mkdir "$tmp/spin_up"
"$bin/spin_up" --quiet --csv "$tmp/spin_up/hht.csv" >/dev/null
"$bin/spin_up" --integrator ida --quiet --csv "$tmp/spin_up/ida.csv" >/dev/null
/usr/bin/python3 "$root/tools/plot.py" spin_up "$root/docs/figures/spin_up.png" "$tmp"/spin_up/hht.csv "$tmp"/spin_up/ida.csv
"$bin/modal" --taper I --json "$tmp/modal_I.json" >/dev/null
"$bin/modal" --taper II --json "$tmp/modal_II.json" >/dev/null
/usr/bin/python3 "$root/tools/plot.py" clamped_beam "$root/docs/figures/clamped_beam.png" "$tmp"/clamped_*.json
/usr/bin/python3 "$root/tools/plot.py" pendulum "$root/docs/figures/pendulum.png" "$tmp"/ida.csv "$tmp"/generalized-alpha.csv "$tmp"/hht.csv
/usr/bin/python3 "$root/tools/plot.py" modal "$root/docs/figures/modal.png" "$tmp"/modal_I.json "$tmp"/modal_II.json
rm -rf "$tmp"
# Work-precision study (about 4 min: 26 settings x 3 repeats plus 3 reference runs); also
# rewrites docs/work-precision.csv and docs/work-precision.md.
/usr/bin/python3 "$root/tools/work_precision.py" --pendulum "$bin/pendulum"
echo "figures: docs/figures/clamped_beam.png pendulum.png modal.png slider_crank.png bent_cantilever.png spin_up.png work_precision.png"
