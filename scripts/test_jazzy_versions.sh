#!/usr/bin/env bash
# Run every test again with the library versions Ubuntu 24.04 + Jazzy has (apt's numpy 1.26.4
# and scipy 1.11.4, and python-tsp as rosdep/pip-constraints.txt allows), laid over .venv.
set -euo pipefail
cd "$(dirname "$0")/.."
overlay=.venv/jazzy-versions
if [ ! -d "$overlay" ]; then
  .venv/bin/pip install -q --target "$overlay" -c rosdep/pip-constraints.txt \
    numpy==1.26.4 scipy==1.11.4 python-tsp
fi
PYTHONPATH="$overlay" .venv/bin/python - <<'PY'
import numpy, scipy
assert numpy.__version__ == '1.26.4' and scipy.__version__ == '1.11.4', (numpy.__version__, scipy.__version__)
PY
PYTHONPATH="$overlay" .venv/bin/python -m pytest -q src "$@"
