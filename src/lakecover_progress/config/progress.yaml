# Parameters of `ros2 run lakecover_progress progress` (node lakecover_progress), also read by
# `lakecover-progress --params-file`. The planner's options must be the planner's own (the same
# bathymetry and sensor model), so the node judges "seen" as the planner does and replans alike.
lakecover_progress:
  ros__parameters:
    sample: lake            # or bathymetry: /path/to/lake.tif
    half_angle_deg: 30.0
    draft: 0.0
    min_depth: 3.0
    method: adaptive
    speed: 1.5
    dwell: 10.0
    frame_id: map
    dwell_tolerance: 2.0    # m: a station counts while the boat is this near it
    mode: stations          # or lines: seen along the whole track
    publish_period: 1.0     # s
    replan_on_skip: true    # replan once a station the monitor dropped is left behind
    replan_method: ''       # '' = method above; uniform replans a large remainder in seconds
    state_file: ''          # e.g. ~/.ros/lakecover/progress_state.npz: a restarted node carries on (same plan only)
    state_period: 5.0       # s between writes of the state file (and one on shutdown)
