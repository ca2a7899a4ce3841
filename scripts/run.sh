#!/usr/bin/env bash
# The main job: build if needed, then run the default scenario with its defaults.
# Arguments are passed to the scenario.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/build.sh"
exec "$root/build/scenarios/clamped_beam" "$@"
