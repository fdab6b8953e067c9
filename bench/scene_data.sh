# Makes the derived data that scenes/*.toml name in out/data (the bucky ball's 1.15M tets, the
# torus, the stent's raw file) where it is missing; sourced by the bench scripts that render every
# scene, from the repository root.
#
# usage: source bench/scene_data.sh; make_scene_data VMLS   (VMLS: the vmls executable to use)

make_scene_data() {
  local vmls=$1
  mkdir -p out/data
  # As each scene's header comment says.
  [ -f out/data/bucky_1m.node ] ||
    "$vmls" mesh box scenes/bucky.toml --tets 1200000 -o out/data/bucky_1m
  [ -f out/data/torus.node ] ||
    "$vmls" mesh torus -o out/data/torus --segments 64 --tets 60000
  [ -f out/data/stent_128x128x256_i16le.raw ] || python3 scenes/make_stent_raw.py
}
