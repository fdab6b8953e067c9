#!/usr/bin/env bash
# Figures of the interactive window on this machine (lavapipe in CI), written to
# bench/results/view.md: frames per second while orbiting (progressive previews, and full
# quality), previews against frames of their size rendered outside the previews' loop, and the
# latency of a transfer-function edit to the refined frame, at 512^2, on every scene, also with
# two busy processes on the cores for the first 5 s (the previews must come back once they end);
# and screenshots of the window with the panel open (Xvfb) in docs/view/. Needs xvfb-run (bash
# .ci/install). Usage: bash bench/view.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
vmls=$build/src/app/vmls
out=bench/results/view.md
mkdir -p docs/view out/view
measure() {  # scene frames [load]: the --measure output, blank lines dropped
  if [ -n "${3:-}" ]; then
    timeout 5 sh -c 'while :; do :; done' &
    timeout 5 sh -c 'while :; do :; done' &
  fi
  xvfb-run -a "$vmls" view "scenes/$1.toml" --measure --frames "$2" 2>&1 | grep -v "^\s*$"
  wait
}
fps() { awk '/^orbiting, progressive/ { printf "%.1f", $(NF - 1) }' "$1"; }
paired() {  # the first "preview / fixed": the paired renders'
  awk '/right after each/ { sub(/.*right after each: [^,]*, preview \/ fixed /, ""); printf "%.2f", $1 }' "$1"
}
widths() { sed -n 's/^  preview widths in order: //p' "$1"; }
scenes=$(ls scenes/*.toml | xargs -n1 basename | sed 's/\.toml$//')
for scene in $scenes; do
  measure "$scene" 20 > "out/view/$scene.txt"
  measure "$scene" 100 load > "out/view/${scene}_load.txt"
done
{
  echo "# vmls view: frame rates and edit latency"
  echo
  echo "Measured by \`bash bench/view.sh\` with \`vmls view SCENE --measure\` under Xvfb, 512x512 window,"
  echo "on $(nproc) cores, $(date -u +%Y-%m-%d), every scene. Progressive: orbiting 2 degrees a frame with the"
  echo "previews the window shows while the view moves (one of five sizes from 1/4 to 1/16 of the"
  echo "window per axis, picked from the previews' GPU time: coarser over 80 ms, finer when predicted"
  echo "within 64 ms), scaled to the window. Each preview is followed by a frame of its size outside the"
  echo "previews' loop, the view 1 degree on (never rendered before), not presented and left out of"
  echo "the frame rate: \"preview / fixed\" compares the two under the same load. Then an orbit of"
  echo "fixed-size frames of the last preview's size, 1 degree on from the previews' views, afterwards"
  echo "(under load, the load has ended by then). Full quality:"
  echo "a whole 512x512 frame per step. Edit: the middle control point's extinction and colour changed"
  echo "through the transfer-function editor; the window keeps its frame while the tables build, then"
  echo "shows two previews and the full frame. \"with load\": two busy processes"
  echo "(\`sh -c 'while :; do :; done'\`) run for the first 5 s of a 100-frame orbit; \"each second\" shows"
  echo "the previews' sizes falling under the load and coming back once it ends."
  echo
  echo "| scene | progressive frames/s | with load | preview / fixed | with load | previews with load, in order |"
  echo "|---|---|---|---|---|---|"
  for scene in $scenes; do
    a=out/view/$scene.txt b=out/view/${scene}_load.txt
    echo "| $scene | $(fps "$a") | $(fps "$b") | $(paired "$a") | $(paired "$b") | $(widths "$b") |"
  done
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
  for scene in $scenes; do
    echo "## $scene"
    echo
    echo '```'
    cat "out/view/$scene.txt"
    echo '```'
    echo
    echo "### $scene, with load"
    echo
    echo '```'
    cat "out/view/${scene}_load.txt"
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
