# Parameters of `ros2 run lakecover_planner plan` (node lakecover_planner).
# The same file works with `lakecover-plan --params-file`.
lakecover_planner:
  ros__parameters:
    sample: lake            # or bathymetry: /path/to/lake.tif
    half_angle_deg: 30.0
    draft: 0.0
    min_depth: 3.0
    method: adaptive
    speed: 1.5
    dwell: 10.0
    frame_id: map
