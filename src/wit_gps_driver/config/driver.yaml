# Parameters of `ros2 run wit_gps_driver driver` (also read by `wit-gps-decode --params`).
wit_gps_driver:
  ros__parameters:
    port: /dev/ttyUSB0
    baud: 115200
    publish_raw: true          # record the bytes so a drive can be re-decoded later
    gps_frame_id: gps
    imu_frame_id: imu_link
    min_satellites: 4
    uere: 5.0                  # m; position sigma = DOP * UERE
    geoid_separation: -31.0    # m, EGM96 near Lake Murray, SC: module height (MSL) -> WGS 84
    course_format: signed10
    dop_format: hundredths
    yaw_sign: 1.0
    yaw_zero_deg: 90.0         # module yaw 0 = (magnetic) north
    declination_deg: -7.0      # Lake Murray, SC, about 7 deg W
