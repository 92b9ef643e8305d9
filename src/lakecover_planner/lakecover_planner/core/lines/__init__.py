"""Survey lines: a continuous, depth-adaptive covering path for a sensor that logs while the boat moves.

``decomposition`` (boustrophedon cells on a raster turned to the line direction), ``spacing``
(line offsets whose swath edges meet), ``pattern`` (cells, direction per cell, lines),
``dubins`` (turning-radius-limited connections), ``tour`` (lines ordered and joined into the
drivable path), ``sweep`` (coverage of the continuous sweep, holidays), ``plan`` (the pipeline).
"""
