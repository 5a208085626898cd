#!/usr/bin/env bash
# Runs every test: the C++ tests (ctest) and the Python tests (pytest), after installing and building.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
echo "== ctest"
ctest --test-dir build/py --output-on-failure
echo "== pytest"
python3 -m pytest tests/python "$@"
