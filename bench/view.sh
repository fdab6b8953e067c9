#!/usr/bin/env bash
# Figures of the interactive window on this machine (lavapipe in CI), written to
# bench/results/view.md: frames per second while orbiting (1/4-resolution progressive previews,
# and full quality) and the latency of a transfer-function edit to the refined frame, at 512^2,
# on Marschner-Lobb and the torso; and screenshots of the window with the panel open (Xvfb) in
# docs/view/. Needs xvfb-run (bash .ci/install). Usage: bash bench/view.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
vmls=$build/src/app/vmls
out=bench/results/view.md
mkdir -p docs/view out/view
{
  echo "# vmls view: frame rates and edit latency"
  echo
  echo "Measured by \`bash bench/view.sh\` with \`vmls view SCENE --measure\` under Xvfb, 512x512 window,"
  echo "on $(nproc) cores, $(date -u +%Y-%m-%d). Progressive: the 128x128 preview the window shows while"
  echo "the view moves (scaled to the window). Full quality: a whole 512x512 frame per step. Edit: the"
  echo "middle control point's extinction and colour changed through the transfer-function editor, to the"
  echo "first full-quality frame with the new tables (previews are shown while the tables build)."
  echo
  for scene in marschner_lobb torso; do
    echo "## $scene"
    echo
    echo '```'
    xvfb-run -a "$vmls" view "scenes/$scene.toml" --measure --frames 20 2>&1 | grep -v "^\s*$"
    echo '```'
    echo
  done
} > "$out.tmp"
mv "$out.tmp" "$out"
cat "$out"
# The window with the panel open, as it shows on screen (the window's own frame, read back).
for scene in marschner_lobb torso; do
  xvfb-run -a "$vmls" view "scenes/$scene.toml" --frames 3 --panel --set camera.width=860 \
    --set camera.height=720 --window-shot "docs/view/${scene}_panel.png" > /dev/null
  echo "docs/view/${scene}_panel.png"
done
