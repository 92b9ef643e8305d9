# The nodes' parameters for the simulated drive (lakecover-replay --params, and the live graph).
wit_gps_driver:
  ros__parameters:
    publish_raw: false
dragonfly_radar_driver:
  ros__parameters:
    interface: topic
    frames_topic: /radar/can_frames
obstacle_monitor:
  ros__parameters:
    radar_x: 0.5            # the simulator's radar mount, forward of the GPS antenna (m)
lakecover_progress:
  ros__parameters:
    sample: lake            # the sensor model and options the drive was planned with
    half_angle_deg: 30.0
    min_depth: 3.0
    dwell: 4.0
    speed: 1.5
    dwell_tolerance: 2.0
