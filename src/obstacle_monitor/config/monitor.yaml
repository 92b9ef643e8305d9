# Parameters of `ros2 run obstacle_monitor monitor` (also read by `obstacle-monitor-replay --params`).
obstacle_monitor:
  ros__parameters:
    clearance: 5.0          # m kept from every obstacle
    stop_distance: 8.0      # m: an obstacle this near ahead raises obstacle_monitor/stop
    pose_timeout: 2.0       # s without a valid fix: hold the path
    radar_x: 0.5            # radar mount relative to the GPS antenna (m, m, rad)
    radar_y: 0.0
    radar_yaw: 0.0
    confirm_scans: 3
    forget_time: 3.0
