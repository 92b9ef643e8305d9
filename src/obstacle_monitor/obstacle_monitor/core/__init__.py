"""ROS-free core: pose, obstacle map, rerouting."""
