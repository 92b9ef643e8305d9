# Deployment parameters for the Jetyak: one file for every lakecover node.
# e.g. ros2 launch lakecover_planner plan.launch.py params_file:=config/jetyak.yaml (each launch
# file takes params_file; every node reads its own section)
lakecover_planner:
  ros__parameters:
    bathymetry: /home/jetyak/maps/lake_murray.tif   # depths (m, positive down), any CRS
    half_angle_deg: 15.0      # transducer cone half-angle
    draft: 0.3                # transducer depth below the surface (m)
    min_depth: 2.0            # shallower water is not surveyed (m)
    nav_depth: 0.8            # stations and route keep to water this deep: draft + 0.5 m margin (m)
    method: adaptive
    speed: 1.5                # m/s between stations
    dwell: 10.0               # s at each station
    frame_id: map

wit_gps_driver:
  ros__parameters:
    port: /dev/serial/by-id/usb-wit-gps      # adjust to the unit's by-id path
    baud: 115200
    publish_raw: true
    geoid_separation: -31.0    # m, EGM96 near Lake Murray, SC
    declination_deg: -7.0      # Lake Murray, SC, about 7 deg W

dragonfly_radar_driver:
  ros__parameters:
    interface: socketcan
    channel: can0
    bitrate: 500000
    publish_frames: true
    frame_id: radar_link

obstacle_monitor:
  ros__parameters:
    clearance: 5.0
    stop_distance: 8.0
    radar_x: 0.5               # radar mount relative to the GPS antenna (m, m, rad)
    radar_y: 0.0
    radar_yaw: 0.0
