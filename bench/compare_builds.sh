#!/usr/bin/env bash
# Before/after in one run: renders every scene in scenes/ with two vmls builds, alternating, and
# tabulates per scene the GPU times, evaluations, their ratios and the RMSE between the two images.
#
# usage: bench/compare_builds.sh [--scenes A,B,..] [--repeats N] [--best] [--old-scenes DIR]
#                                OLD_BUILD NEW_BUILD [OUT_DIR] [SIZE] [-- RENDER_ARGS ...]
#   OLD_BUILD, NEW_BUILD  build directories (their src/app/vmls) or vmls executables
#   OUT_DIR               default out/compare_builds; the table is also written to OUT_DIR/compare.md
#   SIZE                  image width and height, default 512
#   --scenes (env SCENES) scene names (file names without .toml, comma or space separated)
#   --repeats (env REPEATS) renders per scene and build, default 1; the median GPU time is
#                         reported, or the best with --best (env BEST=1)
#   --old-scenes DIR      the old build renders DIR/NAME.toml (the scene files of its own
#                         checkout, e.g. a worktree's scenes/, when the new ones use keys it
#                         does not know); default: both render scenes/NAME.toml
#   -- RENDER_ARGS        passed to both builds' `vmls render`, e.g. -- --set integration.skip_empty=false
# Scenes render old then new, then new then old, and so on (per scene and repeat), so that load
# drifts hit both builds alike. Exits 1 if any render fails (the other scenes still run).
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }

scenes=${SCENES:-}
repeats=${REPEATS:-1}
best=${BEST:-0}
old_scenes=scenes
positional=()
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --scenes) [ $# -ge 2 ] || usage; scenes=$2; shift 2 ;;
    --repeats) [ $# -ge 2 ] || usage; repeats=$2; shift 2 ;;
    --best) best=1; shift ;;
    --old-scenes) [ $# -ge 2 ] || usage; old_scenes=${2%/}; shift 2 ;;
    -h|--help) usage ;;
    --) shift; extra=("$@"); break ;;
    *) positional+=("$1"); shift ;;
  esac
