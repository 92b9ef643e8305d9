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
