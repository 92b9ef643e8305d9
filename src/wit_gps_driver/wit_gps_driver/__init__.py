"""WitMotion GPS/IMU driver: serial packets to NavSatFix, Imu, velocity, field and time."""
