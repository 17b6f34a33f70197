#!/usr/bin/env bash
# Set-up plus the main job on a real mesh: installs what is missing, builds, then computes
# certified optimal cones on libcgal-demo's cow.off, printing a summary and writing
# results/cow.{h5,xdmf,msh,cones.txt} and pictures. Extra arguments go to madcones
# (e.g. scripts/demo.sh --lambda 0.2).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
mkdir -p "$here/results"
"$here/build/apps/madcones" "${CGAL_DATA_DIR:-$here/.data/cgal}/data/meshes/cow.off" \
  --output "$here/results/cow" "$@"
