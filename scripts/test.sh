#!/usr/bin/env bash
# Install what the tests need into .venv, then run every package's tests and the linter.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
.venv/bin/python -m pytest src "$@"
.venv/bin/ruff check src bench
