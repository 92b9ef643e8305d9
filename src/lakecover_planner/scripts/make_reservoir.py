"""Write the reservoir test lake as a GeoTIFF (deterministic): python make_reservoir.py OUT.tif [STEP_M]."""

import sys

from lakecover_planner.core.bathymetry import write_depth_geotiff
from lakecover_planner.core.reservoir import RESERVOIR_CRS, reservoir

if __name__ == '__main__':
    step = float(sys.argv[2]) if len(sys.argv) > 2 else 15.0
    bathy = reservoir(step)
    top_left = (bathy.x0 - step / 2, bathy.y0 + step / 2)
    write_depth_geotiff(sys.argv[1], bathy.depth, RESERVOIR_CRS, top_left, step)
    print(sys.argv[1])
