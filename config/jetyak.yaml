# Deployment parameters for the Jetyak: one file for every lakecover node.
# ros2 launch lakecover_planner plan.launch.py params_file:=config/jetyak.yaml
lakecover_planner:
  ros__parameters:
    bathymetry: /home/jetyak/maps/lake_murray.tif   # depths (m, positive down), any CRS
    half_angle_deg: 15.0      # transducer cone half-angle
    draft: 0.3                # transducer depth below the surface (m)
    min_depth: 2.0            # neither survey nor navigate shallower water (m)
    method: adaptive
    speed: 1.5                # m/s between stations
    dwell: 10.0               # s at each station
    frame_id: map
