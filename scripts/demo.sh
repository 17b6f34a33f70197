#!/usr/bin/env bash
# Set-up plus the main job on a real mesh (libcgal-demo's cow.off), printing a summary and
# writing results to results/. Extra arguments are passed to the app.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
mkdir -p "$here/results"
"$here/build/apps/madcones-meshinfo" "$here/.data/cgal/data/meshes/cow.off" \
  --output "$here/results/cow" "$@"
