#!/usr/bin/env bash
# pip install . into a fresh virtual environment, then the README's Python example: what a user
# of the Python module does first. Usage: pip_install.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$(cd "$1" && pwd)
work=$2
rm -rf "$work"
/usr/bin/python3 -m venv "$work/venv"
# A compiler cache, where there is one, makes the second run quick.
if command -v ccache > /dev/null; then export CMAKE_ARGS="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
"$work/venv/bin/pip" install -q --disable-pip-version-check "$src"
# The README's example: the python block of its "## Python" section, run from the repository
# (it reads scenes/ and writes out/blob.exr and out/blob.png).
awk '/^## Python/{p=1} p && /^```python$/{f=1; next} f && /^```$/{exit} f' "$src/README.md" \
  > "$work/example.py"
[ -s "$work/example.py" ] || { echo "no python example in $src/README.md" >&2; exit 1; }
rm -f "$src/out/blob.exr" "$src/out/blob.png"
(cd "$src" && "$work/venv/bin/python" "$work/example.py")
test -s "$src/out/blob.exr" && test -s "$src/out/blob.png"
"$work/venv/bin/python" -c "import vmls, sys; print('pip-installed vmls', vmls.__version__, 'at', vmls.__file__); sys.exit(0 if '$work' in vmls.__file__ else 1)"
