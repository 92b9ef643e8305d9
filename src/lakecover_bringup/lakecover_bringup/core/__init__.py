"""ROS-free cores of the bringup: the boat's nodes and launch arguments, drive recording, preflight checks."""
