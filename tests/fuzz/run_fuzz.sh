#!/usr/bin/env bash
# Builds the fuzz targets with clang (address, undefined-behaviour and fuzzer instrumentation) in
# BUILD_DIR and runs each for RUNS executions from the seeds of make_seeds.py, with a timeout per
# input; fails on any crash, hang (-timeout), leak or out-of-memory. Usage:
#   run_fuzz.sh REPO BUILD_DIR RUNS [TARGET...]     (default: every target)
set -euo pipefail
repo=$(cd "$1" && pwd)
build=$2
runs=$3
shift 3
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(mesh plot3d raw scene vtk_xml nrrd)
command -v clang++ > /dev/null || { echo "clang++ is missing: bash .ci/install installs it" >&2; exit 1; }
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
mkdir -p "$build"
cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  -DVMLS_FUZZ=ON -DVMLS_PYTHON=OFF -DVMLS_BUILD_APP=OFF -DVMLS_BUILD_TESTS=OFF "${launcher[@]}" > "$build/configure.log" \
  || { cat "$build/configure.log" >&2; exit 1; }
cmake --build "$build" --target fuzz_targets
python3 "$repo/tests/fuzz/make_seeds.py" "$repo" "$build/seeds"
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  mkdir -p "$corpus" "$build/findings/$t"
  start=$(date +%s)
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
     "$build/tests/fuzz/fuzz_$t" -runs="$runs" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -artifact_prefix="$build/findings/$t/" -print_final_stats=1 \
       "$corpus" "$build/seeds/$t" > "$build/fuzz_$t.log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
    tail -40 "$build/fuzz_$t.log" >&2
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz_$t.log" | grep -o '[0-9]*$' || echo 0)
  echo "fuzz_$t: $result, $execs executions in $(( $(date +%s) - start )) s, findings in $build/findings/$t"
done
exit $status
