#!/usr/bin/env bash
# Figures of the interactive window on this machine (lavapipe in CI), written to
# bench/results/view.md: frames per second while orbiting (progressive previews, and full
# quality) and the latency of a transfer-function edit to the refined frame, at 512^2, on
# Marschner-Lobb and the torso, also with two busy processes on the cores for the first 5 s (the
# previews must come back once they end); and screenshots of the window with the panel open
# (Xvfb) in docs/view/. Needs xvfb-run (bash .ci/install). Usage: bash bench/view.sh [BUILD_DIR]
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
  echo "on $(nproc) cores, $(date -u +%Y-%m-%d). Progressive: orbiting 2 degrees a frame with the previews the"
  echo "window shows while the view moves (one of five sizes from 1/4 to 1/16 of the window per axis,"
  echo "picked from the previews' GPU time: coarser over 80 ms, finer when predicted within 64 ms),"
  echo "scaled to the window; then frames of the last preview's size rendered at a fixed size, the same"
  echo "views, to compare. Full quality: a whole 512x512 frame per step. Edit: the middle control"
  echo "point's extinction and colour changed through the transfer-function editor; the window keeps"
  echo "its frame while the tables build, then shows two previews and the full frame. \"with load\": two"
  echo "busy processes (\`sh -c 'while :; do :; done'\`) run for the first 5 s of the command."
  echo
  echo "## Preintegration tables of every scene (512^2, all levels, CPU, $(nproc) threads)"
  echo
  echo "| scene | levels | build |"
  echo "|---|---|---|"
  for f in scenes/*.toml; do
    line=$("$vmls" render "$f" --set camera.width=8 --set camera.height=8 -o "out/view/tables.exr" 2>/dev/null | tail -1) || continue
    levels=$("$vmls" info "$f" 2>/dev/null | sed -n 's/.*x \([0-9]*\) lengths.*/\1/p')
    ms=$(sed -n 's/.*tables \([0-9.]*\) ms.*/\1/p' <<<"$line")
    echo "| $(basename "$f" .toml) | $levels | $ms ms |"
  done
  echo
  for scene in marschner_lobb torso; do
    echo "## $scene"
    echo
    echo '```'
    xvfb-run -a "$vmls" view "scenes/$scene.toml" --measure --frames 20 2>&1 | grep -v "^\s*$"
    echo '```'
    echo
    echo "### $scene, with load"
    echo
    echo '```'
    timeout 5 sh -c 'while :; do :; done' &
    timeout 5 sh -c 'while :; do :; done' &
    xvfb-run -a "$vmls" view "scenes/$scene.toml" --measure --frames 40 2>&1 | grep -v "^\s*$"
    wait
    echo '```'
    echo
  done
} > "$out.tmp"
mv "$out.tmp" "$out"
cat "$out"
# The window with the panel open, every section unfolded, as it shows on screen (the window's
# own frame, read back).
for scene in marschner_lobb torso; do
  xvfb-run -a "$vmls" view "scenes/$scene.toml" --frames 3 --panel --set camera.width=900 \
    --set camera.height=1000 --window-shot "docs/view/${scene}_panel.png" > /dev/null
  echo "docs/view/${scene}_panel.png"
done
