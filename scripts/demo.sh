#!/usr/bin/env bash
# Plan the bundled sample lake: writes out/sample_lake/{plan.json,plan.geojson,plan.png,plan_bag,mission.waypoints}.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
.venv/bin/lakecover-plan --sample lake --start 481700 3767700 --out out/sample_lake "$@"
