"""ROS-free planning core: bathymetry in, sensing stations and a tour out."""
