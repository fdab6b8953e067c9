#!/usr/bin/env bash
# vmls view under Xvfb with a scripted session: its screenshot must match vmls render of the same
# scene and camera (RMSE <= 1e-3). Exits 77 (a CTest skip) when xvfb-run is not installed.
# usage: view_xvfb.sh VMLS SCENE OUTDIR
set -euo pipefail
vmls=$1 scene=$2 out=$3
if ! command -v xvfb-run >/dev/null; then
  echo "skipped: xvfb-run is not installed (Debian: apt-get install xvfb xauth, or run .ci/install)"
  exit 77
fi
mkdir -p "$out"
xvfb-run -a "$vmls" view "$scene" --validate --frames 3 --orbit 0 --screenshot "$out/view.exr"
"$vmls" render "$scene" --validate -o "$out/render.exr"
report=$("$vmls" compare "$out/view.exr" "$out/render.exr" --diff "$out/diff.png")
echo "$report"
rmse=$(awk '$1 == "rmse" { print $2 }' <<<"$report")
awk -v r="$rmse" 'BEGIN { exit !(r <= 1e-3) }' || { echo "RMSE $rmse exceeds 1e-3"; exit 1; }
