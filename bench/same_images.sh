#!/usr/bin/env bash
# Renders every scene in scenes/ with two vmls builds and checks that the images are identical:
# the behaviour check of a refactoring (docs/architecture.md). Scenes render at SIZE x SIZE
# (default 128); the derived data the scenes name (out/data: the bucky ball's 1.15M tets, the
# torus, the stent's raw file) is made first with the NEW build where it is missing.
#
# usage: bench/same_images.sh OLD_VMLS NEW_VMLS [OUT_DIR] [SIZE]
#   e.g. bench/same_images.sh ../before/build/src/app/vmls build/src/app/vmls
# Prints one line per scene (RMSE, max abs, differing pixels) and exits 1 unless every scene
# renders to the same EXR with both builds (RMSE 0 and max abs 0).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
old=$(realpath "$1")
new=$(realpath "$2")
out=${3:-out/same_images}
size=${4:-128}
for b in "$old" "$new"; do
  [ -x "$b" ] || { echo "same_images: '$b' is not an executable" >&2; exit 2; }
done
mkdir -p "$out/old" "$out/new"

source bench/scene_data.sh
make_scene_data "$new"

failed=0
for scene in scenes/*.toml; do
  name=$(basename "$scene" .toml)
  for side in old new; do
    bin=$old
    [ "$side" = new ] && bin=$new
    if ! "$bin" render "$scene" --set camera.width="$size" --set camera.height="$size" \
         -o "$out/$side/$name.exr" > "$out/$side/$name.log" 2>&1; then
      echo "$name: the $side build failed to render it (see $out/$side/$name.log)"
      failed=1
      continue 2
    fi
  done
  report=$("$new" compare "$out/old/$name.exr" "$out/new/$name.exr")
  rmse=$(awk '$1 == "rmse" {print $2}' <<< "$report")
  maxabs=$(awk '$1 == "max_abs" {print $2}' <<< "$report")
  over=$(awk '$1 == "pixels_over_1/255" {print $2}' <<< "$report")
  verdict=same
  if [ "$rmse" != 0 ] || [ "$maxabs" != 0 ]; then verdict=DIFFERENT; failed=1; fi
  printf '%-22s rmse %-10s max_abs %-10s pixels_over_1/255 %-6s %s\n' "$name" "$rmse" "$maxabs" \
    "$over" "$verdict"
done
if [ "$failed" = 0 ]; then
  echo "every scene renders to the same image with both builds (${size}x${size})"
fi
exit "$failed"
