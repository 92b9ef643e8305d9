"""Regenerate the bundled sample lake GeoTIFF (deterministic): python make_sample_lake.py."""

from pathlib import Path

from lakecover_planner.core.samples import SAMPLE_LAKE_FILE, write_sample_lake

if __name__ == '__main__':
    target = Path(__file__).resolve().parent.parent / 'lakecover_planner' / 'data' / SAMPLE_LAKE_FILE
    write_sample_lake(target)
    print(target)
