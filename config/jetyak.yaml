# Deployment parameters for the Jetyak: one file for every lakecover node.
# ros2 launch lakecover_bringup jetyak.launch.py starts the whole boat from it (installed as
# share/lakecover_bringup/config/jetyak.yaml); each package's launch file also takes
# params_file:=config/jetyak.yaml; every node reads its own section.
# Device names are the stable ones the udev rules of lakecover_bringup/deploy create.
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
    port: /dev/jetyak/gps      # udev symlink to the WIT USB-serial adapter (deploy/udev/99-jetyak.rules)
    baud: 115200
    publish_raw: true
    geoid_separation: -31.0    # m, EGM96 near Lake Murray, SC
    declination_deg: -7.0      # Lake Murray, SC, about 7 deg W

dragonfly_radar_driver:
  ros__parameters:
    interface: socketcan       # can0 is brought up at boot by systemd-networkd or slcand (install_jetyak.sh --can)
    channel: can0
    bitrate: 500000            # keep equal to BitRate= in deploy/network/80-jetyak-can0.network
    publish_frames: true
    frame_id: radar_link

obstacle_monitor:
  ros__parameters:
    clearance: 5.0
    stop_distance: 8.0
    radar_x: 0.5               # radar mount relative to the GPS antenna (m, m, rad)
    radar_y: 0.0
    radar_yaw: 0.0

lakecover_progress:            # coverage progress; it declares the planner's parameters: keep these equal to
  ros__parameters:             # lakecover_planner's above (repeated, not a YAML anchor: rcl's parser; tested)
    bathymetry: /home/jetyak/maps/lake_murray.tif
    half_angle_deg: 15.0
    draft: 0.3
    min_depth: 2.0
    nav_depth: 0.8
    method: adaptive
    speed: 1.5
    dwell: 10.0
    frame_id: map
    dwell_tolerance: 2.0       # m: a station counts while the boat is this near it
    keep_out: 10.0             # m a replan keeps from stations the monitor skipped for an obstacle
    publish_period: 1.0        # s
    replan_on_skip: true       # replan (lakecover/path_remaining) once a station the monitor dropped is left behind
    state_file: ~/.ros/lakecover/progress_state.npz  # kept: a restarted node carries on (same plan only)
    state_period: 5.0          # s between writes of the state file (and one on shutdown)

lakecover_recorder:
  ros__parameters:
    folder: ~/bags             # every drive: ~/bags/drive_YYYYmmddTHHMMSSZ_NNN/ (rosbag2 MCAP)
    max_bag_mb: 512.0          # a bag is closed and the next begun at this size on disk
    compression: zstd          # MCAP chunks zstd-compressed in the bag (none: as received)
    min_free_mb: 2000.0        # below this much free disk the recording stops (diagnostics ERROR)

lakecover_preflight:           # limits of lakecover-preflight (not a running node)
  ros__parameters:
    duration: 5.0              # s listened to the live graph
    min_satellites: 6
    max_hdop: 2.5
    min_radar_rate: 15.0       # Hz (the radar cycles at 20 Hz)
    max_datum_distance: 2000.0 # m from the boat to the path's datum
    max_water_distance: 10.0   # m from the boat (at the ramp) to navigable water
    heading_tolerance_deg: 30.0
    disk_margin: 1.5           # factor on the recording volume the planned survey needs
