"""Obstacle monitor: radar + GPS/IMU fusion that reroutes the coverage path around obstacles."""
