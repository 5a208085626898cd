#!/usr/bin/env bash
# The main job: installs and builds tblad, then runs the case study, writing figures and summary.json
# under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
tblad demo --out out/demo
