"""Survey lines: a continuous, depth-adaptive covering path for a sensor that logs while the boat moves.

``decomposition`` (boustrophedon cells on a raster turned to the line direction), ``spacing``
(line offsets whose swath edges meet), ``pattern`` (cells, a direction per cell, straight
lines), ``rings`` (shore-following lines), ``dubins`` (turning-radius-limited connections),
``curvepath`` (a search for them round land where no Dubins piece stays on water),
``order`` (the driving order), ``tour`` (lines joined into the drivable path), ``nudge``
(lines bent toward small holidays), ``detour`` (Dubins detours spliced in toward the rest), ``sweep``
(coverage of the continuous sweep, holidays), ``polyline`` (helpers), ``plan`` (the pipeline).
"""
