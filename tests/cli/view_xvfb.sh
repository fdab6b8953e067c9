#!/usr/bin/env bash
# vmls view under Xvfb with scripted sessions (validation layer on, any message fails):
# 1. the screenshot of the rendering matches vmls render of the same scene and camera
#    (RMSE <= 1e-3), and the window, panel hidden, shows exactly that image;
# 2. orbiting, the last frame equals vmls render of the scene the session saves with its camera;
# 3. with the panel open, the window differs from the rendering where the panel is drawn.
# Exits 77 (a CTest skip) when xvfb-run is not installed.
# usage: view_xvfb.sh VMLS SCENE OUTDIR
set -euo pipefail
vmls=$1 scene=$2 out=$3
if ! command -v xvfb-run >/dev/null; then
  echo "skipped: xvfb-run is not installed (Debian: apt-get install xvfb xauth, or run .ci/install)"
  exit 77
fi
mkdir -p "$out"
xvfb-run -a "$vmls" view "$scene" --validate --frames 3 --orbit 0 --screenshot "$out/view.exr" \
  --window-shot "$out/window.png"
"$vmls" render "$scene" --validate -o "$out/render.exr"
report=$("$vmls" compare "$out/view.exr" "$out/render.exr" --diff "$out/diff.png")
echo "$report"
rmse=$(awk '$1 == "rmse" { print $2 }' <<<"$report")
awk -v r="$rmse" 'BEGIN { exit !(r <= 1e-3) }' || { echo "RMSE $rmse exceeds 1e-3"; exit 1; }

# Orbiting: the last frame equals vmls render of the scene the session saves (its camera moved).
xvfb-run -a "$vmls" view "$scene" --validate --frames 3 --orbit 40 --screenshot "$out/orbit.exr" \
  --save-scene "$out/orbit.toml"
grep -q "^eye = " "$out/orbit.toml" || { echo "the saved scene has no camera eye"; exit 1; }
"$vmls" render "$out/orbit.toml" --validate -o "$out/orbit_render.exr"
report=$("$vmls" compare "$out/orbit.exr" "$out/orbit_render.exr")
echo "orbit 40 degrees: $report" | head -1
rmse=$(awk '$1 == "rmse" { print $2 }' <<<"$report")
awk -v r="$rmse" 'BEGIN { exit !(r <= 1e-3) }' || { echo "orbit RMSE $rmse exceeds 1e-3"; exit 1; }
report=$("$vmls" compare "$out/orbit.exr" "$out/view.exr")
rmse=$(awk '$1 == "rmse" { print $2 }' <<<"$report")
awk -v r="$rmse" 'BEGIN { exit !(r > 1e-3) }' || { echo "the orbit did not move the camera"; exit 1; }

xvfb-run -a "$vmls" view "$scene" --validate --frames 3 --panel --window-shot "$out/window_panel.png"
# The window's pixels against the rendering's PNG (8-bit sRGB both): equal without the panel
# (up to 1 level of rounding), and a good share different with it.
python3 - "$out/render.png" "$out/window.png" "$out/window_panel.png" <<'PY'
import sys, zlib, struct

def read_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, color = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and color == 2, f"{path}: not 8-bit RGB"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), 3 * w, [], bytearray(3 * w)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b = prev[i]
            c = prev[i - 3] if i >= 3 else 0
            if f == 1: line[i] = (line[i] + a) & 255
            elif f == 2: line[i] = (line[i] + b) & 255
            elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, b"".join(rows)

render, window, panel = (read_png(p) for p in sys.argv[1:4])
assert render[:2] == window[:2] == panel[:2], "sizes differ"
worst = max(abs(a - b) for a, b in zip(render[2], window[2]))
px = render[0] * render[1]
panel_px = sum(1 for i in range(px) if render[2][3 * i:3 * i + 3] != panel[2][3 * i:3 * i + 3])
print(f"window vs render.png: max difference {worst} levels; with the panel {panel_px / px:.1%} of pixels differ")
assert worst <= 1, "the window does not show the rendering"
assert panel_px / px > 0.1, "the panel is not drawn"
PY
