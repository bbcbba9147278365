#!/usr/bin/env bash
# The package on its own (make package; CI runs it): build the wheel and the sdist into dist/
# (python -m build: the wheel is built from the sdist, so both are checked), install the wheel
# alone into a clean virtual environment outside the repository, and run `luciole demo` there.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-.venv/bin/python}   # has the build frontend (luciole[dist])
BASE_PYTHON=${BASE_PYTHON:-python3}  # makes the clean environment
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rm -rf dist
"$PYTHON" -m build --outdir dist . >"$work/build.log" 2>&1 || { cat "$work/build.log" >&2; exit 1; }
ls dist
"$BASE_PYTHON" -m venv "$work/venv"
"$work/venv/bin/python" -m pip install --quiet --disable-pip-version-check dist/luciole-*.whl
cd "$work"
installed=$("$work/venv/bin/python" -c "import luciole; print(luciole.__file__)")
case "$installed" in
  "$work"/venv/*) ;;
  *) echo "check_package: luciole imported from $installed, not the clean environment" >&2; exit 1 ;;
esac
"$work/venv/bin/luciole" --version
"$work/venv/bin/luciole" examples
# DEMO_ARGS (e.g. "--size 320x180 --fps 5") shortens it; CI runs the demo as it is.
# shellcheck disable=SC2086
"$work/venv/bin/luciole" demo -o demo ${DEMO_ARGS:-}
"$work/venv/bin/python" -m luciole render example:practical6 -o p6.png --size 320x180
for file in demo/practical6.png demo/exercise5.mp4 demo/exercise5.png p6.png; do
  test -s "$file" || { echo "check_package: $file was not written" >&2; exit 1; }
done
echo "check_package: the wheel installs and runs the demo outside the repository"
