#!/usr/bin/env bash
# Run every test again with the library versions Ubuntu 24.04 + Jazzy has (apt's numpy 1.26.4,
# scipy 1.11.4, pyproj 3.6.1, rasterio 1.3.9 and shapely 2.0.3, and python-tsp as rosdep/pip-constraints.txt
# allows), laid over .venv. Arguments are pytest's (test files, options); without any, all of src.
set -euo pipefail
cd "$(dirname "$0")/.."
overlay=.venv/jazzy-versions
if [ ! -d "$overlay/shapely" ]; then  # an overlay made before shapely was a dependency is made again
  rm -rf "$overlay"
  .venv/bin/pip install -q --target "$overlay" -c rosdep/pip-constraints.txt \
    numpy==1.26.4 scipy==1.11.4 pyproj==3.6.1 rasterio==1.3.9 shapely==2.0.3 python-tsp
fi
PYTHONPATH="$overlay" .venv/bin/python - <<'PY'
import numpy, pyproj, rasterio, scipy, shapely
got = (numpy.__version__, scipy.__version__, pyproj.__version__, rasterio.__version__, shapely.__version__)
assert got == ('1.26.4', '1.11.4', '3.6.1', '1.3.9', '2.0.3'), got
PY
[ $# -gt 0 ] || set -- src
PYTHONPATH="$overlay" .venv/bin/python -m pytest -q "$@"
