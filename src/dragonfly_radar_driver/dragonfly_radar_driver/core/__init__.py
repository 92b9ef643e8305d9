"""ROS-free core: CAN slot decoding, cycle assembly and scan building."""
