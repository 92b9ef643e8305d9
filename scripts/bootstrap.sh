#!/usr/bin/env bash
# Create .venv (if missing) and install every lakecover package into it, with test tools.
# Usage: bash scripts/bootstrap.sh   (idempotent; re-run after pulling changes)
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PYTHON" -m venv .venv
fi
echo "bootstrap: installing lakecover and its Python dependencies into .venv (a minute or two the first time)" >&2
.venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip
rm -rf src/*/build  # setuptools reuses stale build/lib trees
.venv/bin/python -m pip install --quiet --disable-pip-version-check \
  -r requirements-dev.txt ./src/lakecover_common ./src/lakecover_planner ./src/wit_gps_driver ./src/dragonfly_radar_driver ./src/obstacle_monitor ./src/lakecover_bringup
