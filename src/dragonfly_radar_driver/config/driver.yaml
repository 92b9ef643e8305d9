# Parameters of `ros2 run dragonfly_radar_driver driver` (also read by `dragonfly-radar-decode --params`).
dragonfly_radar_driver:
  ros__parameters:
    radar_id: 0
    interface: socketcan     # socketcan | slcan | canalystii | virtual | topic (behind ros2_socketcan)
    channel: can0
    bitrate: 500000
    publish_frames: true     # record the frames so a drive can be re-decoded later
    frame_id: radar_link
    min_power: -40.0         # dB
    range_max: 100.0         # m
    azimuth_sign: 1.0
    azimuth_offset: 0.0
