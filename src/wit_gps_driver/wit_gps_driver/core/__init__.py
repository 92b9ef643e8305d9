"""ROS-free core: packet decoding and the GPS/IMU state that turns packets into readings."""