done
[ ${#positional[@]} -ge 2 ] && [ ${#positional[@]} -le 4 ] || usage
[[ $repeats =~ ^[1-9][0-9]*$ ]] || { echo "compare_builds: --repeats must be >= 1" >&2; exit 2; }

# A build directory's vmls, or the executable itself.
vmls_of() {
  local p=$1
  [ -d "$p" ] && p=$p/src/app/vmls
  [ -x "$p" ] && [ -f "$p" ] || { echo "compare_builds: no vmls executable at '$p'" >&2; exit 2; }
  realpath "$p"
}
old=$(vmls_of "${positional[0]}")
new=$(vmls_of "${positional[1]}")
out=${positional[2]:-out/compare_builds}
size=${positional[3]:-512}
[[ $size =~ ^[1-9][0-9]*$ ]] || { echo "compare_builds: SIZE must be a positive integer" >&2; exit 2; }

source bench/scene_data.sh
make_scene_data "$new"

files=()
if [ -n "$scenes" ]; then
  for s in ${scenes//,/ }; do
    [ -f "scenes/$s.toml" ] || { echo "compare_builds: no scene scenes/$s.toml" >&2; exit 2; }
    files+=("scenes/$s.toml")
  done
else
  files=(scenes/*.toml)
fi

rm -rf "$out/old" "$out/new"
mkdir -p "$out/old" "$out/new"
failed=0
index=-1
for scene in "${files[@]}"; do
  name=$(basename "$scene" .toml)
  index=$((index + 1))
  for ((k = 0; k < repeats; k++)); do
    order="old new"
    (( (index + k) % 2 == 1 )) && order="new old"
    for side in $order; do
      bin=$old
      file=$old_scenes/$name.toml
      [ "$side" = new ] && bin=$new && file=$scene
      if ! "$bin" render "$file" --set camera.width="$size" --set camera.height="$size" \
           ${extra[@]+"${extra[@]}"} -o "$out/$side/$name.exr" > "$out/$side/$name.log" 2>&1; then
        echo "compare_builds: $name: the $side build failed to render it (see $out/$side/$name.log)" >&2
        failed=1
        rm -f "$out/old/$name".r*.json "$out/new/$name".r*.json
        continue 3
      fi
      cp "$out/$side/$name.json" "$out/$side/$name.r$k.json"
    done
  done
  "$new" compare "$out/old/$name.exr" "$out/new/$name.exr" > "$out/$name.compare" ||
    { echo "compare_builds: $name: vmls compare failed" >&2; failed=1; }
done

# The table, from the stats JSON of every render and the compare reports.
python3 - "$out" "$size" "$repeats" "$best" "$old" "$new" "${files[@]}" <<'EOF' | tee "$out/compare.md"
import json, os, statistics, sys

out, size, repeats, best, old, new = sys.argv[1:7]
scenes = [os.path.basename(f)[:-5] for f in sys.argv[7:]]
repeats, best = int(repeats), best == "1"

def runs(side, name):
    paths = [f"{out}/{side}/{name}.r{k}.json" for k in range(repeats)]
    return [json.load(open(p)) for p in paths if os.path.exists(p)]

def skipped(stats):
    # The share of ray length skipped, under whichever key holds it (absent before skipping).
    for key, value in stats.items():
        if "skipped" in key and isinstance(value, (int, float)) and not isinstance(value, bool):
            return f"{100 * value:.1f}%" if 0 <= value <= 1 else f"{value:.4g}"
    return "-"

def ratio(a, b):
    return f"{a / b:.2f}" if b else "-"

pick = min if best else statistics.median
print(f"Old: `{old}`  ")
print(f"New: `{new}`  ")
print(f"{size}x{size}, {repeats} render(s) per scene and build, alternating; "
      f"GPU ms: the {'best' if best else 'median'}.\n")
print("| scene | scheme | old ms | new ms | time ratio old/new | old evals | new evals | "
      "eval ratio | evals/s old | evals/s new | RMSE old vs new | skipped share | "
      "hull ms old | hull ms new |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for name in scenes:
    o, n = runs("old", name), runs("new", name)
    if len(o) < repeats or len(n) < repeats:
        print(f"| {name} | render failed | | | | | | | | | | | | |")
        continue
    oms = pick([r["render_ms"] for r in o])
    nms = pick([r["render_ms"] for r in n])
    def hull(rs):
        # A mesh's hull pass, part of render_ms (absent for grids and before the key existed).
        ms = [r["hull_ms"] for r in rs if "hull_ms" in r]
        return f"{pick(ms):.1f}" if len(ms) == len(rs) else "-"
    oev, nev = o[-1]["mls_evaluations"], n[-1]["mls_evaluations"]
    def integration(stats):
        # The scheme, and the adaptive scheme's subdivision where the stats name one.
        s = stats.get("scheme", "?")
        return s + (f" ({stats['subdivision']})" if "subdivision" in stats else "")
    scheme = integration(o[-1])
    if integration(n[-1]) != scheme:
        scheme += " → " + integration(n[-1])
    rmse = "-"
    report = f"{out}/{name}.compare"
    if os.path.exists(report):
        for line in open(report):
            if line.split()[:1] == ["rmse"]:
                rmse = line.split()[1]
    print(f"| {name} | {scheme} | {oms:.1f} | {nms:.1f} | {ratio(oms, nms)} | {oev} | {nev} | "
          f"{ratio(oev, nev)} | {oev / oms * 1e3:.3g} | {nev / nms * 1e3:.3g} | {rmse} | "
          f"{skipped(n[-1])} | {hull(o)} | {hull(n)} |")
EOF
exit "$failed"
